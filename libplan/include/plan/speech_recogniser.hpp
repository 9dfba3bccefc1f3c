// The recogniser: pocketsphinx (Debian's 5prealpha, its en-us acoustic model and dictionary)
// searching the command grammar, with a phone-loop search beside it that rejects speech the
// grammar does not cover.
//
// A grammar search always answers with some sentence of the grammar, so out-of-grammar speech
// is caught by comparing its score with an unconstrained phone loop's on the same audio: both
// decoders take the same audio (the whole recording at Finish(), normalised by its own cepstral
// mean, see RecogniserOptions::batch_cmn); at the end of the utterance
//   margin = (S_grammar - S_phone_loop) / N_speech        (natural log per 10 ms frame)
// where N_speech counts the frames from the grammar path's first word to its last, and the phone
// loop is weighted by the model's phone bigram (en-us-phone.lm.bin) as the grammar is by its
// transitions (both include language weight and insertion penalties). In-grammar speech costs
// the grammar little against the free phone loop (margin near 0); other speech costs it more,
// often in a word or two the grammar lacks, so the words' own acoustic margins count too:
//   word_margin        = (ascr_word - ascr_phone_loop over the word's frames) / frames
//   word_frames_margin = the same over all the words' frames together (the word margins
//                        weighted by their lengths)
//   score = margin + decision_word_weight * word_frames_margin
// The utterance is rejected when score < -rejection_margin, and
//   confidence = 1 / (1 + exp(-(score + rejection_margin) / confidence_scale))
// (0.5 at the threshold). The rule and threshold were chosen on a tuning set and are measured
// on others (docs/speech.md). Grammar decodes give no posterior (ps_get_prob is 0; a posterior
// computed on the grammar's own lattice separates in- from out-of-grammar speech far worse, as
// does the gap to the second-best grammar path), hence this score.
//
// System combination: the recording is decoded over two noise floors (white at 50 dB under the
// loudest block; low-passed at 35 dB). The decode with the higher selection score
//   rejection_score = margin + worst_word_weight * (mean of the worst_words lowest word margins)
// gives the words; the second (low-passed) floor's score above decides the rejection
// (RecogniserOptions::deciding_floor), whichever decode gave the words.
//
// Competing vocabulary: where that score lets an utterance through, the same floor's audio is
// decoded again by the command grammar with frequent English words the grammar lacks
// ("anti-words") allowed in place of its words; an anti-word in that search's best path rejects
// it (a command with one word the grammar lacks is otherwise forced onto the nearest command,
// and a score over the whole utterance dilutes that one word; RecogniserOptions::anti_words).
// A word of the deciding decode that is long and fits far worse than the phone loop's free
// phones rejects it too (RecogniserOptions::word_check_frames).
//
// Word times come from the grammar path's segmentation at 100 frames per second, in seconds from
// the start of the audio fed since Start(); silence removal is off so pauses keep their length.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "plan/speech.hpp"
#include "plan/speech_grammar.hpp"
#include "stereo/expected.hpp"

