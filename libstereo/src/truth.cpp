// truth.json reader, validator and writer (nlohmann::json).
#include "stereo/truth.hpp"

#include <climits>
#include <cmath>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>

#include "stereo/file_io.hpp"

namespace stereo {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;  // keeps the keys in the order DATASET.md shows

// ---------------------------------------------------------------------------------------------
// Reading. A malformed value deep in the tree is thrown as BadTruth by the helpers and turned
// into one Error in ParseTruthJson, so each helper can stop at the first problem without
// threading an Expected through every level.

struct BadTruth {
  std::string what;
};

[[noreturn]] void Fail(const std::string& path, const std::string& what) {
  throw BadTruth{path + " " + what};
}

std::string Key(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

std::string Index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

// OBJECT[KEY], or nullptr where the key is absent or null.
const Json* Optional(const Json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() || it->is_null() ? nullptr : &*it;
}

const Json& Required(const Json& object, const std::string& path, const char* key) {
  const auto it = object.find(key);
  if (it == object.end()) Fail(Key(path, key), "is missing");
  return *it;
}

// Finiteness is ValidateTruth's job; here only the JSON type is checked.
double Number(const Json& value, const std::string& path) {
  if (!value.is_number()) Fail(path, "is not a finite number");
  return value.get<double>();
}

int Integer(const Json& value, const std::string& path) {
  if (value.is_number_unsigned()) {
    if (value.get<std::uint64_t>() <= static_cast<std::uint64_t>(INT_MAX)) return value.get<int>();
  } else if (value.is_number_integer()) {
    const std::int64_t v = value.get<std::int64_t>();
    if (v >= INT_MIN && v <= INT_MAX) return static_cast<int>(v);
  }
  Fail(path, "is not an integer");
}

template <int N>
Eigen::Matrix<double, N, 1> Vector(const Json& value, const std::string& path) {
  if (!value.is_array() || value.size() != N) {
    Fail(path, "must be a list of " + std::to_string(N) + " numbers");
  }
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = Number(value[i], Index(path, i));
  return v;
}

template <int N>
std::optional<Eigen::Matrix<double, N, 1>> OptionalVector(const Json& object,
                                                          const std::string& path,
                                                          const char* key) {
  const Json* value = Optional(object, key);
  if (value == nullptr) return std::nullopt;
  return Vector<N>(*value, Key(path, key));
}

// The list OBJECT[KEY]; an absent or null key reads as an empty list.
const Json& List(const Json& object, const std::string& path, const char* key) {
  static const Json kEmpty = Json::array();
  const Json* value = Optional(object, key);
  if (value == nullptr) return kEmpty;
  if (!value->is_array()) Fail(Key(path, key), "must be a list");
  return *value;
}

void RequireObject(const Json& value, const std::string& path) {
  if (!value.is_object()) Fail(path, "must be an object { ... }");
}

TruthObject ParseObject(const Json& value, const std::string& path) {
  RequireObject(value, path);
  TruthObject object;
  object.id = Integer(Required(value, path, "id"), Key(path, "id"));
  const Json& class_name = Required(value, path, "class");
  if (!class_name.is_string()) Fail(Key(path, "class"), "must be a string");
  object.class_name = class_name.get<std::string>();
  object.center = Vector<3>(Required(value, path, "center"), Key(path, "center"));
  object.yaw = Number(Required(value, path, "yaw"), Key(path, "yaw"));
  object.size = Vector<3>(Required(value, path, "size"), Key(path, "size"));
  return object;
}

TruthLaser ParseLaser(const Json& value, const std::string& path) {
  RequireObject(value, path);
  TruthLaser laser;
  laser.t = Number(Required(value, path, "t"), Key(path, "t"));
  laser.point = OptionalVector<3>(value, path, "point");
  laser.left = OptionalVector<2>(value, path, "left");
  laser.right = OptionalVector<2>(value, path, "right");
  if (const Json* object = Optional(value, "object")) {
    laser.object = Integer(*object, Key(path, "object"));
  }
  return laser;
}

TruthSegment ParseSegment(const Json& value, const std::string& path) {
  RequireObject(value, path);
  TruthSegment segment;
  segment.id = Integer(Required(value, path, "id"), Key(path, "id"));
  segment.stripe = Integer(Required(value, path, "stripe"), Key(path, "stripe"));
  segment.object = Integer(Required(value, path, "object"), Key(path, "object"));
  segment.y_first = Integer(Required(value, path, "y_first"), Key(path, "y_first"));
  const Json& x = Required(value, path, "x");
  if (!x.is_array()) Fail(Key(path, "x"), "must be a list of numbers, one per row");
  segment.x.reserve(x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    segment.x.push_back(Number(x[i], Index(path + ".x", i)));
  return segment;
}

TruthPair ParsePair(const Json& value, const std::string& path) {
  RequireObject(value, path);
  return TruthPair{Integer(Required(value, path, "left"), Key(path, "left")),
                   Integer(Required(value, path, "right"), Key(path, "right"))};
}

template <typename T, typename Parse>
std::vector<T> ParseList(const Json& list, const std::string& path, Parse parse) {
  std::vector<T> items;
  items.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) items.push_back(parse(list[i], Index(path, i)));
  return items;
}

SceneTruth ParseRoot(const Json& root) {
  RequireObject(root, "the top level");
  SceneTruth truth;
  truth.objects = ParseList<TruthObject>(List(root, "", "objects"), "objects", ParseObject);
  truth.laser = ParseList<TruthLaser>(List(root, "", "laser"), "laser", ParseLaser);
  if (const Json* segments = Optional(root, "segments")) {
    RequireObject(*segments, "segments");
    truth.segments_left =
        ParseList<TruthSegment>(List(*segments, "segments", "left"), "segments.left", ParseSegment);
    truth.segments_right = ParseList<TruthSegment>(List(*segments, "segments", "right"),
                                                   "segments.right", ParseSegment);
  }
  truth.pairs = ParseList<TruthPair>(List(root, "", "pairs"), "pairs", ParsePair);
  return truth;
}

// ---------------------------------------------------------------------------------------------
// Validation: returns the first problem as "PATH what is wrong", or an empty string.

std::string NonFinite(double value, const std::string& path) {
  return std::isfinite(value) ? std::string() : path + " is not a finite number";
}

template <typename Derived>
std::string NonFinite(const Eigen::MatrixBase<Derived>& v, const std::string& path) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v(i)))
      return Index(path, static_cast<std::size_t>(i)) + " is not a finite number";
  }
  return {};
}

