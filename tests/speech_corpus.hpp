// Test speech made at test time: commands synthesised with flite and espeak-ng into a scratch
// folder (never committed), optional white noise at a given SNR, and the scores the speech
// suites report: sentence accuracy, word error rate, deictic accuracy, real-time factor.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "plan/knowledge.hpp"
#include "plan/speech_audio.hpp"
#include "plan/speech_grammar.hpp"
#include "plan/speech_recogniser.hpp"

namespace plan::testing {

// A recogniser made with OPTIONS, on the bundled knowledge base's command grammar; null (after
// a test failure) when either cannot be made.
inline std::unique_ptr<plan::Recogniser> BundledCommandRecogniser(
    const plan::RecogniserOptions& options) {
  auto r = plan::Recogniser::Create(options);
  EXPECT_TRUE(r) << r.error().message;
  auto kb = plan::LoadKnowledgeBase(HMI_SOURCE_DIR "/libplan/kb");
  EXPECT_TRUE(kb);
  if (!r || !kb) return nullptr;
  EXPECT_TRUE((*r)->SetGrammar(plan::BuildCommandGrammar(*kb, nullptr, {}, (*r)->Dictionary())));
  return std::move(*r);
}

struct Voice {
  std::string engine;  // "flite" | "espeak-ng"
  std::string name;    // slt, rms, awb, kal16 | en-us, en-us-nyc, en-gb, ...
  int speed = 0;       // espeak-ng words per minute; 0: the voice's default
  std::string Label() const {
    return engine + ":" + name + (speed ? "@" + std::to_string(speed) : "");
  }
};

inline std::string ShellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Synthesises TEXT with VOICE into FILE (a WAV at the synthesiser's own rate). False on failure.
inline bool Synthesise(const Voice& voice, const std::string& text,
                       const std::filesystem::path& file) {
  std::string command;
  if (voice.engine == "flite") {
    command = "flite -voice " + voice.name + " -t " + ShellQuote(text) + " -o " +
              ShellQuote(file.string());
  } else {
    command = "espeak-ng -v " + voice.name +
              (voice.speed ? " -s " + std::to_string(voice.speed) : "") + " -w " +
              ShellQuote(file.string()) + " " + ShellQuote(text);
  }
  command += " >/dev/null 2>&1";
  return std::system(command.c_str()) == 0 && std::filesystem::exists(file);
}

// SAMPLES with PAD_S of quiet before and after (+-2 LSB of dither: a microphone is never
// digitally silent) and, for finite SNR_DB, white noise at that ratio to the speech's power.
inline std::vector<std::int16_t> Condition(const std::vector<std::int16_t>& samples, double snr_db,
                                           unsigned seed, double pad_s = 0.3) {
  const std::size_t pad = static_cast<std::size_t>(pad_s * plan::kSpeechSampleRate);
  std::vector<double> x(samples.size() + 2 * pad, 0.0);
  double power = 0.0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    x[pad + i] = samples[i];
    power += static_cast<double>(samples[i]) * samples[i];
  }
  power /= static_cast<double>(std::max<std::size_t>(samples.size(), 1));
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double sigma =
      std::isfinite(snr_db) ? std::sqrt(power / std::pow(10.0, snr_db / 10.0)) : 1.0;
  std::vector<std::int16_t> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[i] = static_cast<std::int16_t>(
        std::clamp(std::lround(x[i] + sigma * gauss(rng)), -32768L, 32767L));
  }
  return out;
}

inline std::vector<std::string> Words(const std::string& text) {
  std::vector<std::string> w;
  std::stringstream in(text);
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

// Word-level alignment of HYP to REF (Levenshtein): errors, and which reference words were
// matched exactly.
struct Alignment {
  int errors = 0;
  std::vector<char> ref_correct;  // 1: matched exactly
};
inline Alignment Align(const std::vector<std::string>& ref, const std::vector<std::string>& hyp) {
  const std::size_t n = ref.size(), m = hyp.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min(
          {d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (ref[i - 1] == hyp[j - 1] ? 0 : 1)});
    }
  }
  Alignment a;
  a.errors = d[n][m];
  a.ref_correct.assign(n, 0);
  for (std::size_t i = n, j = m; i > 0 || j > 0;) {
    if (i > 0 && j > 0 && ref[i - 1] == hyp[j - 1] && d[i][j] == d[i - 1][j - 1]) {
      a.ref_correct[--i] = 1;
      --j;
    } else if (i > 0 && j > 0 && d[i][j] == d[i - 1][j - 1] + 1) {
      --i, --j;
    } else if (i > 0 && d[i][j] == d[i - 1][j] + 1) {
      --i;
    } else {
      --j;
    }
  }
  return a;
}

