// The recogniser on a command corpus synthesised at test time (flite and espeak-ng voices,
// clean and with white noise), through the bundled knowledge base's grammar, fed in blocks as
// from a microphone. Prints sentence accuracy, word error rate, deictic accuracy, rejections and
// real-time factor per voice and condition; checks issue 8's goal of >= 95 % of sentences on
// clean flite speech and >= 90 % on the US espeak-ng voices. The rejection goal, >= 80 % of
// out-of-grammar sentences flagged while <= 10 % of in-grammar ones are, is not met and is a
// floor at what is measured, so that a regression shows (the goal stays open in the issue): on
// the first held-out set 86.7 % / 9.5 % (met), on the second and third, written before the
// current rule was measured on them, 70.8 % / 3.3 % and 39.2 % / 4.2 % (near misses, commands
// with a word the grammar lacks, are mostly let through).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>

#include "plan/knowledge.hpp"
#include "plan/speech_grammar.hpp"
#include "speech_corpus.hpp"
#include "temp_folder.hpp"

namespace {

using plan::testing::Score;
using plan::testing::Voice;

constexpr double kClean = std::numeric_limits<double>::infinity();

class SpeechCorpus : public ::testing::Test {
 public:
  static void SetUpTestSuite() {
    auto kb = plan::LoadKnowledgeBase(HMI_SOURCE_DIR "/libplan/kb");
    ASSERT_TRUE(kb) << kb.error().message;
    auto r = plan::Recogniser::Create();
    ASSERT_TRUE(r) << r.error().message;
    recogniser_ = std::move(*r);
    const plan::CommandGrammar grammar =
        plan::BuildCommandGrammar(*kb, nullptr, {}, recogniser_->Dictionary());
    ASSERT_TRUE(grammar.unspeakable.empty());
    auto set = recogniser_->SetGrammar(grammar);
    ASSERT_TRUE(set) << set.error().message;
  }
  static void TearDownTestSuite() { recogniser_.reset(); }

  // A recogniser whose cepstral mean carries over from one recording to the next, as in a
  // microphone session (RecogniserOptions::reset_cepstral_mean = false).
  static std::unique_ptr<plan::Recogniser> SessionRecogniser() {
    plan::RecogniserOptions session = recogniser_->Options();
    session.reset_cepstral_mean = false;
    return plan::testing::BundledCommandRecogniser(session);
  }

  // Every sentence of SENTENCES spoken by VOICE, clean, decoded.
  Score Decode(const Voice& voice, const std::vector<std::string>& sentences) {
    return Run(voice, kClean, sentences);
  }
  // Every sentence of SENTENCES spoken by VOICE at SNR_DB, decoded.
  Score Run(const Voice& voice, double snr_db, const std::vector<std::string>& sentences,
            plan::Recogniser* recogniser = nullptr) {
    if (!recogniser) recogniser = recogniser_.get();
    Score score;
    score.label = voice.Label() +
                  (std::isfinite(snr_db) ? " " + std::to_string(int(snr_db)) + "dB" : " clean");
    for (std::size_t i = 0; i < sentences.size(); ++i) {
      const auto wav = folder_ / ("s" + std::to_string(i) + ".wav");
      EXPECT_TRUE(plan::testing::Synthesise(voice, sentences[i], wav)) << voice.Label();
      auto audio = plan::ReadSpeechWav(wav);
      if (!audio) {
        ADD_FAILURE() << audio.error().message;
        continue;
      }
      const auto samples = plan::testing::Condition(audio->samples, snr_db, 1000u + unsigned(i));
      score.Add(sentences[i], recogniser->Decode(samples));
    }
    return score;
  }

  Score RunAll(const std::vector<Voice>& voices, const std::vector<double>& snrs,
               const std::string& label, plan::Recogniser* recogniser = nullptr) {
    Score total;
    total.label = label;
    plan::testing::PrintHeader();
    for (const Voice& v : voices) {
      for (double snr : snrs) {
        if (recogniser) Run(v, snr, {"yes", "no"}, recogniser);  // the mean adapts to the room
        const Score s = Run(v, snr, plan::testing::CommandCorpus(), recogniser);
        plan::testing::Print(s);
        total.Merge(s);
      }
    }
    total.mistakes.clear();
    plan::testing::Print(total);
    return total;
  }