namespace plan {

// A noise floor added before decoding: white Gaussian noise at DB_BELOW_LOUDEST under the loudest
// block fed so far, low-passed by n[t] = tilt n[t-1] + w[t] (0: white), at the same power.
struct NoiseFloor {
  double db_below_loudest = 50.0;
  double tilt = 0.0;
};

struct RecogniserOptions {
  // Debian's pocketsphinx-en-us: the acoustic model folder and the pronouncing dictionary.
  std::filesystem::path acoustic_model;  // empty: HMI_SPEECH_MODEL_DIR/en-us
  std::filesystem::path dictionary;      // empty: HMI_SPEECH_MODEL_DIR/cmudict-en-us.dict
  // A speaker's MLLR transform of the means (pocketsphinx's -mllr; hmi-enroll writes it, see
  // plan/speech_enroll.hpp). Empty: none.
  std::filesystem::path mllr_matrix;
  // Rejection: speech whose deciding score (natural log per frame against the phone loop, see
  // above) is below -rejection_margin is out of grammar. Chosen on the tuning corpus of
  // docs/speech.md: the middle of the thresholds that meet the goal there (between the strictest
  // that flags at most 10 % of its in-grammar sentences and the loosest that flags at least 80 %
  // of its out-of-grammar ones); since the sixth round its tuning voices include espeak-ng
  // en-us-nyc (1.87 before).
  double rejection_margin = 2.09;
  double decision_word_weight = 0.25;  // word_frames_margin's share of the deciding score
  // Which decode's score decides: 0 the first floor's (noise_floor_db), i >= 1 that of
  // combined_noise_floors[i - 1]; the first floor's where that floor is not decoded (batch_cmn
  // off, fewer combined floors). The threshold above was chosen for the default.
  std::size_t deciding_floor = 1;
  // The selection score (rejection_score above), which picks among the combined decodes.
  double worst_word_weight = 1.0;  // the word margins' share of it
  std::size_t worst_words = 0;     // how many of the lowest word margins are averaged; 0: all
  double confidence_scale = 1.0;   // width of the confidence's logistic, same units
  // Competing vocabulary (fourth round, docs/speech.md): where the deciding score does not
  // reject, the deciding floor's audio is decoded once more by a competitor search, the command
  // grammar with the first anti_words words of FrequentEnglishWords() (not the grammar's own
  // words, nor a word pronounced like one of them, nor one of fewer than anti_word_min_phones
  // phones) allowed inside a command: in place of any of its words or between two (not before its
  // first word nor after a command with nothing left to say), each at a cost of anti_word_penalty
  // (natural log, on top of -wip). The utterance is rejected when the competitor's best path holds
  // an anti-word. 0 anti_words: no competitor search.
  std::size_t anti_words = 300;
  std::size_t anti_word_min_phones = 3;
  double anti_word_penalty = 85.0;  // sixth round (70 before), docs/speech.md
  // Tried in the fifth round and not adopted (docs/speech.md; the defaults are the fourth
  // round's rule): leave out anti-words whose pronunciation is fewer than anti_word_min_distance
  // phones (substituted, inserted or deleted) from one of the grammar's pronunciations, variants
  // included (1: only those pronounced like one; 2: also those within one phone, "top" for
  // "stop", "cut" for "cup"), and add anti_word_penalty_per_phone for each phone an anti-word
  // has over anti_word_min_phones (the total at least 0). On the 110 + 110 tuning recordings
  // distance 2 flagged one more out-of-grammar recording and distance 2 with -5 per phone two
  // more (the same in-grammar ones), but on held-out sets 1-4 the latter flagged 0-2 more
  // in-grammar and 0-3 fewer out-of-grammar recordings, better on none.
  std::size_t anti_word_min_distance = 1;
  double anti_word_penalty_per_phone = 0.0;
  // A per-word check against the phone loop (sixth round, docs/speech.md): rejected also where a
  // word of the deciding floor's decode at least word_check_frames long (10 ms frames) has a word
  // margin (its acoustic score against the phone loop's over its frames, per frame) below
  // word_check_margin (Utterance::long_word_margin). 0 frames: no check. The margin is the
  // lowest such value among the tuning in-grammar recordings the rest of the rule accepts.
  std::size_t word_check_frames = 20;
  double word_check_margin = -7.55;
  bool phone_loop = true;  // false: no rejection (confidence 1 for any answer)
  // Decoder settings, chosen by a small sweep on the synthetic command corpus (docs/speech.md):
  // pocketsphinx's -wip (default 0.65; lower inserts fewer short words such as "can", "to me")
  // and -topn (Gaussians scored per codebook, default 4).
  double word_insertion_penalty = 0.1;
  int gaussians_per_codebook = 8;
  // The grammar search uses the dictionary's variant pronunciations ("that(2)" DH AH T, "the(2)"
  // DH IY; pocketsphinx's -fsgusealtpron). Off: the first pronunciation of each word only, which
  // measured better (reduced "that" took many a "the", docs/speech.md).
  bool alternative_pronunciations = false;
  // Each grammar word whose first pronunciation ends in a vowel and R also gets a non-rhotic one,
  // the R said as a schwa ("there" DH EH R -> DH EH AH; "here", "four"): r-dropping accents (New
  // York, most of England) say it so. Added to the grammar graph whatever the setting above.
  bool non_rhotic_variants = true;
  // With batch_cmn = false only: each Start() begins from the model's initial cepstral mean
  // (reproducible per recording); false: the mean adapts across recordings, as it would on a
  // live microphone.
  bool reset_cepstral_mean = true;
  std::size_t block_samples = 1024;  // Decode(): samples per block fed (64 ms at 16 kHz)
  // The front end as the model was trained (its feat.params: -cmn batch): each recording is
  // decoded at Finish() in one piece, normalised by its own cepstral mean. Feed() then only
  // buffers; the decode time is spent at Finish(). false: decoded block by block as fed, from the
  // running (prior) mean, which in 5prealpha only moves between recordings.
  bool batch_cmn = true;
  // A noise floor: white Gaussian noise (fixed seed per recording) at this many dB below the
  // loudest block fed so far is added before decoding, since no recording the model was trained
  // on is as clean as synthetic speech's digital silence; 0: none. A real microphone's own floor
  // is usually above it, so it changes little there (docs/speech.md).
  double noise_floor_db = 50.0;
  // The floor's spectrum: a one-pole low-pass n[t] = a n[t-1] + w[t] of the white noise with
  // a = noise_floor_tilt (0: white), at the same power.
  double noise_floor_tilt = 0.0;
  // System combination (batch_cmn with the phone loop only): each recording is decoded again
  // over each of these floors, and the hypothesis with the highest selection score (above) is
  // the answer, with its own scores and word times; whether it is rejected is decided by
  // deciding_floor's score (Utterance::deciding_score), on which the threshold was chosen. Each
  // floor costs one more decode of both searches. Default: 35 dB under the loudest block,
  // low-passed (a = 0.9: -6 dB per octave above about 270 Hz), which hears word pauses as
  // pauses where the white floor heard a fricative; measured in docs/speech.md.
  std::vector<NoiseFloor> combined_noise_floors = {{35.0, 0.9}};
  // Extra pocketsphinx arguments ("-name", "value", ...): for both decoders, and for the
  // grammar search only. Empty by default (the measured settings above are the defaults).
  std::vector<std::string> extra_args;
  std::vector<std::string> extra_grammar_args;
  // Validity: a positive block size and scale, a non-negative margin, word weight and noise
  // floor, tilts in [0, 1), combined floors above 0 dB, an even number of extra arguments.
  stereo::Expected<void> Check() const;
};

inline constexpr int kSpeechSampleRate = 16000;  // Hz: the acoustic model's rate

// The 2000 most frequent words of the en-us general language model that the dictionary
// pronounces, most frequent first (libplan/src/speech_anti_words.cpp says how they were made):
// the competitor search's vocabulary.
const std::vector<std::string>& FrequentEnglishWords();

class Recogniser {
 public:
  // Loads the model and the dictionary (about a second). Error: a model file is missing.
  static stereo::Expected<std::unique_ptr<Recogniser>> Create(
      const RecogniserOptions& options = {});
  ~Recogniser();
  Recogniser(const Recogniser&) = delete;
  Recogniser& operator=(const Recogniser&) = delete;

