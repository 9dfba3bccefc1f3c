#include "plan/command.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <set>
#include <sstream>

namespace plan {
namespace {

const std::set<std::string> kDeictic = {"this", "that", "these", "those", "here", "there", "it"};
// Words that carry no argument: articles, prepositions, the "up" of "pick up".
const std::set<std::string> kFiller = {"the", "a",      "an",   "up", "to",   "on", "onto",
                                       "at",  "please", "from", "of", "with", "me"};

bool ParseNumber(const std::string& text, double& value) {
  if (text.empty()) return false;
  char* end = nullptr;
  value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(value);
}

}  // namespace

stereo::Expected<Reference> ParseReference(const std::string& word) {
  Reference r;
  r.word = word;
  if (word.rfind("blob:", 0) == 0) {
    const std::string n = word.substr(5);
    if (n.empty() || !std::all_of(n.begin(), n.end(), ::isdigit) || n.size() > 9) {
      return stereo::Unexpected("'" + word + "': blob:N wants a blob id N");
    }
    r.kind = Reference::Kind::kBlob;
    return r;
  }
  if (word.rfind("location:", 0) == 0) {
    std::stringstream parts(word.substr(9));
    std::string part;
    int i = 0;
    while (std::getline(parts, part, ',')) {
      double v = 0.0;
      if (i >= 3 || !ParseNumber(part, v)) {
        return stereo::Unexpected("'" + word + "': location wants three numbers x,y,z (metres)");
      }
      r.point[i++] = v;
    }
    if (i != 3) {
      return stereo::Unexpected("'" + word + "': location wants three numbers x,y,z (metres)");
    }
    r.kind = Reference::Kind::kLocation;
    return r;
  }
  r.kind = kDeictic.count(word) ? Reference::Kind::kUnbound : Reference::Kind::kNoun;
  return r;
}

stereo::Expected<Command> ParseCommand(const std::string& text) {
  Command c;
  c.text = text;
  std::string word;
  std::stringstream in(text);
  while (in >> word) {
    while (!word.empty() &&
           (word.back() == '.' || word.back() == '!' || word.back() == '?' || word.back() == ';')) {
      word.pop_back();
    }
    if (word.empty()) continue;
    if (word.rfind("location:", 0) != 0) {
      std::transform(word.begin(), word.end(), word.begin(),
                     [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
    }
    c.words.push_back(word);
  }
  if (c.words.empty()) return stereo::Unexpected("nothing was said");
  c.verb = c.words[0];
  for (std::size_t i = 1; i < c.words.size(); ++i) {
    const std::string& w = c.words[i];
    if (w == "in" || w == "into") {
      c.into = true;
      continue;
    }
    if (kFiller.count(w)) continue;
    auto r = ParseReference(w);
    if (!r) return r.error();
    c.arguments.push_back(*r);
  }
  return c;
}

}  // namespace plan
