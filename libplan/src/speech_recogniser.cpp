// The pocketsphinx recogniser with phone-loop rejection (plan/speech_recogniser.hpp).
//
// Facts about Debian's pocketsphinx 5prealpha this relies on: ps_default_search_args is not
// called (it would load the large language model); words are checked before the grammar is
// loaded; a named search must be activated with ps_set_search; ps_start_stream per recording
// restarts the frame count (times run on across recordings otherwise); -remove_silence no keeps
// pauses in the frame count, so word times stay on the audio's clock; segments include <sil>,
// <s>, </s>, (NULL), fillers and variants such as "can(2)"; the phone loop needs -allphone_ci
// yes to be fast. This file includes no OpenCV: sphinxbase's int64 clashes with OpenCV's.
#include "plan/speech_recogniser.hpp"

#include <cmn.h>
#include <err.h>
#include <feat.h>
#include <fsg_model.h>
#include <logmath.h>
#include <pocketsphinx.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "speech_graphs.hpp"

namespace plan {
namespace {

using speech_graphs::AntiWords;
using speech_graphs::BaseWord;
using speech_graphs::CompileWithNonRhoticVariants;
using speech_graphs::IsFiller;
using speech_graphs::LookUp;
using speech_graphs::PhoneCount;
using speech_graphs::WithAntiWords;

constexpr double kFramesPerSecond = 100.0;  // -frate 100
// Path scores are in the decoder's log base with acoustic scores shifted right by
// SENSCR_SHIFT = 10 bits (pocketsphinx's acmod), so a score unit is 2^10 log-base units.
constexpr double kScoreScale = 1024.0;

std::filesystem::path ModelFolder() { return HMI_SPEECH_MODEL_DIR; }

// A decoder with the acoustic model, no search loaded yet; ARGS: extra "-name value" pairs.
ps_decoder_t* NewDecoder(const std::string& hmm, const std::string& dict,
                         const std::vector<std::string>& args) {
  std::vector<std::string> all = {"-hmm", hmm,      "-dict", dict,     "-remove_silence",
                                  "no",   "-frate", "100",   "-logfn", "/dev/null"};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  static char program[] = "hmi-listen";
  argv.push_back(program);
  for (std::string& a : all) argv.push_back(a.data());
  cmd_ln_t* config =
      cmd_ln_parse_r(nullptr, ps_args(), static_cast<int>(argv.size()), argv.data(), TRUE);
  if (!config) return nullptr;
  ps_decoder_t* ps = ps_init(config);
  cmd_ln_free_r(config);  // the decoder holds its own reference
  return ps;
}

struct Segment {
  int sf, ef;  // frames, inclusive
  int32 ascr;  // acoustic score, decoder log base (shifted)
};

// White Gaussian noise, low-passed by n[t] = a n[t-1] + w[t] (a = the floor's tilt; its power
// is var(w) / (1 - a^2)), at the floor's level under a block's loudest power. Fixed seed: the
// same recording gets the same floor.
class NoiseFloorGenerator {
 public:
  void Add(std::span<const std::int16_t> samples, double loudest_power, const NoiseFloor& floor,
           std::vector<std::int16_t>& out) {
    const double power = loudest_power * std::pow(10.0, -floor.db_below_loudest / 10.0);
    const double a = floor.tilt;
    std::normal_distribution<double> gauss(0.0, std::sqrt(power * (1.0 - a * a)));
    for (std::int16_t x : samples) {
      state_ = a * state_ + gauss(rng_);
      out.push_back(
          static_cast<std::int16_t>(std::clamp(std::lround(x + state_), -32768L, 32767L)));
    }
  }