  // True when the dictionary can pronounce WORD (give it to BuildCommandGrammar).
  bool Knows(const std::string& word) const;
  InDictionary Dictionary() const;

  // Activates GRAMMAR's JSGF. Error: it does not compile, or uses a word the dictionary lacks
  // (the message names the words).
  stereo::Expected<void> SetGrammar(const CommandGrammar& grammar);
  // A hand-written JSGF grammar (the test data's own): no class names, nothing unspeakable.
  stereo::Expected<void> SetJsgf(const std::string& jsgf);

  // Streaming: Start(), Feed() each block of 16 kHz mono samples as it arrives, Finish(). With
  // options.batch_cmn (the default) Feed() only buffers and Finish() decodes the whole recording.
  void Start();
  void Feed(std::span<const std::int16_t> samples);
  Utterance Finish();

  // One recording of 16 kHz mono samples, fed in blocks of options.block_samples.
  Utterance Decode(std::span<const std::int16_t> samples);

  const RecogniserOptions& Options() const { return options_; }

 private:
  struct Decoders;
  void StartDecoders();              // a new stream and utterance in both decoders
  Utterance ReadHypothesis() const;  // the ended utterance's words and scores
  // The competitor search on AUDIO (the deciding floor's): U's competitor_guess and
  // anti_words_used.
  void RunCompetitor(const std::vector<std::int16_t>& audio, Utterance& u);
  // Confidence, understood or the reason not, from SCORE (Utterance::deciding_score).
  void Decide(Utterance& u, std::optional<double> score) const;
  Recogniser(RecogniserOptions options, std::unique_ptr<Decoders> decoders);
  RecogniserOptions options_;
  std::unique_ptr<Decoders> decoders_;
  CommandGrammar grammar_;
};

}  // namespace plan
