// hmi-listen end to end, as a user runs it: typed text, a synthesised recording, an 8 kHz
// recording (resampled), out-of-grammar speech, silence, and bad input (missing, empty,
// truncated, stereo, non-WAV files; a missing output folder): exit 2 with one line on stderr
// naming the file, and no output file left behind.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "plan/speech_audio.hpp"
#include "plan/speech_recogniser.hpp"
#include "speech_corpus.hpp"
#include "stereo/file_io.hpp"
#include "temp_folder.hpp"
#include "tool_run.hpp"

namespace {

using stereo::testing::Contains;
using stereo::testing::RunTool;
using stereo::testing::TempFolder;

nlohmann::json ReadJson(const std::filesystem::path& file) {
  auto text = stereo::ReadTextFile(file);
  EXPECT_TRUE(text) << text.error().message;
  return text.has_value() ? nlohmann::json::parse(*text) : nlohmann::json();
}

// One stderr line naming WHAT, exit 2, no JSON written.
void ExpectBadInput(const stereo::testing::ToolRun& run, const std::string& what,
                    const TempFolder& folder) {
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_TRUE(Contains(run.err, what));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_FALSE(std::filesystem::exists(folder / "out.json"));
}

std::string Out(const TempFolder& f) { return " --json '" + (f / "out.json").string() + "'"; }

TEST(HmiListen, TypedTextHasTheDatasetKeys) {
  TempFolder f;
  const auto run = RunTool(HMI_LISTEN, "--text 'put my-cup there'" + Out(f), f.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = ReadJson(f / "out.json");
  EXPECT_EQ(j["text"], "put my cup there");
  EXPECT_EQ(j["command"], "put my-cup there");
  EXPECT_EQ(j["understood"], true);
  EXPECT_TRUE(j["reason"].is_null());
  EXPECT_EQ(j["confidence"], 1.0);
  ASSERT_EQ(j["words"].size(), 4u);
  EXPECT_EQ(j["words"][0]["word"], "put");
  EXPECT_TRUE(j["words"][0]["start"].is_null());
  EXPECT_EQ(TempFolder::Listing(f.path()), "out.json");

  const auto oog = RunTool(HMI_LISTEN, "--text 'put the cup under the table'" + Out(f), f.path());
  ASSERT_EQ(oog.code, 0) << oog.err;
  const auto k = ReadJson(f / "out.json");
  EXPECT_EQ(k["understood"], false);
  EXPECT_TRUE(Contains(k["reason"].get<std::string>(), "'under'"));
  EXPECT_EQ(k["best_guess"], "put the cup under the table");
  // An extra noun (a DomainBase label) is speakable and typeable.
  EXPECT_EQ(
      RunTool(HMI_LISTEN, "--text 'move the kettle here' --noun kettle" + Out(f), f.path()).code,
      0);
  EXPECT_EQ(ReadJson(f / "out.json")["understood"], true);
}

// A 16 kHz and an 8 kHz recording of the same command: both decoded, times on the file's clock.
TEST(HmiListen, RecordingAtSixteenAndEightKilohertz) {
  TempFolder f;
  const auto raw = f / "raw.wav";
  ASSERT_TRUE(plan::testing::Synthesise({"flite", "slt"}, "put that there", raw));
  auto audio = plan::ReadSpeechWav(raw);
  ASSERT_TRUE(audio);
  // Where the voice starts: the first sample above -36 dBFS, after 0.5 s of quiet added.
  const auto loud = std::find_if(audio->samples.begin(), audio->samples.end(),
                                 [](std::int16_t v) { return std::abs(v) > 500; });
  const double onset = 0.5 + double(loud - audio->samples.begin()) / plan::kSpeechSampleRate;
  ASSERT_TRUE(plan::WriteSpeechWav(f / "said.wav",
                                   plan::testing::Condition(audio->samples, INFINITY, 3, 0.5)));
  ASSERT_EQ(std::system(("sox '" + (f / "said.wav").string() + "' -r 8000 '" +
                         (f / "said8k.wav").string() + "'")
                            .c_str()),
            0);
  for (const char* name : {"said.wav", "said8k.wav"}) {
    const auto run = RunTool(HMI_LISTEN, "--wav '" + (f / name).string() + "'" + Out(f), f.path());
    ASSERT_EQ(run.code, 0) << run.err;
    const auto j = ReadJson(f / "out.json");
    EXPECT_EQ(j["text"], "put that there") << name << ": " << j.dump();
    EXPECT_EQ(j["understood"], true) << name << ": " << j.dump();
    ASSERT_EQ(j["words"].size(), 3u) << name;
    const double start = j["words"][0]["start"];
    EXPECT_NEAR(start, onset, 0.1) << name;
    EXPECT_GT(j["words"][2]["end"].get<double>(), j["words"][2]["start"].get<double>());
    EXPECT_GT(j["confidence"].get<double>(), 0.5);
    // The word check's margin (from the deciding decode, which need not be the one that gave
    // the words and worst_word_margin): "there" lasts over 20 frames, and an understood command
    // passed the check.
    ASSERT_TRUE(j["scores"].contains("long_word_margin")) << name << ": " << j.dump();
    EXPECT_GE(j["scores"]["long_word_margin"].get<double>(),
              plan::RecogniserOptions{}.word_check_margin)
        << name;
    // Reported (speed is a benchmark's business, not a test's: under load it varies).
    EXPECT_GT(j["real_time_factor"].get<double>(), 0.0);
  }
}

// Speech outside the grammar is "not understood" with the best guess and the reason; silence is
// not understood either. The threshold is given (1.0) so that this pins the mechanism; the
// default's rates are measured by test_speech_corpus.
TEST(HmiListen, OutOfGrammarSpeechAndSilence) {
  TempFolder f;
  ASSERT_TRUE(plan::testing::Synthesise({"flite", "rms"}, "what time is it", f / "raw.wav"));
  auto audio = plan::ReadSpeechWav(f / "raw.wav");
  ASSERT_TRUE(audio);
  ASSERT_TRUE(
      plan::WriteSpeechWav(f / "oog.wav", plan::testing::Condition(audio->samples, INFINITY, 4)));
  auto run =
      RunTool(HMI_LISTEN, "--rejection-margin 1 --wav '" + (f / "oog.wav").string() + "'" + Out(f),
              f.path());
  ASSERT_EQ(run.code, 0) << run.err;
  auto j = ReadJson(f / "out.json");
  EXPECT_EQ(j["understood"], false) << j.dump();
  EXPECT_EQ(j["text"], "");
  EXPECT_FALSE(j["best_guess"].get<std::string>().empty());
  EXPECT_TRUE(Contains(j["reason"].get<std::string>(), "out of grammar"));

  ASSERT_TRUE(plan::WriteSpeechWav(
      f / "quiet.wav", plan::testing::Condition(std::vector<std::int16_t>(16000, 0), INFINITY, 5)));
  run = RunTool(HMI_LISTEN, "--wav '" + (f / "quiet.wav").string() + "'" + Out(f), f.path());
  ASSERT_EQ(run.code, 0) << run.err;
  j = ReadJson(f / "out.json");
  EXPECT_EQ(j["understood"], false) << j.dump();
  EXPECT_FALSE(j["reason"].is_null());
}

TEST(HmiListen, BadInputIsOneLineAndExitTwo) {
  TempFolder f;
  auto wav = [&](const std::string& name) {
    return "--wav '" + (f / name).string() + "'" + Out(f);
  };
  ExpectBadInput(RunTool(HMI_LISTEN, wav("missing.wav"), f.path()), "missing.wav: no such file", f);
  std::ofstream(f / "empty.wav").close();
  ExpectBadInput(RunTool(HMI_LISTEN, wav("empty.wav"), f.path()), "empty.wav: empty file", f);
  std::ofstream(f / "notes.wav") << "this is not audio\n";
  ExpectBadInput(RunTool(HMI_LISTEN, wav("notes.wav"), f.path()), "notes.wav: not a WAV file", f);
  // Another audio format (FLAC) and a stereo WAV, made by sox from a real recording.
  ASSERT_TRUE(plan::testing::Synthesise({"flite", "slt"}, "stop", f / "stop.wav"));
  const std::string stop = "'" + (f / "stop.wav").string() + "'";
  ASSERT_EQ(std::system(("sox " + stop + " '" + (f / "stop.flac").string() + "'").c_str()), 0);
  ASSERT_EQ(std::system(("sox " + stop + " -c 2 '" + (f / "stereo.wav").string() + "'").c_str()),
            0);
  ExpectBadInput(RunTool(HMI_LISTEN, wav("stop.flac"), f.path()), "stop.flac: not a WAV file", f);
  ExpectBadInput(RunTool(HMI_LISTEN, wav("stereo.wav"), f.path()), "stereo.wav: 2 channels", f);
  // A WAV cut inside its header.
  {
    auto bytes = stereo::ReadTextFile(f / "stop.wav");
    ASSERT_TRUE(bytes);
    std::ofstream(f / "cut.wav", std::ios::binary) << bytes->substr(0, 30);
  }
  ExpectBadInput(RunTool(HMI_LISTEN, wav("cut.wav"), f.path()), "cut.wav", f);
  // Output folder missing; no input given; both given.
  const auto no_folder = RunTool(
      HMI_LISTEN, "--text stop --json '" + (f / "nowhere" / "out.json").string() + "'", f.path());
  EXPECT_EQ(no_folder.code, 2);
  EXPECT_TRUE(Contains(no_folder.err, "does not exist"));
  EXPECT_EQ(RunTool(HMI_LISTEN, Out(f), f.path()).code, 2);
  EXPECT_EQ(RunTool(HMI_LISTEN, "--text stop --wav " + stop + Out(f), f.path()).code, 2);
}

// A WAV whose data chunk is cut short still decodes what it holds (libsndfile reads the rest).
TEST(HmiListen, TruncatedRecordingDecodesWhatItHolds) {
  TempFolder f;
  ASSERT_TRUE(plan::testing::Synthesise({"flite", "slt"}, "put that there", f / "full.wav"));
  auto bytes = stereo::ReadTextFile(f / "full.wav");
  ASSERT_TRUE(bytes);
  std::ofstream(f / "half.wav", std::ios::binary) << bytes->substr(0, bytes->size() / 2);
  const auto run =
      RunTool(HMI_LISTEN, "--wav '" + (f / "half.wav").string() + "'" + Out(f), f.path());
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(ReadJson(f / "out.json").contains("understood"));
}

// No microphone here: --microphone fails with one clear line (a machine with one captures).
TEST(HmiListen, MicrophoneWithoutADeviceFailsClearly) {
  TempFolder f;
  const auto run = RunTool(HMI_LISTEN, "--microphone --device hw:97,0", f.path());
  EXPECT_EQ(run.code, 2);
  EXPECT_TRUE(Contains(run.err, "microphone 'hw:97,0'"));
}

}  // namespace
