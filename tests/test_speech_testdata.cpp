// Real human speech: the recordings of Debian's pocketsphinx-testdata decoded through the
// recogniser wrapper (blocks as from a microphone, the recordings' own JSGF grammars) and
// compared with their transcripts.
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>

#include "plan/speech_audio.hpp"
#include "plan/speech_recogniser.hpp"
#include "speech_corpus.hpp"
#include "stereo/file_io.hpp"

namespace {

const std::filesystem::path kData = HMI_POCKETSPHINX_TESTDATA;

std::unique_ptr<plan::Recogniser> WithGrammar(const std::filesystem::path& gram) {
  auto r = plan::Recogniser::Create();
  EXPECT_TRUE(r) << r.error().message;
  if (!r) return nullptr;
  auto text = stereo::ReadTextFile(gram);
  EXPECT_TRUE(text) << text.error().message;
  auto set = (*r)->SetJsgf(text.has_value() ? *text : std::string());
  EXPECT_TRUE(set) << set.error().message;
  return std::move(*r);
}

// goforward.raw (16 kHz 16-bit little-endian, no header) is "go forward ten meters"; the word
// times follow each other inside the recording.
TEST(SpeechTestdata, GoForwardRecording) {
  auto recogniser = WithGrammar(kData / "goforward.gram");
  ASSERT_TRUE(recogniser);
  auto bytes = stereo::ReadTextFile(kData / "goforward.raw");
  ASSERT_TRUE(bytes) << bytes.error().message;
  std::vector<std::int16_t> samples(bytes->size() / 2);
  std::memcpy(samples.data(), bytes->data(), samples.size() * 2);
  const plan::Utterance u = recogniser->Decode(samples);
  std::printf("goforward.raw: '%s' margin %.2f, %.2f s, RTF %.3f\n", u.best_guess.c_str(),
              u.margin.value_or(0.0), u.audio_seconds, u.decode_seconds / u.audio_seconds);
  for (const plan::SpokenWord& w : u.words)
    std::printf("  %-8s %.2f-%.2f\n", w.word.c_str(), *w.start, *w.end);
  EXPECT_EQ(u.best_guess, "go forward ten meters");
  EXPECT_TRUE(u.understood) << u.reason;
  ASSERT_EQ(u.words.size(), 4u);
  double last = 0.0;
  for (const plan::SpokenWord& w : u.words) {
    EXPECT_GE(*w.start, last) << w.word;
    EXPECT_GT(*w.end, *w.start) << w.word;
    last = *w.end;
  }
  EXPECT_LE(last, u.audio_seconds);
}

// cards/001..005.wav against cards.transcription: the five recordings, at most one sentence
// wrong (001: pocketsphinx_continuous gives "five ten of clubs" for "ten of clubs", NOTES).
TEST(SpeechTestdata, CardsRecordings) {
  auto recogniser = WithGrammar(kData / "cards" / "cards.gram");
  ASSERT_TRUE(recogniser);
  auto transcripts = stereo::ReadTextFile(kData / "cards" / "cards.transcription");
  ASSERT_TRUE(transcripts) << transcripts.error().message;
  plan::testing::Score score;
  score.label = "testdata cards";
  std::stringstream lines(*transcripts);
  for (std::string l; std::getline(lines, l);) {
    // "<s> ten of clubs </s> (001)" (parsed by hand: std::regex trips g++ 12's
    // -Wmaybe-uninitialized inside libstdc++ under the ASan preset's -O2, a false positive).
    std::stringstream tokens(l);
    std::string token, transcript, id;
    if (!(tokens >> token) || token != "<s>") continue;
    while (tokens >> token && token != "</s>")
      transcript += (transcript.empty() ? "" : " ") + token;
    if (!(tokens >> id) || id.size() < 3 || id.front() != '(' || id.back() != ')') continue;
    id = id.substr(1, id.size() - 2);
    auto audio = plan::ReadSpeechWav(kData / "cards" / (id + ".wav"));
    ASSERT_TRUE(audio) << audio.error().message;
    const plan::Utterance u = recogniser->Decode(audio->samples);
    std::printf("cards/%s: '%s' (transcript '%s') margin %.2f\n", id.c_str(), u.best_guess.c_str(),
                transcript.c_str(), u.margin.value_or(0.0));
    score.Add(transcript, u);
  }
  plan::testing::PrintHeader();
  plan::testing::Print(score);
  EXPECT_EQ(score.sentences, 5);
  EXPECT_GE(score.sentences_right, 4);
  EXPECT_LE(score.Wer(), 0.15);
}

}  // namespace