  static std::unique_ptr<plan::Recogniser> recogniser_;
  stereo::testing::TempFolder folder_;
};
std::unique_ptr<plan::Recogniser> SpeechCorpus::recogniser_;

const std::vector<Voice> kFlite = {
    {"flite", "slt"}, {"flite", "rms"}, {"flite", "awb"}, {"flite", "kal16"}};

// Issue 8's goal: >= 95 % of the sentences exactly right on clean flite speech.
TEST_F(SpeechCorpus, CleanFliteVoicesMeetTheGoal) {
  const Score total = RunAll(kFlite, {kClean}, "flite clean, all");
  EXPECT_GE(total.SentenceAccuracy(), 0.95);
}

// Issue 8's goal: >= 90 % of the sentences exactly right on the US espeak-ng voices (90.6 %, 58 of
// 64, when this was written, with the combined noise floors and the non-rhotic variants; 78.1 %
// before; docs/speech.md). Met by one sentence: the check is the goal itself.
TEST_F(SpeechCorpus, CleanUsEspeakVoicesMeetTheGoal) {
  const Score total = RunAll({{"espeak-ng", "en-us"}, {"espeak-ng", "en-us-nyc"}}, {kClean},
                             "espeak-ng US clean, all");
  std::printf("issue 8's goal for the US espeak-ng voices: 90 %%; measured %.1f %%\n",
              100 * total.SentenceAccuracy());
  EXPECT_GE(total.SentenceAccuracy(), 0.90);
}

// Other espeak-ng voices (British, Caribbean) and a slow US voice: reported, no goal in the
// issue; the floor is far under what they score (about 30 %) and far over what a broken front
// end or grammar gives (next to nothing).
TEST_F(SpeechCorpus, OtherEspeakVoicesAreReported) {
  const Score total =
      RunAll({{"espeak-ng", "en-gb"}, {"espeak-ng", "en-029"}, {"espeak-ng", "en-us", 130}},
             {kClean}, "espeak-ng other, all");
  EXPECT_GE(total.SentenceAccuracy(), 0.15);
}

// White noise at 20 and 10 dB SNR (on the speech's power): reported, no goal in the issue. Each
// recording starts from the model's clean-speech cepstral mean, as a first utterance would; the
// live mean of a session (carried across utterances, two warm-up words) is reported beside it.
// The floors only catch a decoder that stops hearing anything.
TEST_F(SpeechCorpus, NoiseIsReported) {
  const Score at20 = RunAll({{"flite", "slt"}, {"espeak-ng", "en-us"}}, {20.0}, "20 dB, all");
  const Score at10 = RunAll({{"flite", "slt"}}, {10.0}, "10 dB, all");
  auto adapted = SessionRecogniser();
  ASSERT_TRUE(adapted);
  const Score session20 = RunAll({{"flite", "slt"}, {"espeak-ng", "en-us"}}, {20.0},
                                 "20 dB, all, session mean", adapted.get());
  EXPECT_GE(at20.SentenceAccuracy(), 0.15);
  EXPECT_GE(session20.SentenceAccuracy(), 0.15);
  EXPECT_GE(at20.SentenceAccuracy() + 0.05, at10.SentenceAccuracy());
}

// The rejection scores (plan/speech_recogniser.hpp) of SENTENCES spoken by VOICES; nothing heard
// counts as -infinity (rejected at any threshold).
std::vector<double> Margins(SpeechCorpus& suite, const std::vector<Voice>& voices,
                            const std::vector<std::string>& sentences) {
  std::vector<double> margins;
  for (const Voice& v : voices) {
    const Score s = suite.Decode(v, sentences);
    margins.insert(margins.end(), s.margins.begin(), s.margins.end());
    for (int i = static_cast<int>(s.margins.size()); i < s.sentences; ++i) {
      margins.push_back(-std::numeric_limits<double>::infinity());
    }
  }
  return margins;
}

double FlaggedAt(const std::vector<double>& margins, double threshold) {
  const auto n =
      std::count_if(margins.begin(), margins.end(), [&](double m) { return m < -threshold; });
  return margins.empty() ? 0.0 : double(n) / double(margins.size());
}

// The threshold rule that chose the shipped default (docs/speech.md), as a rejection margin: the
// middle of the thresholds that meet issue 8's goal on the tuning sentences, between the
// strictest that flags at most 10 % of IN and the loosest that flags at least 80 % of OUT (where
// none meets it, the first of the two).
double TunedThreshold(std::vector<double> in, std::vector<double> out) {
  std::sort(in.begin(), in.end());
  std::sort(out.begin(), out.end());
  const double strictest = in[static_cast<std::size_t>(0.10 * double(in.size()))];
  const double loosest = out[static_cast<std::size_t>(std::ceil(0.80 * double(out.size()))) - 1];
  return loosest < strictest ? -(strictest + loosest) / 2.0 : -strictest + 1e-9;
}

// Issue 8: >= 80 % of out-of-grammar sentences flagged while <= 10 % of in-grammar ones are, on
// sentences (and voices) the threshold was not chosen on. NOT MET: when this was written the
// first held-out set (35 + 35 sentences, looked at in earlier rounds) met it, 86.7 % / 9.5 %, but
// the second (30 + 30 sentences written before this rule was measured on them, also spoken by
// flite rms) did not: 70.8 % of its out-of-grammar sentences flagged (the misses mostly near
// misses, a command with a word the grammar lacks), 3.3 % of its in-grammar ones; nor the third
// (30 + 30, written after the second was measured, 20 of its 30 out-of-grammar sentences near
// misses): 39.2 % / 4.2 %. The floors stand about two sentences under what was measured (before
// this rule, on the first two sets: 76.2 % / 13.3 % and 71.7 % / 8.3 %). The score compared is the
// deciding floor's (Utterance::deciding_score), whichever combined decode gave the words. The
// threshold is chosen on the tuning half here too, by the rule that chose the shipped default,
// and must agree with it.
TEST_F(SpeechCorpus, RejectionOnHeldOutSentences) {
  const std::vector<Voice> tuning_voices = {{"flite", "awb"}, {"espeak-ng", "en-us"}};
  const std::vector<Voice> held_out_voices = {
      {"flite", "slt"}, {"flite", "kal16"}, {"espeak-ng", "en-us-nyc"}};
  std::vector<Voice> fresh_voices = held_out_voices;
  fresh_voices.push_back({"flite", "rms"});
  const auto in_tuning = Margins(*this, tuning_voices, plan::testing::InGrammarTuning());
  const auto out_tuning = Margins(*this, tuning_voices, plan::testing::OutOfGrammarTuning());
  const double tuned = TunedThreshold(in_tuning, out_tuning);
  const auto in_held = Margins(*this, held_out_voices, plan::testing::InGrammarHeldOut());
  const auto out_held = Margins(*this, held_out_voices, plan::testing::OutOfGrammarHeldOut());
  const auto in_fresh = Margins(*this, fresh_voices, plan::testing::InGrammarFreshHeldOut());
  const auto out_fresh = Margins(*this, fresh_voices, plan::testing::OutOfGrammarFreshHeldOut());
  const auto in_third = Margins(*this, fresh_voices, plan::testing::InGrammarThirdHeldOut());
  const auto out_third = Margins(*this, fresh_voices, plan::testing::OutOfGrammarThirdHeldOut());
  const double shipped = recogniser_->Options().rejection_margin;
  std::printf("rejection threshold: tuned here %.2f, shipped %.2f\n", tuned, shipped);
  std::printf("%-32s %12s %12s\n", "set", "in-grammar", "out-of-gr.");
  for (const auto& [name, in, out, threshold] :
       {std::tuple{"tuning (tuned threshold)", &in_tuning, &out_tuning, tuned},
        {"held out (tuned threshold)", &in_held, &out_held, tuned},
        {"held out (shipped)", &in_held, &out_held, shipped},
        {"second held out (shipped)", &in_fresh, &out_fresh, shipped},
        {"third held out (shipped)", &in_third, &out_third, shipped}}) {
    std::printf("%-32s %11.1f%% %11.1f%%\n", name, 100 * FlaggedAt(*in, threshold),
                100 * FlaggedAt(*out, threshold));
  }
  for (const auto& [name, m] : {std::pair{"in tuning", &in_tuning},
                                {"out tuning", &out_tuning},
                                {"in held out", &in_held},
                                {"out held out", &out_held},
                                {"in 2nd held", &in_fresh},
                                {"out 2nd held", &out_fresh},
                                {"in 3rd held", &in_third},
                                {"out 3rd held", &out_third}}) {
    std::vector<double> v = *m;
    std::sort(v.begin(), v.end());
    std::printf("  %-14s", name);
    for (double x : v) std::printf(" %.2f", x);
    std::printf("\n");
  }
  EXPECT_NEAR(tuned, shipped, 0.05);
  std::printf(
      "issue 8's goal, held out: >= 80 %% of out-of-grammar sentences flagged, <= 10 %% of "
      "in-grammar ones; measured %.1f %% / %.1f %% (first set), %.1f %% / %.1f %% (second), "
      "%.1f %% / %.1f %% (third)\n",
      100 * FlaggedAt(out_held, shipped), 100 * FlaggedAt(in_held, shipped),
      100 * FlaggedAt(out_fresh, shipped), 100 * FlaggedAt(in_fresh, shipped),
      100 * FlaggedAt(out_third, shipped), 100 * FlaggedAt(in_third, shipped));
  // First held-out set: 10 of 105 in-grammar and 91 of 105 out-of-grammar sentences flagged when
  // this was written (the goal holds); the floors allow two sentences either way: at most 12, at
  // least 89.
  EXPECT_LE(FlaggedAt(in_held, shipped), 0.12);
  EXPECT_GE(FlaggedAt(out_held, shipped), 0.84);
  // Second held-out set: 4 of 120 and 85 of 120 (the out-of-grammar half is not met): at most 7,
  // at least 82.
  EXPECT_LE(FlaggedAt(in_fresh, shipped), 0.06);
  EXPECT_GE(FlaggedAt(out_fresh, shipped), 0.68);
  // Third held-out set (two thirds of its out-of-grammar sentences near misses): 5 of 120 and 47
  // of 120: at most 7, at least 45.
  EXPECT_LE(FlaggedAt(in_third, shipped), 0.06);
  EXPECT_GE(FlaggedAt(out_third, shipped), 0.37);
}

}  // namespace
