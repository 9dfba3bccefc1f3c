// Enrollment (plan/speech_enroll.hpp, tools/hmi-enroll): one synthetic voice (espeak-ng en-us,
// one of the weak voices of docs/speech.md) enrolled at test time on 24 command sentences, then
// measured on the 32 corpus sentences, none of which is an enrollment sentence; and the tool's
// bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "plan/knowledge.hpp"
#include "plan/speech_enroll.hpp"
#include "plan/speech_grammar.hpp"
#include "speech_corpus.hpp"
#include "temp_folder.hpp"

namespace fs = std::filesystem;

namespace {

// Enrollment prompts: commands of the same language, different from every corpus sentence.
const std::vector<std::string>& EnrollmentPrompts() {
  static const std::vector<std::string> kPrompts = {
      "put the cup on the plate",
      "move this there",
      "put the spoon in the bowl",
      "take that",
      "pick up the book",
      "give me the cup",
      "hand me the spoon",
      "bring the bottle here",
      "carry this box there",
      "set the plate on the box",
      "place the can here",
      "lift that cup",
      "grasp the bottle",
      "pour that into my cup",
      "this is a book",
      "that is a plate",
      "this is my cup",
      "a jar is a bottle",
      "put that next to the book",
      "move the box there",
      "pick that up",
      "give me the plate",
      "open",
      "close",
  };
  return kPrompts;
}

using plan::testing::Score;
using plan::testing::Voice;

int Shell(const std::string& command) {
  const int status = std::system((command + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// Writes FOLDER/prompts.txt and FOLDER/eNN.wav for the first COUNT prompts spoken by VOICE, each
// with 0.3 s of dithered quiet around it as a microphone would give (plan::testing::Condition),
// at RATE Hz.
void WriteEnrollment(const Voice& voice, const fs::path& folder, std::size_t count,
                     int rate = plan::kSpeechSampleRate) {
  fs::create_directories(folder);
  std::ofstream prompts(folder / "prompts.txt");
  for (std::size_t i = 0; i < count; ++i) {
    const std::string id = "e" + std::to_string(i);
    const fs::path wav = folder / (id + ".wav");
    ASSERT_TRUE(plan::testing::Synthesise(voice, EnrollmentPrompts()[i], wav));
    auto audio = plan::ReadSpeechWav(wav);
    ASSERT_TRUE(audio) << audio.error().message;
    auto samples = plan::testing::Condition(audio->samples, std::numeric_limits<double>::infinity(),
                                            2000u + unsigned(i));
    if (rate != plan::kSpeechSampleRate) {
      std::vector<float> x(samples.begin(), samples.end());
      for (float& v : x) v /= 32768.0f;
      auto resampled = plan::Resample(x, plan::kSpeechSampleRate, rate);
      ASSERT_TRUE(resampled);
      samples = *resampled;
    }
    ASSERT_TRUE(plan::WriteSpeechWav(wav, samples, rate));
    prompts << id << " " << EnrollmentPrompts()[i] << "\n";
  }
}

std::unique_ptr<plan::Recogniser> CommandRecogniser(const fs::path& mllr_matrix,
                                                    const fs::path& model) {
  plan::RecogniserOptions options;
  options.acoustic_model = model;
  options.phone_loop = false;  // sentence accuracy only: the grammar search's answer
  options.mllr_matrix = mllr_matrix;
  return plan::testing::BundledCommandRecogniser(options);
}

Score Measure(plan::Recogniser& recogniser, const std::vector<std::vector<std::int16_t>>& said,
              const std::string& label) {
  Score score;
  score.label = label;
  const auto& corpus = plan::testing::CommandCorpus();
  for (std::size_t i = 0; i < said.size(); ++i) score.Add(corpus[i], recogniser.Decode(said[i]));
  return score;
}

// Enrolls VOICE through hmi-enroll --map and measures the 32 held-out corpus sentences before and
// after each adaptation: MLLR alone (OUT/mllr_matrix), MAP alone (OUT/model) and both.
struct BeforeAfter {
  Score before, mllr, map, map_and_mllr;
};
BeforeAfter EnrollAndMeasure(const Voice& voice) {
  stereo::testing::TempFolder temp;
  BeforeAfter result;
  const auto start = std::chrono::steady_clock::now();
  WriteEnrollment(voice, temp / "said", EnrollmentPrompts().size());
  const std::string command = std::string(HMI_ENROLL) + " --map --prompts " +
                              (temp / "said/prompts.txt").string() + " --out " +
                              (temp / "user").string();
  EXPECT_EQ(Shell(command), 0) << command;
  EXPECT_TRUE(fs::is_regular_file(temp / "user/mllr_matrix"));
  EXPECT_TRUE(fs::is_regular_file(temp / "user/model/sendump"));
  if (::testing::Test::HasFailure()) return result;
  const double enroll_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // The held-out sentences, synthesised once, decoded without and with the adaptations.
  std::vector<std::vector<std::int16_t>> said;
  const auto& corpus = plan::testing::CommandCorpus();
  for (std::size_t i = 0; i < corpus.size(); ++i) {
    const fs::path wav = temp / ("t" + std::to_string(i) + ".wav");
    EXPECT_TRUE(plan::testing::Synthesise(voice, corpus[i], wav));
    auto audio = plan::ReadSpeechWav(wav);
    EXPECT_TRUE(audio) << audio.error().message;
    if (!audio) return result;
    said.push_back(plan::testing::Condition(audio->samples, std::numeric_limits<double>::infinity(),
                                            1000u + unsigned(i)));
  }
  const fs::path mllr = temp / "user/mllr_matrix", model = temp / "user/model";
  auto plain = CommandRecogniser({}, {});
  auto with_mllr = CommandRecogniser(mllr, {});
  auto with_map = CommandRecogniser({}, model);
  auto with_both = CommandRecogniser(mllr, model);
  if (!plain || !with_mllr || !with_map || !with_both) return result;
  result.before = Measure(*plain, said, voice.Label() + " before");
  result.mllr = Measure(*with_mllr, said, voice.Label() + " MLLR");
  result.map = Measure(*with_map, said, voice.Label() + " MAP");
  result.map_and_mllr = Measure(*with_both, said, voice.Label() + " MAP+MLLR");
  plan::testing::PrintHeader();
  for (const Score* s : {&result.before, &result.mllr, &result.map, &result.map_and_mllr})
    plan::testing::Print(*s);
  std::printf("enrollment (24 sentences: synthesis, features, bw, mllr_solve, map_adapt): %.1f s\n",
              enroll_s);
  return result;
}

}  // namespace

// Enrolling espeak-ng en-us (65.6 % of the corpus right without it) on 24 command sentences
// raises its sentence accuracy on the 32 held-out corpus sentences; measured (docs/speech.md,
// "Enrollment"): MLLR 84.4 %, MAP 100 %. The floors are below those, above the unadapted figure.
TEST(SpeechEnroll, RaisesHeldOutAccuracyOfUsVoice) {
  const BeforeAfter r = EnrollAndMeasure({"espeak-ng", "en-us", 0});
  ASSERT_EQ(r.before.sentences, 32);
  EXPECT_GE(r.mllr.sentences_right, r.before.sentences_right + 3);
  EXPECT_GE(r.mllr.SentenceAccuracy(), 0.75);
  EXPECT_GE(r.map.SentenceAccuracy(), 0.9);
}

// The same for the British voice, the weakest of docs/speech.md's main voices (40.6 %); measured
// MLLR 56.2 %, MAP 100 %.
TEST(SpeechEnroll, RaisesHeldOutAccuracyOfBritishVoice) {
  const BeforeAfter r = EnrollAndMeasure({"espeak-ng", "en-gb", 0});
  ASSERT_EQ(r.before.sentences, 32);
  EXPECT_GE(r.mllr.sentences_right, r.before.sentences_right + 2);
  EXPECT_GE(r.map.SentenceAccuracy(), 0.9);
}

namespace {

std::string ReadText(const fs::path& file) {
  std::ifstream in(file);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// hmi-enroll with ARGS: its exit code, its stderr in *ERR.
int Enroll(const std::string& args, std::string* err) {
  const std::string err_file =
      (fs::temp_directory_path() / ("hmi_enroll_err_" + std::to_string(::getpid()) + ".txt"))
          .string();
  const int status =
      std::system((std::string(HMI_ENROLL) + " " + args + " >/dev/null 2>" + err_file).c_str());
  *err = ReadText(err_file);
  fs::remove(err_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

// Bad input is exit 2 with one line naming the problem, and leaves OUT as it was: a missing
// prompts file, fewer than 20 sentences, a stereo WAV, a missing WAV, a word the dictionary
// lacks, --microphone without a capture device. A WAV at 8 kHz is resampled and enrolls.
TEST(SpeechEnroll, BadInputIsRefusedAndWritesNothing) {
  stereo::testing::TempFolder temp;
  WriteEnrollment({"espeak-ng", "en-us", 0}, temp / "said", 20, 8000);
  const fs::path out = temp / "user";
  fs::create_directories(out);
  { std::ofstream(out / "mllr_matrix") << "previous"; }
  auto unchanged = [&] {
    return ReadText(out / "mllr_matrix") == "previous" &&
           stereo::testing::TempFolder::Listing(out) == "mllr_matrix";
  };
  const std::string prompts = (temp / "said/prompts.txt").string();
  std::string err;

  EXPECT_EQ(Enroll("--prompts " + (temp / "none.txt").string() + " --out " + out.string(), &err),
            2);
  EXPECT_NE(err.find("missing prompts file"), std::string::npos) << err;

  // 19 of the 20 prompts.
  {
    std::ifstream in(prompts);
    std::ofstream few(temp / "said/few.txt");
    std::string line;
    for (int i = 0; i < 19 && std::getline(in, line); ++i) few << line << "\n";
  }
  EXPECT_EQ(
      Enroll("--prompts " + (temp / "said/few.txt").string() + " --out " + out.string(), &err), 2);
  EXPECT_NE(err.find("19 sentences, at least 20 needed"), std::string::npos) << err;

  // A word the dictionary cannot pronounce.
  fs::copy_file(prompts, temp / "said/unknown.txt");
  { std::ofstream(temp / "said/unknown.txt", std::ios::app) << "e99 put the zqxwv here\n"; }
  fs::copy_file(temp / "said/e0.wav", temp / "said/e99.wav");
  EXPECT_EQ(
      Enroll("--prompts " + (temp / "said/unknown.txt").string() + " --out " + out.string(), &err),
      2);
  EXPECT_NE(err.find("no pronunciation for: zqxwv"), std::string::npos) << err;

  // A missing WAV and a stereo WAV.
  fs::copy_file(prompts, temp / "said/missing.txt");
  { std::ofstream(temp / "said/missing.txt", std::ios::app) << "gone put that there\n"; }
  EXPECT_EQ(
      Enroll("--prompts " + (temp / "said/missing.txt").string() + " --out " + out.string(), &err),
      2);
  EXPECT_NE(err.find("gone.wav"), std::string::npos) << err;
  ASSERT_EQ(
      Shell("sox -n -r 16000 -c 2 " + (temp / "said/stereo.wav").string() + " synth 1 sine 440"),
      0);
  fs::copy_file(prompts, temp / "said/stereo.txt");
  { std::ofstream(temp / "said/stereo.txt", std::ios::app) << "stereo put that there\n"; }
  EXPECT_EQ(
      Enroll("--prompts " + (temp / "said/stereo.txt").string() + " --out " + out.string(), &err),
      2);
  EXPECT_NE(err.find("stereo.wav"), std::string::npos) << err;
  // Recording with no capture device (this machine has none; elsewhere it would wait for speech).
  if (!fs::exists("/dev/snd")) {
    EXPECT_EQ(Enroll("--microphone --prompts " + prompts + " --out " + out.string(), &err), 2);
    EXPECT_NE(err.find("microphone"), std::string::npos) << err;
  }
  EXPECT_TRUE(unchanged()) << stereo::testing::TempFolder::Listing(out);

  // The 20 prompts at 8 kHz: resampled, enrolled, the old matrix replaced; hmi-listen --user
  // loads it.
  EXPECT_EQ(Enroll("--prompts " + prompts + " --out " + out.string(), &err), 0) << err;
  EXPECT_FALSE(unchanged());
  EXPECT_EQ(stereo::testing::TempFolder::Listing(out), "enrollment.txt mllr_matrix");
  EXPECT_EQ(Shell(std::string(HMI_LISTEN) + " --wav " + (temp / "said/e1.wav").string() +
                  " --user " + out.string() + " --json " + (temp / "said.json").string()),
            0);
  EXPECT_NE(ReadText(temp / "said.json").find("\"best_guess\""), std::string::npos);
  EXPECT_EQ(Shell(std::string(HMI_LISTEN) + " --wav " + (temp / "said/e1.wav").string() +
                  " --user " + (temp / "nobody").string()),
            2);
}

// The weights dequantised from the en-us sendump and quantised again by sphinxtrain's
// mk_s2sendump give the model's bytes back within one quantum (rounding) wherever the weight is
// above mk_s2sendump's floor of 1e-5 (q <= 112; the model's own floor is q = 158).
TEST(SpeechEnroll, MixtureWeightsRoundTripThroughMkS2sendump) {
  stereo::testing::TempFolder temp;
  const fs::path model = fs::path(HMI_SPEECH_MODEL_DIR) / "en-us";
  ASSERT_TRUE(plan::SendumpToMixtureWeights(model / "sendump", temp / "mixture_weights"));
  ASSERT_EQ(Shell("pocketsphinx_mdef_convert -text " + (model / "mdef").string() + " " +
                  (temp / "mdef.txt").string()),
            0);
  ASSERT_EQ(Shell("/usr/lib/sphinxtrain/mk_s2sendump -pocketsphinx yes -moddeffn " +
                  (temp / "mdef.txt").string() + " -mixwfn " + (temp / "mixture_weights").string() +
                  " -sendumpfn " + (temp / "sendump").string()),
            0);
  const std::string original = ReadText(model / "sendump"), again = ReadText(temp / "sendump");
  ASSERT_EQ(again.size(), original.size());
  const std::size_t weights = 3u * 128u * 5126u;  // streams x codewords x senones, one byte each
  std::size_t compared = 0, off_by_more = 0;
  for (std::size_t i = original.size() - weights; i < original.size(); ++i) {
    const int q = static_cast<unsigned char>(original[i]);
    const int q_again = static_cast<unsigned char>(again[i]);
    if (q > 112) continue;
    ++compared;
    if (std::abs(q - q_again) > 1) ++off_by_more;
  }
  EXPECT_GT(compared, weights * 8 / 10);
  EXPECT_EQ(off_by_more, 0u);
}
