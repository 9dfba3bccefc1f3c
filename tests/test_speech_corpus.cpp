// The recogniser on a command corpus synthesised at test time (flite and espeak-ng voices,
// clean and with white noise), through the bundled knowledge base's grammar, fed in blocks as
// from a microphone. Prints sentence accuracy, word error rate, deictic accuracy, rejections and
// real-time factor per voice and condition; checks issue 8's goal of >= 95 % of sentences on
// clean flite speech and >= 90 % on the US espeak-ng voices. The rejection goal, >= 80 % of
// out-of-grammar sentences flagged while <= 10 % of in-grammar ones are, is checked as floors at
// what is measured and as the goal where it is met: with the sixth round's rule it holds on all
// six held-out sets (docs/speech.md, Rejection, sixth round). ctest checks the first and sixth
// sets; sets 2-5 are checked by a disabled test, run by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <thread>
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
  static void TearDownTestSuite() {
    recogniser_.reset();
    second_.reset();
  }

  // A second recogniser like the suite's, for a second thread (made on first use).
  static plan::Recogniser* Second() {
    if (!second_) second_ = plan::testing::BundledCommandRecogniser(recogniser_->Options());
    return second_.get();
  }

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
      const auto wav = folder_ / (voice.Label() + "_s" + std::to_string(i) + ".wav");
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

  static std::unique_ptr<plan::Recogniser> recogniser_, second_;
  stereo::testing::TempFolder folder_;
};
std::unique_ptr<plan::Recogniser> SpeechCorpus::recogniser_, SpeechCorpus::second_;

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

