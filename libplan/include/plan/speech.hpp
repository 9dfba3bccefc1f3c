// Speech for the gesture-speech interface: what the user said, as words with times, and whether
// it is a command the system understands.
//
// Paper, "Experiments": the user points with the head-mounted laser and speaks a short command
// ("put [that] [there]"); the verb gives the TASK, a deictic word spoken while pointing binds a
// THING or a LOCATION to the gesture nearest in time. This header holds the result every input
// path shares (recognised speech, typed text); plan/speech_grammar.hpp generates the command
// grammar from the knowledge base, plan/speech_recogniser.hpp decodes audio with pocketsphinx,
// plan/speech_audio.hpp reads WAV files and the microphone. docs/speech.md documents the rules
// and the measured accuracy.
//
// Conventions: times in seconds from the start of the recording (the clock of the camera frames
// when the recording started with them); words lower case, one spoken word each ("my", "cup").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace plan {

// One recognised word. Typed text has no times.
struct SpokenWord {
  std::string word;
  std::optional<double> start;  // seconds from the start of the audio
  std::optional<double> end;    // seconds, after the word's last frame
};

struct Utterance {
  // The words as said, lower case, space-separated ("put my cup there"); empty when the input
  // was not understood (best_guess holds what the grammar search made of it).
  std::string text;
  // The same command in the planner's words: a multi-word class name joined as the knowledge
  // base spells it ("put my-cup there"); plan::Planner::Say takes it once deictic words are bound.
  std::string command;
  std::vector<SpokenWord> words;  // as in `text`, with their times
  double confidence = 0.0;        // 0..1; 0.5 at the rejection threshold (docs/speech.md)
  bool understood = false;        // in the command grammar and not rejected
  std::string reason;             // why not understood ("nothing heard", "out of grammar: ...")
  std::string best_guess;         // the grammar search's answer, also when rejected
  // Recognised speech only: the scores behind the decision, natural log per speech frame.
  std::optional<double> grammar_score;       // best grammar path
  std::optional<double> phone_loop_score;    // best unconstrained phone sequence
  std::optional<double> margin;              // grammar - phone loop (<= 0 in practice)
  std::optional<double> worst_word_margin;   // the same, acoustic only, for the worst word
  std::optional<double> worst_words_margin;  // the mean over the worst words (default all)
  std::optional<double> rejection_score;  // margin + weight * worst_words_margin: picks the decode
  std::vector<double> word_margins;       // per word of best_guess, acoustic, per frame
  // The word margins weighted by their words' lengths: the acoustic margin over all the words'
  // frames together, fillers and pauses left out.
  std::optional<double> word_frames_margin;
  double audio_seconds = 0.0;            // length of the input audio
  double decode_seconds = 0.0;           // wall-clock time spent decoding
  std::vector<std::string> unspeakable;  // grammar nouns left out: not in the dictionary
  // With combined noise floors (plan/speech_recogniser.hpp): which floor's decode gave the words
  // and the scores above (0: the first), and the score the rejection is decided by: margin +
  // decision_word_weight * word_frames_margin of RecogniserOptions::deciding_floor's decode
  // (empty: that decode found no grammar path).
  std::size_t noise_floor = 0;
  std::optional<double> deciding_score;
  // The deciding floor's decode, word by word (its words may differ from best_guess): each word's
  // margin as in word_margins, and its length in frames (10 ms).
  std::vector<double> deciding_word_margins;
  std::vector<int> deciding_word_frames;
  // The competitor search (RecogniserOptions::anti_words) on the deciding floor's audio, run
  // where the deciding score does not reject: its answer, anti-words included, and how many of
  // its words are anti-words (empty: not run).
  std::string competitor_guess;
  std::optional<std::size_t> anti_words_used;
  // The lowest of deciding_word_margins among the words at least
  // RecogniserOptions::word_check_frames long (empty: the check is off, or no word is that long).
  std::optional<double> long_word_margin;
};

// The DATASET.md "hmi-listen" object: text, words[{word,start,end}], confidence, understood,
// reason; plus command, best_guess, scores, audio_seconds, real_time_factor, unspeakable.
nlohmann::json UtteranceJson(const Utterance& utterance);

}  // namespace plan