 private:
  std::mt19937 rng_{12345u};
  double state_ = 0.0;
};

}  // namespace

stereo::Expected<void> RecogniserOptions::Check() const {
  if (block_samples == 0) return stereo::Unexpected("speech: block_samples must be positive");
  if (!(confidence_scale > 0.0)) return stereo::Unexpected("speech: confidence_scale must be > 0");
  if (!(rejection_margin >= 0.0))
    return stereo::Unexpected("speech: rejection_margin must be >= 0");
  if (!(decision_word_weight >= 0.0))
    return stereo::Unexpected("speech: decision_word_weight must be >= 0");
  if (!(anti_word_penalty >= 0.0))
    return stereo::Unexpected("speech: anti_word_penalty must be >= 0");
  if (!std::isfinite(anti_word_penalty_per_phone))
    return stereo::Unexpected("speech: anti_word_penalty_per_phone must be finite");
  if (!std::isfinite(word_check_margin))
    return stereo::Unexpected("speech: word_check_margin must be finite");
  if (!(word_insertion_penalty > 0.0 && word_insertion_penalty <= 1.0)) {
    return stereo::Unexpected("speech: word_insertion_penalty must be in (0, 1]");
  }
  if (gaussians_per_codebook < 1)
    return stereo::Unexpected("speech: gaussians_per_codebook must be >= 1");
  if (!(noise_floor_db >= 0.0)) return stereo::Unexpected("speech: noise_floor_db must be >= 0");
  if (!(noise_floor_tilt >= 0.0 && noise_floor_tilt < 1.0))
    return stereo::Unexpected("speech: noise_floor_tilt must be in [0, 1)");
  for (const NoiseFloor& f : combined_noise_floors) {
    if (!(f.db_below_loudest > 0.0 && f.tilt >= 0.0 && f.tilt < 1.0))
      return stereo::Unexpected(
          "speech: a combined noise floor needs a level > 0 dB, tilt in [0, 1)");
  }
  if (extra_args.size() % 2 != 0 || extra_grammar_args.size() % 2 != 0)
    return stereo::Unexpected("speech: extra arguments come in -name value pairs");
  return {};
}

struct Recogniser::Decoders {
  ps_decoder_t* grammar = nullptr;
  ps_decoder_t* phones = nullptr;
  std::vector<mfcc_t> initial_mean_grammar, initial_mean_phones;
  bool has_grammar = false;
  bool has_competitor = false;       // the grammar decoder holds a "competitors" search
  std::set<std::string> anti_words;  // the competitor search's anti-words
  bool started = false;
  std::size_t samples_fed = 0;
  NoiseFloorGenerator floor;  // batch_cmn = false: the floor added as fed
  double loudest_power = 0.0;
  struct Block {
    std::size_t end;       // one past its last sample in audio
    double loudest_power;  // of the loudest block fed up to this one, LSB^2
  };
  std::vector<Block> blocks;               // batch_cmn: the blocks fed
  std::vector<std::int16_t> audio, noisy;  // batch_cmn: as fed; with a floor
  std::chrono::steady_clock::duration busy{};
  ~Decoders() {
    if (grammar) ps_free(grammar);
    if (phones) ps_free(phones);
  }
};

namespace {

std::vector<mfcc_t> CepstralMean(ps_decoder_t* ps) {
  feat_t* feat = ps_get_feat(ps);
  if (!feat || !feat->cmn_struct) return {};
  std::vector<mfcc_t> mean(static_cast<std::size_t>(feat->cmn_struct->veclen));
  cmn_live_get(feat->cmn_struct, mean.data());
  return mean;
}

void SetCepstralMean(ps_decoder_t* ps, const std::vector<mfcc_t>& mean) {
  feat_t* feat = ps_get_feat(ps);
  if (!mean.empty() && feat && feat->cmn_struct) cmn_live_set(feat->cmn_struct, mean.data());
}

}  // namespace

Recogniser::Recogniser(RecogniserOptions options, std::unique_ptr<Decoders> decoders)
    : options_(std::move(options)), decoders_(std::move(decoders)) {}
Recogniser::~Recogniser() = default;

stereo::Expected<std::unique_ptr<Recogniser>> Recogniser::Create(const RecogniserOptions& given) {
  RecogniserOptions options = given;
  if (auto ok = options.Check(); !ok) return ok.error();
  if (options.acoustic_model.empty()) options.acoustic_model = ModelFolder() / "en-us";
  if (options.dictionary.empty()) options.dictionary = ModelFolder() / "cmudict-en-us.dict";
  for (const auto& file :
       {options.acoustic_model / "mdef", options.acoustic_model / "means", options.dictionary}) {
    if (!std::filesystem::exists(file)) {
      return stereo::Unexpected(file.string() +
                                ": missing (the pocketsphinx en-us model; install "
                                "pocketsphinx-en-us)");
    }
  }
  if (!options.mllr_matrix.empty() && !std::filesystem::is_regular_file(options.mllr_matrix))
    return stereo::Unexpected(options.mllr_matrix.string() + ": missing (an MLLR matrix)");
  std::vector<std::string> mllr;
  if (!options.mllr_matrix.empty()) mllr = {"-mllr", options.mllr_matrix.string()};
  err_set_logfp(nullptr);
  auto d = std::make_unique<Decoders>();
  std::vector<std::string> grammar_args = {"-wip", std::to_string(options.word_insertion_penalty),
                                           "-topn", std::to_string(options.gaussians_per_codebook)};
  grammar_args.insert(grammar_args.end(), mllr.begin(), mllr.end());
  if (!options.alternative_pronunciations) {
    grammar_args.insert(grammar_args.end(), {"-fsgusealtpron", "no"});
  }
  grammar_args.insert(grammar_args.end(), options.extra_args.begin(), options.extra_args.end());
  grammar_args.insert(grammar_args.end(), options.extra_grammar_args.begin(),
                      options.extra_grammar_args.end());
  d->grammar =
      NewDecoder(options.acoustic_model.string(), options.dictionary.string(), grammar_args);
  if (!d->grammar) {
    return stereo::Unexpected(options.acoustic_model.string() +
                              ": pocketsphinx could not load the model");
  }
  if (options.phone_loop) {
    // The phone loop needs no words: the noise dictionary alone (an empty word dictionary).
    std::vector<std::string> phone_args = {"-allphone_ci", "yes", "-topn",
                                           std::to_string(options.gaussians_per_codebook)};
    phone_args.insert(phone_args.end(), mllr.begin(), mllr.end());
    phone_args.insert(phone_args.end(), options.extra_args.begin(), options.extra_args.end());
    d->phones =
        NewDecoder(options.acoustic_model.string(), options.dictionary.string(), phone_args);
    if (!d->phones ||
        ps_set_allphone_file(d->phones, "phones", (ModelFolder() / "en-us-phone.lm.bin").c_str()) !=
            0 ||
        ps_set_search(d->phones, "phones") != 0) {
      return stereo::Unexpected(options.acoustic_model.string() +
                                ": pocketsphinx could not set up the phone loop");
    }
    d->initial_mean_phones = CepstralMean(d->phones);
  }
  d->initial_mean_grammar = CepstralMean(d->grammar);
  return std::unique_ptr<Recogniser>(new Recogniser(options, std::move(d)));
}

bool Recogniser::Knows(const std::string& word) const {
  return !LookUp(decoders_->grammar, word).empty();
}

InDictionary Recogniser::Dictionary() const {
  return [this](const std::string& word) { return Knows(word); };
}

stereo::Expected<void> Recogniser::SetJsgf(const std::string& jsgf) {
  CommandGrammar g;
  g.jsgf = jsgf;
  return SetGrammar(g);
}

stereo::Expected<void> Recogniser::SetGrammar(const CommandGrammar& grammar) {
  std::string missing;
  for (const std::string& w : grammar.vocabulary) {
    if (!Knows(w)) missing += (missing.empty() ? "'" : ", '") + w + "'";
  }
  if (!missing.empty()) {
    return stereo::Unexpected("the pronouncing dictionary has no " + missing +
                              " (build the grammar with Recogniser::Dictionary())");
  }
  decoders_->has_competitor = false;
  if (options_.anti_words > 0 && decoders_->phones) {
    fsg_model_t* fsg = CompileWithNonRhoticVariants(decoders_->grammar, grammar.jsgf,
                                                    options_.non_rhotic_variants);
    if (!fsg) return stereo::Unexpected("pocketsphinx could not load the command grammar");
    const std::vector<std::string> anti =
        AntiWords(decoders_->grammar, fsg, options_.anti_words, options_.anti_word_min_phones,
                  options_.anti_word_min_distance);
    std::vector<int32> logp;
    for (const std::string& word : anti) {
      const double extra =
          double(PhoneCount(decoders_->grammar, word)) - double(options_.anti_word_min_phones);
      const double penalty =
          std::max(0.0, options_.anti_word_penalty + options_.anti_word_penalty_per_phone * extra);
      logp.push_back(logmath_ln_to_log(ps_get_logmath(decoders_->grammar), -penalty));
    }
    fsg_model_t* competitors = WithAntiWords(fsg, anti, logp);
    fsg_model_free(fsg);
    const bool set = ps_set_fsg(decoders_->grammar, "competitors", competitors) >= 0;
    fsg_model_free(competitors);
    if (!set) return stereo::Unexpected("pocketsphinx could not load the competitor grammar");
    decoders_->anti_words = std::set<std::string>(anti.begin(), anti.end());
    decoders_->has_competitor = true;
  }
  if (options_.non_rhotic_variants) {
    fsg_model_t* fsg = CompileWithNonRhoticVariants(decoders_->grammar, grammar.jsgf, true);
    const bool set = fsg && ps_set_fsg(decoders_->grammar, "commands", fsg) >= 0;
    if (fsg) fsg_model_free(fsg);  // the search holds its own reference
    if (!set) return stereo::Unexpected("pocketsphinx could not load the command grammar");
  } else if (ps_set_jsgf_string(decoders_->grammar, "commands", grammar.jsgf.c_str()) != 0) {
    return stereo::Unexpected("pocketsphinx could not load the command grammar");
  }
  if (ps_set_search(decoders_->grammar, "commands") != 0) {
    return stereo::Unexpected("pocketsphinx could not activate the command grammar");
  }
  grammar_ = grammar;
  decoders_->has_grammar = true;
  return {};
}

void Recogniser::StartDecoders() {
  Decoders& d = *decoders_;
  for (auto [ps, mean] : {std::pair{d.grammar, &d.initial_mean_grammar},
                          std::pair{d.phones, &d.initial_mean_phones}}) {
    if (!ps) continue;
    ps_start_stream(ps);
    if (options_.reset_cepstral_mean) SetCepstralMean(ps, *mean);
    ps_start_utt(ps);
  }
}

void Recogniser::Start() {
  Decoders& d = *decoders_;
  HMI_CHECK(d.has_grammar);
  StartDecoders();
  d.started = true;
  d.floor = NoiseFloorGenerator();
  d.loudest_power = 0.0;
  d.audio.clear();
  d.blocks.clear();
  d.samples_fed = 0;
  d.busy = {};
}

void Recogniser::Feed(std::span<const std::int16_t> samples) {
  Decoders& d = *decoders_;
  HMI_CHECK(d.started);
  const auto t0 = std::chrono::steady_clock::now();
  if (options_.noise_floor_db > 0.0 && !samples.empty()) {
    double power = 0.0;
    for (std::int16_t x : samples) power += double(x) * double(x);
    d.loudest_power = std::max(d.loudest_power, power / double(samples.size()));
  }
  if (options_.batch_cmn) {
    // The floors are added at Finish(), each block's from the loudest block up to it.
    d.audio.insert(d.audio.end(), samples.begin(), samples.end());
    d.blocks.push_back({d.audio.size(), d.loudest_power});
  } else {
    if (options_.noise_floor_db > 0.0) {
      d.noisy.clear();
      d.floor.Add(samples, d.loudest_power, {options_.noise_floor_db, options_.noise_floor_tilt},
                  d.noisy);
      samples = d.noisy;
    }
    ps_process_raw(d.grammar, samples.data(), samples.size(), FALSE, FALSE);
    if (d.phones) ps_process_raw(d.phones, samples.data(), samples.size(), FALSE, FALSE);
  }
  d.samples_fed += samples.size();
  d.busy += std::chrono::steady_clock::now() - t0;
}

Utterance Recogniser::Finish() {
  Decoders& d = *decoders_;
  HMI_CHECK(d.started);
  const auto t0 = std::chrono::steady_clock::now();
  d.started = false;
  std::vector<NoiseFloor> floors = {{options_.noise_floor_db, options_.noise_floor_tilt}};
  if (options_.batch_cmn && d.phones) {
    floors.insert(floors.end(), options_.combined_noise_floors.begin(),
                  options_.combined_noise_floors.end());
  }
  // The answer is the decode with the highest selection score (rejection_score); the rejection
  // is decided by deciding_floor's decode (RecogniserOptions::deciding_floor).
  const std::size_t deciding =
      options_.deciding_floor < floors.size() ? options_.deciding_floor : 0;
  std::optional<Utterance> best;
  std::optional<double> deciding_score;
  std::pair<std::vector<double>, std::vector<int>> deciding_words;  // margins, frames
  struct {
    std::string guess;
    std::optional<std::size_t> used;
  } competitor;
  for (std::size_t i = 0; i < floors.size(); ++i) {
    if (i > 0) StartDecoders();
    const std::vector<std::int16_t>* audio = &d.audio;
    if (options_.batch_cmn && !d.audio.empty()) {
      if (floors[i].db_below_loudest > 0.0) {
        NoiseFloorGenerator floor;
        d.noisy.clear();
        std::size_t begin = 0;
        for (const Decoders::Block& block : d.blocks) {
          floor.Add(std::span(d.audio).subspan(begin, block.end - begin), block.loudest_power,
                    floors[i], d.noisy);
          begin = block.end;
        }
        audio = &d.noisy;
      }
      ps_process_raw(d.grammar, audio->data(), audio->size(), FALSE, TRUE);
      if (d.phones) ps_process_raw(d.phones, audio->data(), audio->size(), FALSE, TRUE);
    }
    ps_end_utt(d.grammar);
    if (d.phones) ps_end_utt(d.phones);
    Utterance u = ReadHypothesis();
    u.noise_floor = i;
    if (i == deciding) {
      deciding_words.first = u.word_margins;
      for (const SpokenWord& w : u.words) {
        deciding_words.second.push_back(static_cast<int>(
            std::lround((w.end.value_or(0.0) - w.start.value_or(0.0)) * kFramesPerSecond)));
      }
    }
    if (i == deciding && u.margin && u.word_frames_margin) {
      deciding_score = *u.margin + options_.decision_word_weight * *u.word_frames_margin;
      // Only where the score lets it through: the competitor can only add a rejection.
      if (d.has_competitor && options_.batch_cmn && *deciding_score >= -options_.rejection_margin) {
        RunCompetitor(*audio, u);
        competitor = {u.competitor_guess, u.anti_words_used};
      }
    }
    const double lowest = -std::numeric_limits<double>::infinity();
    if (!best || u.rejection_score.value_or(lowest) > best->rejection_score.value_or(lowest)) {
      best = std::move(u);
    }
  }
  best->deciding_score = deciding_score;
  best->deciding_word_margins = std::move(deciding_words.first);
  best->deciding_word_frames = std::move(deciding_words.second);
  for (std::size_t w = 0; options_.word_check_frames > 0 && w < best->deciding_word_frames.size() &&
                          w < best->deciding_word_margins.size();
       ++w) {
    const double m = best->deciding_word_margins[w];
    if (best->deciding_word_frames[w] >= static_cast<int>(options_.word_check_frames) &&
        (!best->long_word_margin || m < *best->long_word_margin)) {
      best->long_word_margin = m;
    }
  }
  best->competitor_guess = competitor.guess;
  best->anti_words_used = competitor.used;
  Decide(*best, deciding_score);
  d.audio.clear();
  d.blocks.clear();
  d.busy += std::chrono::steady_clock::now() - t0;
  best->decode_seconds = std::chrono::duration<double>(d.busy).count();
  return std::move(*best);
}

void Recogniser::RunCompetitor(const std::vector<std::int16_t>& audio, Utterance& u) {
  Decoders& d = *decoders_;
  ps_set_search(d.grammar, "competitors");
  ps_start_stream(d.grammar);
  if (options_.reset_cepstral_mean) SetCepstralMean(d.grammar, d.initial_mean_grammar);
  ps_start_utt(d.grammar);
  ps_process_raw(d.grammar, audio.data(), audio.size(), FALSE, TRUE);
  ps_end_utt(d.grammar);
  std::size_t used = 0;
  if (ps_get_hyp(d.grammar, nullptr)) {
    for (ps_seg_t* seg = ps_seg_iter(d.grammar); seg; seg = ps_seg_next(seg)) {
      const std::string word = ps_seg_word(seg);
      if (IsFiller(word)) continue;
      u.competitor_guess += (u.competitor_guess.empty() ? "" : " ") + BaseWord(word);
      if (d.anti_words.count(BaseWord(word))) ++used;
    }
  }
  u.anti_words_used = used;
  ps_set_search(d.grammar, "commands");
}

Utterance Recogniser::ReadHypothesis() const {
  Decoders& d = *decoders_;
  Utterance u;
  u.unspeakable = grammar_.unspeakable;
  u.audio_seconds = static_cast<double>(d.samples_fed) / kSpeechSampleRate;
  logmath_t* lmath = ps_get_logmath(d.grammar);
  int32 grammar_score = 0;
  const char* hyp = ps_get_hyp(d.grammar, &grammar_score);
  std::vector<std::string> words;
  std::vector<Segment> word_segments;
  int first_frame = -1, last_frame = -1;
  if (hyp) {
    for (ps_seg_t* seg = ps_seg_iter(d.grammar); seg; seg = ps_seg_next(seg)) {
      const std::string word = ps_seg_word(seg);
      if (IsFiller(word)) continue;
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      int32 ascr = 0, lscr = 0, lback = 0;
      ps_seg_prob(seg, &ascr, &lscr, &lback);
      word_segments.push_back({sf, ef, ascr});
      if (first_frame < 0) first_frame = sf;
      last_frame = ef;
      words.push_back(BaseWord(word));
      u.words.push_back({words.back(), sf / kFramesPerSecond, (ef + 1) / kFramesPerSecond});
    }
  }
  std::string joined;
  for (const std::string& w : words) joined += (joined.empty() ? "" : " ") + w;
  u.best_guess = joined;
  if (!words.empty() && d.phones) {
    int32 phone_score = 0;
    ps_get_hyp(d.phones, &phone_score);
    const double frames = std::max(1, last_frame - first_frame + 1);
    u.grammar_score = kScoreScale * logmath_log_to_ln(lmath, grammar_score) / frames;
    u.phone_loop_score =
        kScoreScale * logmath_log_to_ln(ps_get_logmath(d.phones), phone_score) / frames;
    u.margin = *u.grammar_score - *u.phone_loop_score;
    // Per word: its acoustic score against the phone loop's over the same frames.
    std::vector<Segment> phone_segments;
    for (ps_seg_t* seg = ps_seg_iter(d.phones); seg; seg = ps_seg_next(seg)) {
      int sf = 0, ef = 0;
      ps_seg_frames(seg, &sf, &ef);
      int32 ascr = 0, lscr = 0, lback = 0;
      ps_seg_prob(seg, &ascr, &lscr, &lback);
      phone_segments.push_back({sf, ef, ascr});
    }
    double words_sum = 0.0, words_frames = 0.0;  // for word_frames_margin
    for (const Segment& w : word_segments) {
      double phone_ascr = 0.0;
      for (const Segment& p : phone_segments) {
        const int overlap = std::min(w.ef, p.ef) - std::max(w.sf, p.sf) + 1;
        if (overlap > 0) phone_ascr += double(p.ascr) * overlap / double(p.ef - p.sf + 1);
      }
      const double m =
          kScoreScale *
          (logmath_log_to_ln(lmath, w.ascr) - logmath_log_to_ln(lmath, 1) * phone_ascr) /
          double(w.ef - w.sf + 1);
      u.word_margins.push_back(m);
      words_sum += m * double(w.ef - w.sf + 1);
      words_frames += double(w.ef - w.sf + 1);
      if (!u.worst_word_margin || m < *u.worst_word_margin) u.worst_word_margin = m;
    }
    if (words_frames > 0.0) u.word_frames_margin = words_sum / words_frames;
    // The mean of the worst_words lowest word margins (0 or fewer words: of all of them).
    std::vector<double> sorted = u.word_margins;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t k =
        options_.worst_words == 0 ? sorted.size() : std::min(sorted.size(), options_.worst_words);
    double sum = 0.0;
    for (std::size_t i = 0; i < k; ++i) sum += sorted[i];
    if (k > 0) u.worst_words_margin = sum / double(k);
    u.rejection_score = *u.margin + options_.worst_word_weight * u.worst_words_margin.value_or(0.0);
  }
  return u;
}

void Recogniser::Decide(Utterance& u, std::optional<double> score) const {
  std::vector<std::string> words;
  for (const SpokenWord& w : u.words) words.push_back(w.word);
  if (words.empty()) {
    u.reason = "nothing heard";
  } else if (decoders_->phones) {
    if (!score) {
      u.confidence = 0.0;
      u.reason =
          "out of grammar: the grammar search over the deciding noise floor found no path; "
          "best guess '" +
          u.best_guess + "'";
    } else {
      const double z = (*score + options_.rejection_margin) / options_.confidence_scale;
      u.confidence = 1.0 / (1.0 + std::exp(-z));
      if (u.anti_words_used.value_or(0) > 0) {
        u.reason = "out of grammar: words outside the grammar fit better (competitor search '" +
                   u.competitor_guess + "'); best guess '" + u.best_guess + "'";
      } else if (*score < -options_.rejection_margin) {
        u.reason = "out of grammar: rejection score " + std::to_string(*score).substr(0, 5) +
                   " below -" + std::to_string(options_.rejection_margin).substr(0, 4) +
                   " (the grammar fits much worse than free phones); best guess '" + u.best_guess +
                   "'";
      } else if (u.long_word_margin && *u.long_word_margin < options_.word_check_margin) {
        u.reason = "out of grammar: a word of the command fits much worse than free phones (word " +
                   std::string("margin ") + std::to_string(*u.long_word_margin).substr(0, 5) +
                   " below " + std::to_string(options_.word_check_margin).substr(0, 5) +
                   "); best guess '" + u.best_guess + "'";
      } else {
        u.understood = true;
      }
    }
  } else {
    u.confidence = 1.0;
    u.understood = true;
  }
  if (u.understood) {
    u.text = u.best_guess;
    u.command = PlannerText(grammar_, words);
  } else {
    u.words.clear();
  }
}

Utterance Recogniser::Decode(std::span<const std::int16_t> samples) {
  Start();

  for (std::size_t i = 0; i < samples.size(); i += options_.block_samples) {
    Feed(samples.subspan(i, std::min(options_.block_samples, samples.size() - i)));
  }
  return Finish();
}

}  // namespace plan
