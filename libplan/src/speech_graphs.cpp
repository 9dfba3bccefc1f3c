// See speech_graphs.hpp.
#include "speech_graphs.hpp"

#include <jsgf.h>

#include <algorithm>
#include <set>
#include <sstream>
#include <utility>

#include "plan/speech_recogniser.hpp"

namespace plan::speech_graphs {
namespace {

// "DH EH R" -> {"DH", "EH", "R"}.
std::vector<std::string> Phones(const std::string& pronunciation) {
  std::vector<std::string> p;
  std::stringstream in(pronunciation);
  for (std::string x; in >> x;) p.push_back(x);
  return p;
}

}  // namespace

bool IsFiller(const std::string& word) {
  return word.empty() || word[0] == '<' || word[0] == '[' || word == "(NULL)";
}

std::string BaseWord(const std::string& word) {
  const auto paren = word.find('(');
  return paren == std::string::npos || paren == 0 ? word : word.substr(0, paren);
}

std::string NonRhoticPronunciation(const std::string& phones) {
  static const std::set<std::string> kVowels = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER",
                                                "EY", "IH", "IY", "OW", "OY", "UH", "UW"};
  std::vector<std::string> p = Phones(phones);
  if (p.size() < 2 || p.back() != "R" || !kVowels.count(p[p.size() - 2])) return {};
  p.back() = "AH";
  std::string out;
  for (const std::string& x : p) out += (out.empty() ? "" : " ") + x;
  return out;
}

std::string LookUp(ps_decoder_t* ps, const std::string& word) {
  char* phones = ps_lookup_word(ps, word.c_str());
  if (!phones) return {};
  std::string s = phones;
  ckd_free(phones);
  return s;
}

fsg_model_t* CompileWithNonRhoticVariants(ps_decoder_t* ps, const std::string& jsgf,
                                          bool variants) {
  jsgf_t* grammar = jsgf_parse_string(jsgf.c_str(), nullptr);
  if (!grammar) return nullptr;
  jsgf_rule_t* rule = jsgf_get_public_rule(grammar);
  fsg_model_t* fsg =
      rule ? jsgf_build_fsg(grammar, rule, ps_get_logmath(ps),
                            static_cast<float>(cmd_ln_float32_r(ps_get_config(ps), "-lw")))
           : nullptr;
  jsgf_grammar_free(grammar);
  if (!fsg || !variants) return fsg;
  const int n = fsg_model_n_word(fsg);
  for (int w = 0; w < n; ++w) {
    const std::string word = fsg_model_word_str(fsg, w);
    const std::string variant = NonRhoticPronunciation(LookUp(ps, word));
    if (variant.empty()) continue;
    // The first free WORD(k), or the one already holding this pronunciation (a grammar set again).
    for (int k = 2;; ++k) {
      const std::string name = word + "(" + std::to_string(k) + ")";
      const std::string known = LookUp(ps, name);
      if (known.empty() && ps_add_word(ps, name.c_str(), variant.c_str(), FALSE) < 0) break;
      if (known.empty() || known == variant) {
        fsg_model_add_alt(fsg, word.c_str(), name.c_str());
        break;
      }
    }
  }
  return fsg;
}

// COMMANDS (a compiled command grammar, not yet given to a search) with ANTI_WORDS allowed
// inside a command: from every state that has a word to say next a null transition leads to a
// hub, left by anti-word k at LOGP[k] to a second hub, from which null transitions lead to every
// state but the start. So an anti-word may stand in for any word of a command or come between
// two, but not before its first word nor after a command with nothing left to say (where it took
// the quiet around an 8 kHz recording). One shared hub: a hub per state made the search prune the
// command path itself. A new graph: an FSG's states are fixed when it is made.
fsg_model_t* WithAntiWords(fsg_model_t* commands, const std::vector<std::string>& anti_words,
                           const std::vector<int32>& logp) {
  const int n = fsg_model_n_state(commands);
  const int in = n, out = n + 1;  // the hubs
  fsg_model_t* fsg = fsg_model_init("competitors", commands->lmath, fsg_model_lw(commands), n + 2);
  fsg->start_state = fsg_model_start_state(commands);
  fsg->final_state = fsg_model_final_state(commands);
  std::vector<std::pair<std::string, std::string>> alternatives;  // (word, variant)
  std::vector<char> says(static_cast<std::size_t>(n), 0);         // has a word arc
  for (int i = 0; i < n; ++i) {
    for (fsg_arciter_t* it = fsg_model_arcs(commands, i); it; it = fsg_arciter_next(it)) {
      const fsg_link_t* link = fsg_arciter_get(it);
      const int wid = fsg_link_wid(link);
      if (wid < 0) {
        fsg_model_null_trans_add(fsg, i, fsg_link_to_state(link), fsg_link_logs2prob(link));
        continue;
      }
      const std::string word = fsg_model_word_str(commands, wid);
      if (fsg_model_is_alt(commands, wid)) {
        alternatives.emplace_back(BaseWord(word), word);
        continue;
      }
      fsg_model_trans_add(fsg, i, fsg_link_to_state(link), fsg_link_logs2prob(link),
                          fsg_model_word_add(fsg, word.c_str()));
      says[static_cast<std::size_t>(i)] = 1;
    }
  }
  for (std::size_t k = 0; k < anti_words.size(); ++k)
    fsg_model_trans_add(fsg, in, out, logp[k], fsg_model_word_add(fsg, anti_words[k].c_str()));
  for (int i = 0; i < n; ++i) {
    if (says[static_cast<std::size_t>(i)]) fsg_model_null_trans_add(fsg, i, in, 0);
    if (i != fsg_model_start_state(commands)) fsg_model_null_trans_add(fsg, out, i, 0);
  }
  std::sort(alternatives.begin(), alternatives.end());
  alternatives.erase(std::unique(alternatives.begin(), alternatives.end()), alternatives.end());
  for (const auto& [word, variant] : alternatives)
    fsg_model_add_alt(fsg, word.c_str(), variant.c_str());
  glist_free(fsg_model_null_trans_closure(fsg, nullptr));
  return fsg;
}

namespace {

// Phones to substitute, insert or delete to turn A into B (Levenshtein over phones).
std::size_t PhoneDistance(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::size_t PhoneCount(ps_decoder_t* ps, const std::string& word) {
  return Phones(LookUp(ps, word)).size();
}

std::vector<std::string> AntiWords(ps_decoder_t* ps, fsg_model_t* grammar, std::size_t count,
                                   std::size_t min_phones, std::size_t min_distance) {
  std::vector<std::vector<std::string>> spoken;  // the grammar's pronunciations, variants included
  for (int w = 0; w < fsg_model_n_word(grammar); ++w)
    spoken.push_back(Phones(LookUp(ps, fsg_model_word_str(grammar, w))));
  std::vector<std::string> out;
  for (const std::string& word : FrequentEnglishWords()) {
    if (out.size() >= count) break;
    if (fsg_model_word_id(grammar, word.c_str()) >= 0) continue;
    const std::vector<std::string> phones = Phones(LookUp(ps, word));
    if (phones.size() < min_phones) continue;
    const bool near = std::any_of(spoken.begin(), spoken.end(), [&](const auto& g) {
      return PhoneDistance(phones, g) < std::max<std::size_t>(min_distance, 1);
    });
    if (!near) out.push_back(word);
  }
  return out;
}

}  // namespace plan::speech_graphs