std::string CheckObjects(const std::vector<TruthObject>& objects) {
  std::map<int, std::size_t> first_use;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const TruthObject& object = objects[i];
    const std::string path = Index("objects", i);
    if (object.id < 1) return path + ".id must be >= 1 (0 is the table)";
    if (const auto [it, fresh] = first_use.emplace(object.id, i); !fresh) {
      return path + ".id " + std::to_string(object.id) + " is also used by " +
             Index("objects", it->second);
    }
    for (std::string problem :
         {NonFinite(object.center, path + ".center"), NonFinite(object.yaw, path + ".yaw"),
          NonFinite(object.size, path + ".size")}) {
      if (!problem.empty()) return problem;
    }
    for (int k = 0; k < 3; ++k) {
      if (object.size(k) < 0.0) return Index(path + ".size", k) + " is negative";
    }
  }
  return {};
}

std::string CheckLaser(const std::vector<TruthLaser>& laser) {
  for (std::size_t i = 0; i < laser.size(); ++i) {
    const TruthLaser& frame = laser[i];
    const std::string path = Index("laser", i);
    std::string problem = NonFinite(frame.t, path + ".t");
    if (problem.empty() && frame.point) problem = NonFinite(*frame.point, path + ".point");
    if (problem.empty() && frame.left) problem = NonFinite(*frame.left, path + ".left");
    if (problem.empty() && frame.right) problem = NonFinite(*frame.right, path + ".right");
    if (!problem.empty()) return problem;
    if (frame.object < -1) return path + ".object must be -1 (nothing), 0 (table) or an object id";
  }
  return {};
}

// Segment ids are unique across both images: a pair names ids, not (image, id) tuples.
std::string CheckSegments(const std::vector<TruthSegment>& segments, const std::string& path,
                          std::map<int, std::string>& owner) {
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const TruthSegment& segment = segments[i];
    const std::string here = Index(path, i);
    if (const auto [it, fresh] = owner.emplace(segment.id, here); !fresh) {
      return here + ".id " + std::to_string(segment.id) + " is also used by " + it->second;
    }
    if (segment.y_first < 0) return here + ".y_first is negative";
    for (std::size_t k = 0; k < segment.x.size(); ++k) {
      if (!std::isfinite(segment.x[k])) return Index(here + ".x", k) + " is not a finite number";
    }
  }
  return {};
}

std::string CheckPairs(const SceneTruth& truth, const std::map<int, std::string>& owner) {
  // An id names a segment of the right image side when its owner's path starts with that list.
  const auto names = [&owner](int id, const std::string& list) {
    const auto it = owner.find(id);
    return it != owner.end() && it->second.rfind(list + "[", 0) == 0;
  };
  for (std::size_t i = 0; i < truth.pairs.size(); ++i) {
    const TruthPair& pair = truth.pairs[i];
    const std::string path = Index("pairs", i);
    if (!names(pair.left, "segments.left")) {
      return path + ".left names segment " + std::to_string(pair.left) +
             ", which is not in segments.left";
    }
    if (!names(pair.right, "segments.right")) {
      return path + ".right names segment " + std::to_string(pair.right) +
             ", which is not in segments.right";
    }
  }
  return {};
}