inline bool IsDeictic(const std::string& w) {
  return w == "this" || w == "that" || w == "here" || w == "there";
}

// What one voice in one condition scored.
struct Score {
  std::string label;
  int sentences = 0, sentences_right = 0;  // the grammar search's answer, exactly
  int accepted_right = 0;                  // right and not rejected
  int rejected = 0;                        // in-grammar sentences the phone loop rejected
  int ref_words = 0, word_errors = 0;
  int deictics = 0, deictics_right = 0;
  double audio_s = 0.0, decode_s = 0.0;
  std::vector<std::string> mistakes;  // "ref -> hyp"
  std::vector<double> margins;        // the deciding rejection scores

  void Add(const std::string& ref, const plan::Utterance& u) {
    const auto r = Words(ref), h = Words(u.best_guess);
    const Alignment a = Align(r, h);
    ++sentences;
    if (r == h) {
      ++sentences_right;
      if (u.understood) ++accepted_right;
    } else {
      mistakes.push_back(ref + " -> " + u.best_guess);
    }
    if (!u.understood) ++rejected;
    if (u.deciding_score) margins.push_back(*u.deciding_score);
    ref_words += static_cast<int>(r.size());
    word_errors += a.errors;
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (IsDeictic(r[i])) {
        ++deictics;
        if (a.ref_correct[i]) ++deictics_right;
      }
    }
    audio_s += u.audio_seconds;
    decode_s += u.decode_seconds;
  }
  void Merge(const Score& o) {
    sentences += o.sentences, sentences_right += o.sentences_right;
    accepted_right += o.accepted_right, rejected += o.rejected;
    ref_words += o.ref_words, word_errors += o.word_errors;
    deictics += o.deictics, deictics_right += o.deictics_right;
    audio_s += o.audio_s, decode_s += o.decode_s;
    mistakes.insert(mistakes.end(), o.mistakes.begin(), o.mistakes.end());
    margins.insert(margins.end(), o.margins.begin(), o.margins.end());
  }
  double SentenceAccuracy() const { return sentences ? double(sentences_right) / sentences : 0.0; }
  double Wer() const { return ref_words ? double(word_errors) / ref_words : 0.0; }
  double DeicticAccuracy() const { return deictics ? double(deictics_right) / deictics : 1.0; }
  double Rtf() const { return audio_s > 0 ? decode_s / audio_s : 0.0; }
};

inline void PrintHeader() {
  std::printf("%-26s %5s %8s %8s %6s %8s %8s %6s\n", "voice/condition", "n", "sent.acc", "accepted",
              "WER", "deictic", "rejected", "RTF");
}
inline void Print(const Score& s) {
  std::printf("%-26s %5d %7.1f%% %7.1f%% %5.1f%% %7.1f%% %7.1f%% %6.3f\n", s.label.c_str(),
              s.sentences, 100.0 * s.SentenceAccuracy(),
              100.0 * s.accepted_right / std::max(1, s.sentences), 100.0 * s.Wer(),
              100.0 * s.DeicticAccuracy(), 100.0 * s.rejected / std::max(1, s.sentences), s.Rtf());
  for (const std::string& m : s.mistakes) std::printf("    %s\n", m.c_str());
  if (!s.margins.empty()) {
    std::vector<double> m = s.margins;
    std::sort(m.begin(), m.end());
    auto at = [&](double q) { return m[static_cast<std::size_t>(q * double(m.size() - 1))]; };
    std::printf("    rejection score: min %.2f  5%% %.2f  median %.2f  max %.2f\n", m.front(),
                at(0.05), at(0.5), m.back());
  }
  std::fflush(stdout);
}

// Every command form of the bundled knowledge base's grammar (docs/speech.md), once.
inline const std::vector<std::string>& CommandCorpus() {
  static const std::vector<std::string> kCorpus = {
      "put that there",
      "put this straw in this cup",
      "move the cup here",
      "move cup there",
      "put the book on the box",
      "put the can next to the plate",
      "place that onto the book",
      "set this into my cup",
      "bring my cup here",
      "carry the plate there",
      "pick up that",
      "pick up the spoon",
      "pick this up",
      "take the bottle",
      "lift this",
      "grasp the appliance",
      "give me that",
      "give the bottle to me",
      "hand me my cup",
      "pour this into that cup",
      "pour the bottle in my cup",
      "this is a cup",
      "that is my cup",
      "this is a mug",
      "that is an apple",
      "a mug is a cup",
      "a glass is a cup",
      "stop",
      "cancel",
      "yes",
      "no",
      "retry",
  };
  return kCorpus;
}

}  // namespace plan::testing

// The rejection sets (in and out of the grammar, tuning and held out).
#include "speech_rejection_sets.hpp"
