// What the user said, as words the planner can bind: the text of a spoken or typed command
// after each deictic word has been replaced by its binding ("put blob:2 location:0.6,0.1,0").
//
// Paper, "Experiments": the TASK is the verb, the THING (task focus) an object, the LOCATION
// (destination) a point or an object; "[that]" and "[there]" come from pointing.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "stereo/expected.hpp"

namespace plan {

// One argument word: a bound blob, a bound location, a noun, or a deictic word no gesture
// bound ("this", "there").
struct Reference {
  enum class Kind { kBlob, kLocation, kNoun, kUnbound } kind = Kind::kNoun;
  std::string word;                                 // "blob:2", "cup", "there"
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // kLocation, metres
  bool IsObject() const { return kind == Kind::kBlob || kind == Kind::kNoun; }
};

struct Command {
  std::string text;                  // as said
  std::vector<std::string> words;    // lower case, articles kept
  std::string verb;                  // first word
  std::vector<Reference> arguments;  // after the verb, fillers dropped, in order
  bool into = false;                 // "in" / "into" was said
};

// Splits TEXT into words; "location:x,y,z" must hold three finite numbers and "blob:N" an
// integer (an Error names the word otherwise).
stereo::Expected<Command> ParseCommand(const std::string& text);

// "blob:2" / "location:..." / a noun / a deictic word.
stereo::Expected<Reference> ParseReference(const std::string& word);

}  // namespace plan