// ---------------------------------------------------------------------------------------------
// Writing.

template <typename Derived>
OrderedJson Array(const Eigen::MatrixBase<Derived>& v) {
  OrderedJson array = OrderedJson::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) array.push_back(v(i));
  return array;
}

template <typename Vector>
OrderedJson ArrayOrNull(const std::optional<Vector>& v) {
  return v ? Array(*v) : OrderedJson(nullptr);
}

// One element per line, compact within the line, so a diff shows which object or segment moved.
// Invalid UTF-8 in a class name is replaced rather than thrown: the writer never fails on text.
template <typename T, typename ToJson>
void AppendList(std::string& out, const std::vector<T>& items, ToJson to_json,
                const std::string& indent) {
  if (items.empty()) {
    out += "[]";
    return;
  }
  out += "[\n";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += indent + "  " +
           to_json(items[i]).dump(-1, ' ', false, OrderedJson::error_handler_t::replace);
    out += i + 1 < items.size() ? ",\n" : "\n";
  }
  out += indent + "]";
}

}  // namespace

Expected<void> ValidateTruth(const SceneTruth& truth, const std::string& source) {
  std::map<int, std::string> owner;  // segment id -> path of the segment that has it
  for (const std::string& problem :
       {CheckObjects(truth.objects), CheckLaser(truth.laser),
        CheckSegments(truth.segments_left, "segments.left", owner),
        CheckSegments(truth.segments_right, "segments.right", owner), CheckPairs(truth, owner)}) {
    if (!problem.empty()) return Unexpected(source + ": " + problem);
  }
  return {};
}

std::string TruthJson(const SceneTruth& truth) {
  std::string out = "{\n  \"objects\": ";
  AppendList(
      out, truth.objects,
      [](const TruthObject& o) {
        return OrderedJson{{"id", o.id},
                           {"class", o.class_name},
                           {"center", Array(o.center)},
                           {"yaw", o.yaw},
                           {"size", Array(o.size)}};
      },
      "  ");
  out += ",\n  \"laser\": ";
  AppendList(
      out, truth.laser,
      [](const TruthLaser& l) {
        return OrderedJson{{"t", l.t},
                           {"point", ArrayOrNull(l.point)},
                           {"left", ArrayOrNull(l.left)},
                           {"right", ArrayOrNull(l.right)},
                           {"object", l.object}};
      },
      "  ");
  const auto segment_json = [](const TruthSegment& s) {
    return OrderedJson{{"id", s.id},
                       {"stripe", s.stripe},
                       {"object", s.object},
                       {"y_first", s.y_first},
                       {"x", s.x}};
  };
  out += ",\n  \"segments\": {\n    \"left\": ";
  AppendList(out, truth.segments_left, segment_json, "    ");
  out += ",\n    \"right\": ";
  AppendList(out, truth.segments_right, segment_json, "    ");
  out += "\n  },\n  \"pairs\": ";
  AppendList(
      out, truth.pairs,
      [](const TruthPair& p) {
        return OrderedJson{{"left", p.left}, {"right", p.right}};
      },
      "  ");
  out += "\n}\n";
  return out;
}

Expected<SceneTruth> ParseTruthJson(const std::string& text, const std::string& source) {
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {
    // A syntax error ("[json.exception.parse_error.101] parse error at line L, column C: ...")
    // or a number too large for a double ("[json.exception.out_of_range.406] number overflow
    // parsing '1e999'"). The bracketed id means nothing to a person.
    std::string what = e.what();
    if (const std::size_t end = what.find("] "); what.rfind("[json.", 0) == 0 && end != what.npos) {
      what.erase(0, end + 2);
    }
    const bool syntax = dynamic_cast<const Json::parse_error*>(&e) != nullptr;
    return Unexpected(source + (syntax ? ": JSON syntax error: " : ": invalid JSON: ") + what);
  }
  SceneTruth truth;
  try {
    truth = ParseRoot(root);
  } catch (const BadTruth& bad) {
    return Unexpected(source + ": " + bad.what);
  }
  if (auto valid = ValidateTruth(truth, source); !valid) return valid.error();
  return truth;
}

Expected<SceneTruth> ReadTruth(const std::filesystem::path& file) {
  Expected<std::string> text = ReadTextFile(file);
  if (!text) return text.error();
  return ParseTruthJson(*text, file.string());
}

Expected<void> WriteTruth(const std::filesystem::path& file, const SceneTruth& truth) {
  if (auto valid = ValidateTruth(truth, file.string()); !valid) return valid;
  return WriteFileAtomically(file, TruthJson(truth));
}

}  // namespace stereo