// What the rejection made of SENTENCES spoken by VOICES: the deciding scores
// (plan/speech_recogniser.hpp; nothing heard counts as -infinity, rejected at any threshold) and
// the share rejected by the whole rule, the competitor search included.
struct Judged {
  std::vector<double> margins;
  int rejected = 0, n = 0;
  double Rejected() const { return n ? double(rejected) / n : 0.0; }
};
// The voices are shared between two threads, each with its own recogniser (every recording is
// decoded on its own, so the figures do not depend on which one decodes it).
Judged Judge(SpeechCorpus& suite, const std::vector<Voice>& voices,
             const std::vector<std::string>& sentences) {
  std::vector<Score> scores(voices.size());
  plan::Recogniser* second = SpeechCorpus::Second();
  auto work = [&](std::size_t first, plan::Recogniser* recogniser) {
    for (std::size_t k = first; k < voices.size(); k += 2) {
      scores[k] = suite.Run(voices[k], kClean, sentences, recogniser);
    }
  };
  if (second) {
    std::thread other(work, 1, second);
    work(0, nullptr);
    other.join();
  } else {  // (a failure already reported) one thread
    work(0, nullptr);
    work(1, nullptr);
  }
  Judged j;
  for (const Score& s : scores) {
    j.margins.insert(j.margins.end(), s.margins.begin(), s.margins.end());
    for (int i = static_cast<int>(s.margins.size()); i < s.sentences; ++i) {
      j.margins.push_back(-std::numeric_limits<double>::infinity());
    }
    j.rejected += s.rejected;
    j.n += s.sentences;
  }
  return j;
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

// A held-out set decoded: its sentences' judgements and what the sixth round measured there with
// the whole rule (recordings flagged, in / out of grammar; its one held-out run).
struct HeldOutSet {
  const char* name;
  Judged in, out;
  int in_measured, out_measured;
};

const std::vector<Voice>& HeldOutVoices() {
  static const std::vector<Voice> voices = {
      {"flite", "slt"}, {"flite", "kal16"}, {"espeak-ng", "en-us-nyc"}};
  return voices;
}
// The second to sixth sets' voices: the first set's and flite rms.
const std::vector<Voice>& FreshVoices() {
  static const std::vector<Voice> voices = [] {
    std::vector<Voice> v = HeldOutVoices();
    v.push_back({"flite", "rms"});
    return v;
  }();
  return voices;
}

// Prints each set's share flagged by the deciding score alone (at the shipped threshold) and by
// the whole rule, and every set's sorted deciding scores.
void PrintSets(const std::vector<std::tuple<std::string, const Judged*, const Judged*>>& sets,
               double shipped) {
  std::printf("%-28s %24s %24s\n", "set: in / out flagged", "deciding score alone", "whole rule");
  for (const auto& [name, in, out] : sets) {
    std::printf("%-28s %10.1f%% / %8.1f%% %10.1f%% / %8.1f%%\n", name.c_str(),
                100 * FlaggedAt(in->margins, shipped), 100 * FlaggedAt(out->margins, shipped),
                100 * in->Rejected(), 100 * out->Rejected());
  }
  for (const auto& [name, in, out] : sets) {
    for (const auto& [side, j] : {std::pair{"in ", in}, {"out ", out}}) {
      std::vector<double> v = j->margins;
      std::sort(v.begin(), v.end());
      std::printf("  %-20s", (side + name).c_str());
      for (double x : v) std::printf(" %.2f", x);
      std::printf("\n");
    }
  }
}

// The whole rule on a held-out set: recordings flagged, in / out of grammar, at most two more and
// at least two fewer than measured, and issue 8's goal itself (<= 10 % / >= 80 %; it held on all
// six sets when measured).
void CheckSet(const HeldOutSet& set) {
  std::printf(
      "issue 8's goal, %s held-out set: >= 80 %% of out-of-grammar sentences flagged, <= 10 %% "
      "of in-grammar ones; measured (whole rule) %.1f %% / %.1f %%, recordings %d / %d of %d / "
      "%d (the sixth round: %d / %d)\n",
      set.name, 100 * set.out.Rejected(), 100 * set.in.Rejected(), set.in.rejected,
      set.out.rejected, set.in.n, set.out.n, set.in_measured, set.out_measured);
  EXPECT_LE(set.in.rejected, set.in_measured + 2) << set.name;
  EXPECT_GE(set.out.rejected, set.out_measured - 2) << set.name;
  EXPECT_LE(set.in.Rejected(), 0.10) << set.name;
  EXPECT_GE(set.out.Rejected(), 0.80) << set.name;
}

// Issue 8: >= 80 % of out-of-grammar sentences flagged while <= 10 % of in-grammar ones are, on
// sentences the rule was not chosen on. The rule (docs/speech.md, Rejection): the deciding score
// under a threshold, an anti-word in the competitor search's best path, or (sixth round) a word
// of at least 20 frames that fits far worse than free phones. Its threshold and penalty were
// chosen again in the sixth round, on tuning recordings that include espeak-ng en-us-nyc (a
// tuning voice since then, and one of the held-out sets' voices: those sets' sentences, not
// that voice, are held out), and measured once on the six held-out sets: the goal holds on all
// six (the first had missed it by its in-grammar half with the fourth round's rule, 13.3 %).
// The sets: the first (35 + 35), the second (30 + 30, also spoken by flite rms), the third
// (30 + 30, 20 near misses, a command with a word the grammar lacks), the fourth, fifth and sixth
// (30 + 30, 24 near misses each), each written before the round that first measured it was
// tried.
//
// This test, run by ctest, decodes the original tuning half (its three voices), the first set
// (the one that had missed the goal) and the sixth (the newest, clean for both rules): about 600
// recordings. It checks the score's threshold, chosen on the tuning half by the rule that chose
// the shipped default, against the shipped one; the deciding score alone on the first set; the
// whole rule on the tuning half and on both sets, floors about two recordings under what was
// measured and the goal itself. Sets 2-5 (about 960 recordings, 6 minutes or more on a 2-core
// machine) are checked the same way by DISABLED_RejectionOnHeldOutSetsTwoToFive, run by hand
// after a change to the recogniser; ctest lists it as disabled.
TEST_F(SpeechCorpus, RejectionOnHeldOutSentences) {
  namespace t = plan::testing;
  const std::vector<Voice> tuning_voices = {
      {"flite", "awb"}, {"espeak-ng", "en-us"}, {"espeak-ng", "en-us-nyc"}};
  const Judged in_tuning = Judge(*this, tuning_voices, t::InGrammarTuning());
  const Judged out_tuning = Judge(*this, tuning_voices, t::OutOfGrammarTuning());
  const double tuned = TunedThreshold(in_tuning.margins, out_tuning.margins);
  const HeldOutSet first{"first", Judge(*this, HeldOutVoices(), t::InGrammarHeldOut()),
                         Judge(*this, HeldOutVoices(), t::OutOfGrammarHeldOut()), 8, 102};
  const HeldOutSet sixth{"sixth", Judge(*this, FreshVoices(), t::InGrammarSixthHeldOut()),
                         Judge(*this, FreshVoices(), t::OutOfGrammarSixthHeldOut()), 5, 100};
  const double shipped = recogniser_->Options().rejection_margin;
  std::printf("rejection threshold: tuned here %.2f, shipped %.2f; anti-words %zu, penalty %.1f\n",
              tuned, shipped, recogniser_->Options().anti_words,
              recogniser_->Options().anti_word_penalty);
  PrintSets({{"tuning", &in_tuning, &out_tuning},
             {"first held out", &first.in, &first.out},
             {"sixth held out", &sixth.in, &sixth.out}},
            shipped);
  std::printf("original tuning half at the tuned threshold: %.1f %% / %.1f %%\n",
              100 * FlaggedAt(in_tuning.margins, tuned),
              100 * FlaggedAt(out_tuning.margins, tuned));
  EXPECT_NEAR(tuned, shipped, 0.05);
  // The deciding score alone (the sixth round's threshold, 2.09). First held-out set: 5 of 105
  // in-grammar and 83 of 105 out-of-grammar recordings flagged: at most 7, at least 81.
  EXPECT_LE(FlaggedAt(first.in.margins, shipped), 7 / 105.0);
  EXPECT_GE(FlaggedAt(first.out.margins, shipped), 81 / 105.0);
  // The whole rule (the sixth round's: threshold 2.09, penalty 85, the word check). Tuning half,
  // now with espeak-ng en-us-nyc: 5 of 75 in-grammar, 75 of 75 out-of-grammar.
  std::printf("whole rule, tuning half: %d / %d of %d / %d\n", in_tuning.rejected,
              out_tuning.rejected, in_tuning.n, out_tuning.n);
  EXPECT_LE(in_tuning.rejected, 7);
  EXPECT_GE(out_tuning.rejected, 73);
  CheckSet(first);
  CheckSet(sixth);
}

// Held-out sets 2-5 (4 voices, 30 + 30 sentences each), as RejectionOnHeldOutSentences checks
// the first and sixth: the deciding score alone on the second and third, the whole rule and the
// goal on all four. Not run by ctest (about 960 recordings): `test_speech_corpus
// --gtest_also_run_disabled_tests --gtest_filter='*RejectionOnHeldOutSetsTwoToFive'`.
TEST_F(SpeechCorpus, DISABLED_RejectionOnHeldOutSetsTwoToFive) {
  namespace t = plan::testing;
  const HeldOutSet second{"second", Judge(*this, FreshVoices(), t::InGrammarFreshHeldOut()),
                          Judge(*this, FreshVoices(), t::OutOfGrammarFreshHeldOut()), 6, 113};
  const HeldOutSet third{"third", Judge(*this, FreshVoices(), t::InGrammarThirdHeldOut()),
                         Judge(*this, FreshVoices(), t::OutOfGrammarThirdHeldOut()), 4, 102};
  const HeldOutSet fourth{"fourth", Judge(*this, FreshVoices(), t::InGrammarFourthHeldOut()),
                          Judge(*this, FreshVoices(), t::OutOfGrammarFourthHeldOut()), 6, 106};
  const HeldOutSet fifth{"fifth", Judge(*this, FreshVoices(), t::InGrammarFifthHeldOut()),
                         Judge(*this, FreshVoices(), t::OutOfGrammarFifthHeldOut()), 6, 102};
  const double shipped = recogniser_->Options().rejection_margin;
  PrintSets({{"second held out", &second.in, &second.out},
             {"third held out", &third.in, &third.out},
             {"fourth held out", &fourth.in, &fourth.out},
             {"fifth held out", &fifth.in, &fifth.out}},
            shipped);
  // The deciding score alone (2.09). Second set: 4 of 120 in-grammar and 80 of 120
  // out-of-grammar recordings flagged; third: 3 and 43.
  EXPECT_LE(FlaggedAt(second.in.margins, shipped), 6 / 120.0);
  EXPECT_GE(FlaggedAt(second.out.margins, shipped), 78 / 120.0);
  EXPECT_LE(FlaggedAt(third.in.margins, shipped), 5 / 120.0);
  EXPECT_GE(FlaggedAt(third.out.margins, shipped), 41 / 120.0);
  for (const HeldOutSet* set : {&second, &third, &fourth, &fifth}) CheckSet(*set);
}

// The rejection rounds' tuning tool (docs/speech.md, Rejection, fifth and sixth rounds), not run
// by ctest: `test_speech_corpus --gtest_also_run_disabled_tests
// --gtest_filter='*RejectionTuningGrid'` with HMI_REJECTION_GRID="D,P,Q[,T] ..." decodes the
// tuning sentences (the original half and the near-miss addition, the tuning voices and those of
// HMI_GRID_VOICES="engine:name ...") once for each setting, D anti_word_min_distance, P
// anti_word_penalty, Q anti_word_penalty_per_phone, T rejection_margin (HMI_GRID_WORD_CHECK="L,W":
// word_check_frames, word_check_margin), and prints the recordings flagged by the whole rule and
// by the anti-word alone; HMI_GRID_DUMP=1 adds a line per recording (deciding score, anti-words,
// the deciding decode's word margins and lengths); HMI_GRID_ACCURACY=1 adds the accuracy
// corpus's clean flite and US espeak-ng voices (accepted and rejected). HMI_GRID_HELD_OUT="K ..."
// (HMI_GRID_FIFTH=1: "5") decodes held-out sets K with their voices in place of the tuning
// sentences: the sixth round's single held-out measurement of its choice, and the shipped rule's
// figures on a set once a round's choice was fixed.
TEST_F(SpeechCorpus, DISABLED_RejectionTuningGrid) {
  namespace t = plan::testing;
  const char* grid = std::getenv("HMI_REJECTION_GRID");
  ASSERT_TRUE(grid) << "HMI_REJECTION_GRID is not set";
  const bool accuracy = std::getenv("HMI_GRID_ACCURACY") != nullptr;
  const bool dump = std::getenv("HMI_GRID_DUMP") != nullptr;
  std::vector<Voice> tuning_voices = {{"flite", "awb"}, {"espeak-ng", "en-us"}};
  if (const char* more = std::getenv("HMI_GRID_VOICES")) {  // "engine:name ...", more tuning voices
    std::stringstream voices(more);
    for (std::string v; voices >> v;) {
      tuning_voices.push_back({v.substr(0, v.find(':')), v.substr(v.find(':') + 1)});
    }
  }
  // What is decoded: the tuning sentences (tags "in", "out"), or held-out sets K with their voices
  // (tags "inK", "outK").
  struct Part {
    std::string name;
    std::vector<Voice> voices;
    std::vector<std::string> in, out;
  };
  std::vector<Part> parts(1,
                          {"tuning", tuning_voices, t::InGrammarTuning(), t::OutOfGrammarTuning()});
  Part& tuning = parts.front();
  tuning.in.insert(tuning.in.end(), t::InGrammarNearMissTuning().begin(),
                   t::InGrammarNearMissTuning().end());
  tuning.out.insert(tuning.out.end(), t::OutOfGrammarNearMissTuning().begin(),
                    t::OutOfGrammarNearMissTuning().end());
  std::string held = std::getenv("HMI_GRID_FIFTH") ? "5" : "";
  if (const char* sets = std::getenv("HMI_GRID_HELD_OUT")) held = sets;
  if (!held.empty()) {
    const std::vector<Voice>&first = HeldOutVoices(), &four = FreshVoices();
    const std::vector<Part> sets = {
        {"1", first, t::InGrammarHeldOut(), t::OutOfGrammarHeldOut()},
        {"2", four, t::InGrammarFreshHeldOut(), t::OutOfGrammarFreshHeldOut()},
        {"3", four, t::InGrammarThirdHeldOut(), t::OutOfGrammarThirdHeldOut()},
        {"4", four, t::InGrammarFourthHeldOut(), t::OutOfGrammarFourthHeldOut()},
        {"5", four, t::InGrammarFifthHeldOut(), t::OutOfGrammarFifthHeldOut()},
        {"6", four, t::InGrammarSixthHeldOut(), t::OutOfGrammarSixthHeldOut()}};
    parts.clear();
    std::stringstream chosen(held);
    for (std::size_t k; chosen >> k;) {
      ASSERT_TRUE(k >= 1 && k <= sets.size()) << held;
      parts.push_back(sets[k - 1]);
    }
  }
  std::stringstream configs(grid);
  for (std::string config; configs >> config;) {
    plan::RecogniserOptions options = recogniser_->Options();
    double distance = 1.0;
    ASSERT_GE(std::sscanf(config.c_str(), "%lf,%lf,%lf,%lf", &distance, &options.anti_word_penalty,
                          &options.anti_word_penalty_per_phone, &options.rejection_margin),
              3)
        << config;
    options.anti_word_min_distance = static_cast<std::size_t>(distance);
    if (const char* check = std::getenv("HMI_GRID_WORD_CHECK")) {  // "L,W": the per-word check
      double frames = 0.0;
      ASSERT_EQ(std::sscanf(check, "%lf,%lf", &frames, &options.word_check_margin), 2);
      options.word_check_frames = static_cast<std::size_t>(frames);
    }
    std::unique_ptr<plan::Recogniser> recognisers[2] = {t::BundledCommandRecogniser(options),
                                                        t::BundledCommandRecogniser(options)};
    ASSERT_TRUE(recognisers[0] && recognisers[1]);
    // Per list and voice: rejected by the whole rule, by an anti-word, and what was flagged.
    struct Count {
      int n = 0, rule = 0, anti = 0, right = 0, accepted = 0;
      std::vector<std::string> flagged;
    };
    auto count = [&](const std::vector<Voice>& voices, const std::vector<std::string>& sentences,
                     const std::string& tag) {
      std::vector<Count> counts(voices.size());
      auto work = [&](std::size_t first) {
        for (std::size_t k = first; k < voices.size(); k += 2) {
          for (std::size_t i = 0; i < sentences.size(); ++i) {
            const auto wav = folder_ / (tag + std::to_string(k) + "_" + std::to_string(i) + ".wav");
            EXPECT_TRUE(t::Synthesise(voices[k], sentences[i], wav));
            auto audio = plan::ReadSpeechWav(wav);
            ASSERT_TRUE(audio) << audio.error().message;
            const plan::Utterance u = recognisers[first]->Decode(
                t::Condition(audio->samples, kClean, 1000u + unsigned(i)));
            if (dump) {  // one line per recording: what the rule's parts saw
              std::string words;
              for (std::size_t w = 0; w < u.deciding_word_margins.size(); ++w) {
                words += " " + std::to_string(u.deciding_word_margins[w]).substr(0, 6) + ":" +
                         std::to_string(
                             w < u.deciding_word_frames.size() ? u.deciding_word_frames[w] : 0);
              }
              std::printf("rec|%s|%s|%s|%s|%d|%.3f|%zu|%s|%s\n", tag.c_str(),
                          voices[k].Label().c_str(), sentences[i].c_str(), u.best_guess.c_str(),
                          int(u.understood), u.deciding_score.value_or(-1e9),
                          u.anti_words_used.value_or(0), u.competitor_guess.c_str(), words.c_str());
            }
            Count& c = counts[k];
            ++c.n;
            const bool right = u.best_guess == sentences[i];
            c.right += right;
            c.accepted += right && u.understood;
            c.rule += !u.understood;
            c.anti += u.anti_words_used.value_or(0) > 0;
            if (!u.understood) {
              c.flagged.push_back(voices[k].Label() + " " + sentences[i] + " -> " + u.best_guess +
                                  " / " + (u.competitor_guess.empty() ? "-" : u.competitor_guess));
            }
          }
        }
      };
      std::thread other(work, 1);
      work(0);
      other.join();
      Count total;
      for (const Count& c : counts) {
        total.n += c.n, total.rule += c.rule, total.anti += c.anti;
        total.right += c.right, total.accepted += c.accepted;
        total.flagged.insert(total.flagged.end(), c.flagged.begin(), c.flagged.end());
      }
      return total;
    };
    for (const Part& part : parts) {
      const std::string suffix = part.name == "tuning" ? "" : part.name;
      const Count ci = count(part.voices, part.in, "in" + suffix);
      const Count co = count(part.voices, part.out, "out" + suffix);
      std::printf(
          "grid %s (anti-words %zu): %s in %d / %d flagged (anti-word %d), out %d / %d "
          "(anti-word %d)\n",
          config.c_str(), options.anti_words, part.name.c_str(), ci.rule, ci.n, ci.anti, co.rule,
          co.n, co.anti);
      for (const std::string& f : ci.flagged) std::printf("    in flagged: %s\n", f.c_str());
      for (const std::string& f : co.flagged) std::printf("    out flagged: %s\n", f.c_str());
    }
    if (accuracy) {
      const Count fl = count(kFlite, t::CommandCorpus(), "fl");
      const Count us =
          count({{"espeak-ng", "en-us"}, {"espeak-ng", "en-us-nyc"}}, t::CommandCorpus(), "us");
      std::printf(
          "grid %s accuracy: flite %d / %d right, %d accepted, %d rejected; US %d / %d "
          "right, %d accepted, %d rejected\n",
          config.c_str(), fl.right, fl.n, fl.accepted, fl.rule, us.right, us.n, us.accepted,
          us.rule);
      for (const std::string& f : us.flagged) std::printf("    US rejected: %s\n", f.c_str());
    }
    std::fflush(stdout);
  }
}

}  // namespace
