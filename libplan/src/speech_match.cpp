// Typed text through the command grammar, and the hmi-listen JSON (plan/speech_grammar.hpp,
// plan/speech.hpp). The grammar is compiled by sphinxbase's own JSGF compiler into the
// finite-state graph the recogniser searches, so typed and spoken input share one language.
#include <err.h>
#include <fsg_model.h>
#include <jsgf.h>
#include <logmath.h>

#include <algorithm>
#include <set>

#include "plan/speech_grammar.hpp"

namespace plan {

struct GrammarMatcher::Graph {
  struct Arc {
    int word;  // index into vocab; -1: a null (epsilon) arc
    int to;
  };
  std::vector<std::vector<Arc>> arcs;  // by state
  std::vector<std::string> vocab;
  int start = 0;
  int final = 0;

  std::set<int> Closure(std::set<int> states) const {
    std::vector<int> pending(states.begin(), states.end());
    while (!pending.empty()) {
      const int s = pending.back();
      pending.pop_back();
      for (const Arc& a : arcs[static_cast<std::size_t>(s)]) {
        if (a.word < 0 && states.insert(a.to).second) pending.push_back(a.to);
      }
    }
    return states;
  }
};

GrammarMatcher::GrammarMatcher(std::unique_ptr<Graph> graph) : graph_(std::move(graph)) {}
GrammarMatcher::~GrammarMatcher() = default;

stereo::Expected<std::unique_ptr<GrammarMatcher>> GrammarMatcher::Create(const std::string& jsgf) {
  err_set_logfp(nullptr);  // sphinxbase logs to stderr by default; errors come back as values
  jsgf_t* grammar = jsgf_parse_string(jsgf.c_str(), nullptr);
  if (!grammar) return stereo::Unexpected("the JSGF grammar does not compile");
  jsgf_rule_t* rule = jsgf_get_public_rule(grammar);
  if (!rule) {
    jsgf_grammar_free(grammar);
    return stereo::Unexpected("the JSGF grammar has no public rule");
  }
  logmath_t* lmath = logmath_init(1.0001, 0, 0);
  fsg_model_t* fsg = jsgf_build_fsg(grammar, rule, lmath, 1.0f);
  if (!fsg) {
    logmath_free(lmath);
    jsgf_grammar_free(grammar);
    return stereo::Unexpected("the JSGF grammar does not build a finite-state graph");
  }
  auto graph = std::make_unique<Graph>();
  const int n = fsg_model_n_state(fsg);
  graph->arcs.resize(static_cast<std::size_t>(n));
  graph->start = fsg_model_start_state(fsg);
  graph->final = fsg_model_final_state(fsg);
  for (int w = 0; w < fsg_model_n_word(fsg); ++w)
    graph->vocab.push_back(fsg_model_word_str(fsg, w));
  for (int s = 0; s < n; ++s) {
    for (fsg_arciter_t* it = fsg_model_arcs(fsg, s); it; it = fsg_arciter_next(it)) {
      const fsg_link_t* link = fsg_arciter_get(it);
      graph->arcs[static_cast<std::size_t>(s)].push_back(
          {fsg_link_wid(link), fsg_link_to_state(link)});
    }
  }
  fsg_model_free(fsg);
  logmath_free(lmath);
  jsgf_grammar_free(grammar);
  return std::unique_ptr<GrammarMatcher>(new GrammarMatcher(std::move(graph)));
}

std::size_t GrammarMatcher::AcceptedPrefix(const std::vector<std::string>& words) const {
  const Graph& g = *graph_;
  std::set<int> states = g.Closure({g.start});
  for (std::size_t i = 0; i < words.size(); ++i) {
    std::set<int> next;
    for (int s : states) {
      for (const Graph::Arc& a : g.arcs[static_cast<std::size_t>(s)]) {
        if (a.word >= 0 && g.vocab[static_cast<std::size_t>(a.word)] == words[i]) next.insert(a.to);
      }
    }
    if (next.empty()) return i;
    states = g.Closure(std::move(next));
  }
  return states.count(g.final) ? words.size() + 1 : words.size();
}

Utterance UnderstandTyped(const CommandGrammar& grammar, const GrammarMatcher& matcher,
                          const std::string& text) {
  Utterance u;
  const std::vector<std::string> words = SpokenWords(text);
  std::string joined;
  for (const std::string& w : words) joined += (joined.empty() ? "" : " ") + w;
  u.best_guess = joined;
  u.unspeakable = grammar.unspeakable;
  if (words.empty()) {
    u.reason = "nothing was said";
    return u;
  }
  const std::size_t prefix = matcher.AcceptedPrefix(words);
  if (prefix == words.size() + 1) {
    u.text = joined;
    u.command = PlannerText(grammar, words);
    for (const std::string& w : words) u.words.push_back({w, std::nullopt, std::nullopt});
    u.understood = true;
    u.confidence = 1.0;
    return u;
  }
  u.reason = prefix < words.size()
                 ? "out of grammar: the command language has no '" + words[prefix] + "' after '" +
                       std::string(prefix ? words[prefix - 1] : "(start)") + "'"
                 : "out of grammar: '" + joined + "' is not a whole command";
  return u;
}

nlohmann::json UtteranceJson(const Utterance& u) {
  nlohmann::json words = nlohmann::json::array();
  auto time = [](const std::optional<double>& t) {
    return t ? nlohmann::json(*t) : nlohmann::json(nullptr);
  };
  for (const SpokenWord& w : u.words) {
    words.push_back({{"word", w.word}, {"start", time(w.start)}, {"end", time(w.end)}});
  }
  nlohmann::json j = {{"text", u.text},
                      {"words", words},
                      {"confidence", u.confidence},
                      {"understood", u.understood},
                      {"reason", u.understood ? nlohmann::json(nullptr) : nlohmann::json(u.reason)},
                      {"command", u.command},
                      {"best_guess", u.best_guess},
                      {"unspeakable", u.unspeakable}};
  if (u.margin) {
    j["scores"] = {
        {"grammar", *u.grammar_score}, {"phone_loop", *u.phone_loop_score}, {"margin", *u.margin}};
    if (u.worst_word_margin) j["scores"]["worst_word_margin"] = *u.worst_word_margin;
    if (u.worst_words_margin) j["scores"]["worst_words_margin"] = *u.worst_words_margin;
    if (u.rejection_score) j["scores"]["rejection_score"] = *u.rejection_score;
    if (u.word_frames_margin) j["scores"]["word_frames_margin"] = *u.word_frames_margin;
    if (u.deciding_score) j["scores"]["deciding_score"] = *u.deciding_score;
    if (u.long_word_margin) j["scores"]["long_word_margin"] = *u.long_word_margin;
    j["scores"]["noise_floor"] = u.noise_floor;
    if (u.anti_words_used) j["scores"]["anti_words_used"] = *u.anti_words_used;
  }
  if (u.anti_words_used) j["competitor_guess"] = u.competitor_guess;
  if (u.audio_seconds > 0.0) {
    j["audio_seconds"] = u.audio_seconds;
    j["real_time_factor"] = u.decode_seconds / u.audio_seconds;
  }
  return j;
}

}  // namespace plan
