// stripe-scene/1 scene.yaml text: ParseSceneYaml (yaml-cpp) and SceneYaml (by hand). The folder
// with its images is scene_folder.cpp.
#include "stereo/scene.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>

#include "scene_images.hpp"

namespace stereo {
namespace fs = std::filesystem;
namespace {

using internal::Printable;

using RowMajor34 = Eigen::Matrix<double, 3, 4, Eigen::RowMajor>;
using RowMajor33 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// ---------------------------------------------------------------------------------------------
// Reading scene.yaml. A bad value deep in the tree is thrown as BadScene by the helpers and
// turned into one Error in ParseSceneYaml, so each helper can stop at the first problem without
// threading an Expected through every level. Every YAML::Node here is const: yaml-cpp's
// non-const operator[] inserts the key it looks up.

struct BadScene {
  std::string what;
};

[[noreturn]] void Fail(std::string what) { throw BadScene{std::move(what)}; }

std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// `key:` with nothing after it is null in YAML; for this format that is the same as no key.
bool Present(const YAML::Node& node) { return node.IsDefined() && !node.IsNull(); }

// What a wrong value is, for the message: " (found 'abc')" or " (found a map)".
std::string Found(const YAML::Node& node) {
  if (node.IsScalar()) return " (found '" + Printable(node.Scalar()) + "')";
  if (node.IsSequence()) return " (found a list of " + std::to_string(node.size()) + ")";
  if (node.IsMap()) return " (found a map)";
  return " (found nothing)";
}

const YAML::Node Require(const YAML::Node& map, const std::string& path, const char* key) {
  const YAML::Node child = map[key];
  if (!Present(child)) Fail("key '" + Join(path, key) + "' is missing");
  return child;
}

const YAML::Node RequireMap(const YAML::Node& map, const std::string& path, const char* key) {
  const YAML::Node child = Require(map, path, key);
  if (!child.IsMap()) Fail(Join(path, key) + " must be a map { ... }" + Found(child));
  return child;
}

bool DecodeFinite(const YAML::Node& node, double& value) {
  return node.IsScalar() && YAML::convert<double>::decode(node, value) && std::isfinite(value);
}

double Number(const YAML::Node& node, const std::string& path) {
  double value = 0.0;
  if (!DecodeFinite(node, value)) Fail(path + " must be a finite number" + Found(node));
  return value;
}

std::vector<double> Numbers(const YAML::Node& node, const std::string& path, std::size_t count) {
  const std::string expected =
      path + " must be exactly " + std::to_string(count) + " finite numbers";
  if (!node.IsSequence() || node.size() != count) Fail(expected + Found(node));
  std::vector<double> values;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node element = *it;
    double value = 0.0;
    if (!DecodeFinite(element, value)) {
      Fail(expected + " (" + path + "[" + std::to_string(values.size()) + "] is not one" +
           Found(element) + ")");
    }
    values.push_back(value);
  }
  return values;
}

// Empty when NAME is a usable path inside the scene folder, else what is wrong with it.
std::string RelativePathProblem(const std::string& name) {
  if (name.empty()) return "is empty: it must name an image file";
  if (name.find('\0') != std::string::npos) return "contains a NUL character";
  const fs::path path(name);
  if (path.is_absolute() || name.front() == '/') {
    return "is an absolute path ('" + Printable(name) +
           "'): paths are relative to the scene folder";
  }
  for (const fs::path& part : path) {
    if (part == "..") {
      return "escapes the scene folder ('" + Printable(name) +
             "'): paths are relative to the scene folder and stay inside it";
    }
  }
  if (!path.has_filename() || path.filename() == ".") {
    return "names a folder ('" + Printable(name) + "'), not an image file";
  }
  return {};
}

std::string FileName(const YAML::Node& map, const std::string& path, const char* key) {
  const YAML::Node node = Require(map, path, key);
  if (!node.IsScalar()) Fail(Join(path, key) + " must be a file name" + Found(node));
  if (const std::string problem = RelativePathProblem(node.Scalar()); !problem.empty()) {
    Fail(Join(path, key) + " " + problem);
  }
  return node.Scalar();
}

StereoImages ImagePair(const YAML::Node& map, const std::string& path, const char* key) {
  const YAML::Node pair = RequireMap(map, path, key);
  StereoImages images;
  images.left_file = FileName(pair, Join(path, key), "left");
  images.right_file = FileName(pair, Join(path, key), "right");
  return images;
}

// The optional part KEY (K, dist, R or t) of a camera map at PATH, or nullopt when absent.
std::optional<std::vector<double>> OptionalNumbers(const YAML::Node& camera,
                                                   const std::string& path, const char* key,
                                                   std::size_t count) {
  const YAML::Node node = camera[key];
  if (!Present(node)) return std::nullopt;
  return Numbers(node, Join(path, key), count);
}

CameraModel Camera(const YAML::Node& cameras, const char* side) {
  const std::string path = std::string("cameras.") + side;
  const YAML::Node node = RequireMap(cameras, "cameras", side);
  CameraModel camera;
  camera.P = RowMajor34(Numbers(Require(node, path, "P"), path + ".P", 12).data());
  if (const auto K = OptionalNumbers(node, path, "K", 9)) camera.K = RowMajor33(K->data());
  if (const auto dist = OptionalNumbers(node, path, "dist", 5)) {
    camera.dist = Distortion{};
    std::copy(dist->begin(), dist->end(), camera.dist->begin());
  }
  if (const auto R = OptionalNumbers(node, path, "R", 9)) camera.R = RowMajor33(R->data());
  if (const auto t = OptionalNumbers(node, path, "t", 3)) camera.t = Eigen::Vector3d(t->data());
  if (auto valid = ValidateCamera(camera, path); !valid) Fail(valid.error().message);
  return camera;
}

LaserFrame Laser(const YAML::Node& entry, const std::string& path) {
  if (!entry.IsMap()) {
    Fail(path + " must be a map { t: ..., pointer_off: { ... }, pointer_on: { ... } }" +
         Found(entry));
  }
  // The one mistake this format was designed around: PyYAML and other YAML 1.1 readers turn
  // bare off / on into the booleans false / true.
  for (const char* bare : {"off", "on", "false", "true"}) {
    if (entry[bare].IsDefined()) {
      Fail(path + " has the key '" + bare +
           "': the keys are pointer_off / pointer_on (YAML 1.1 reads bare off / on as booleans)");
    }
  }
  LaserFrame frame;
  frame.t = Number(Require(entry, path, "t"), path + ".t");
  frame.pointer_off = ImagePair(entry, path, "pointer_off");
  frame.pointer_on = ImagePair(entry, path, "pointer_on");
  return frame;
}

int PositiveInteger(const YAML::Node& node, const std::string& path) {
  int value = 0;
  if (!node.IsScalar() || !YAML::convert<int>::decode(node, value) || value <= 0) {
    Fail(path + " must be two positive integers [width, height]" + Found(node));
  }
  return value;
}

Scene ParseRoot(const YAML::Node& root) {
  if (!Present(root)) Fail("is empty: expected a stripe-scene/1 scene.yaml");
  if (!root.IsMap()) Fail("is not a YAML map of keys: expected a stripe-scene/1 scene.yaml");
  const YAML::Node format = root["format"];
  if (!Present(format)) Fail("key 'format' is missing (expected 'format: stripe-scene/1')");
  if (!format.IsScalar() || format.Scalar() != kSceneFormat) {
    Fail("format must be exactly 'stripe-scene/1'" + Found(format));
  }

  Scene scene;
  const YAML::Node size = Require(root, "", "image_size");
  if (!size.IsSequence() || size.size() != 2) {
    Fail("image_size must be two positive integers [width, height]" + Found(size));
  }
  scene.width = PositiveInteger(size[0], "image_size");
  scene.height = PositiveInteger(size[1], "image_size");

  const YAML::Node cameras = RequireMap(root, "", "cameras");
  scene.left = Camera(cameras, "left");
  scene.right = Camera(cameras, "right");
  scene.table_z = Number(Require(RequireMap(root, "", "table"), "table", "z"), "table.z");

  const YAML::Node images = RequireMap(root, "", "images");
  scene.stripes = ImagePair(images, "images", "stripes");
  if (Present(images["ambient"])) scene.ambient = ImagePair(images, "images", "ambient");

  const YAML::Node laser = root["laser"];
  if (Present(laser)) {
    if (!laser.IsSequence()) Fail("laser must be a list of frames" + Found(laser));
    for (auto it = laser.begin(); it != laser.end(); ++it) {
      scene.laser.push_back(Laser(*it, "laser[" + std::to_string(scene.laser.size()) + "]"));
    }
  }
  return scene;
}

// ---------------------------------------------------------------------------------------------
// Writing scene.yaml by hand rather than through YAML::Emitter, for the flow layout DATASET.md
// shows and for exact numbers.

// The shortest text that reads back to the same double (std::to_chars), always with a '.' so
// that YAML 1.1 readers such as PyYAML see a float: "0.0", "800.0", "1.0e+20", "1.5e-07".
std::string Num(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  std::string text(buffer, result.ptr);
  if (text.find('.') == std::string::npos) {
    const std::size_t exponent = text.find('e');
    text.insert(exponent == std::string::npos ? text.size() : exponent, ".0");
  }
  return text;
}

template <typename Values>
std::string NumList(const Values& values) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < static_cast<Eigen::Index>(values.size()); ++i) {
    out += (i ? ", " : "") + Num(values.data()[i]);
  }
  return out + "]";
}

// A file name as a plain scalar when no YAML reader can take it for anything but a string
// (starts with a letter or '_', only [A-Za-z0-9_.-/], not a YAML 1.1 boolean or null);
// otherwise double-quoted. Bytes >= 0x80 stay raw: a \x escape would mean a code point.
std::string Str(const std::string& text) {
  static const char* const kReserved[] = {"y",   "n",    "yes",   "no",  "on",
                                          "off", "true", "false", "null"};
  const auto safe = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-' ||
           c == '/';
  };
  bool plain = !text.empty() &&
               (std::isalpha(static_cast<unsigned char>(text[0])) || text[0] == '_') &&
               std::all_of(text.begin(), text.end(), safe);
  std::string lower;
  for (const char c : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : kReserved) plain = plain && lower != word;
  if (plain) return text;
  std::string out = "\"";
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string PairYaml(const StereoImages& images) {
  return "{ left: " + Str(images.left_file) + ", right: " + Str(images.right_file) + " }";
}

// "{ P: [...] }", or with the optional parts one per line, aligned under P (which starts at
// column `indent`).
std::string CameraYaml(const CameraModel& camera, std::size_t indent) {
  const std::string next = ",\n" + std::string(indent, ' ');
  std::string out = "{ P: " + NumList(RowMajor34(camera.P));
  if (camera.K) out += next + "K: " + NumList(RowMajor33(*camera.K));
  if (camera.dist) out += next + "dist: " + NumList(*camera.dist);
  if (camera.R) out += next + "R: " + NumList(RowMajor33(*camera.R));
  if (camera.t) out += next + "t: " + NumList(*camera.t);
  return out + " }";
}

}  // namespace

namespace internal {

std::string Printable(const std::string& text, std::size_t max_length) {
  std::string out;
  for (const char c : text.substr(0, max_length)) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", byte);
      out += escaped;
    } else {
      out += c;
    }
  }
  return text.size() > max_length ? out + "..." : out;
}

void AssignStandardFileNames(Scene& scene) {
  auto ignored = ForEachImage(scene,
                              [](const std::string&, std::string& name, cv::Mat&,
                                 const std::string& standard) -> Expected<void> {
                                if (name.empty()) name = standard;
                                return {};
                              });
  (void)ignored;
}

}  // namespace internal

std::string SceneYaml(const Scene& input) {
  Scene scene = input;  // cv::Mat copies share pixels; only the names change
  internal::AssignStandardFileNames(scene);
  std::string out = std::string("format: ") + kSceneFormat + "\n";
  out +=
      "image_size: [" + std::to_string(scene.width) + ", " + std::to_string(scene.height) + "]\n";
  out += "cameras:\n";
  out += "  left:  " + CameraYaml(scene.left, 11) + "\n";
  out += "  right: " + CameraYaml(scene.right, 11) + "\n";
  out += "table: { z: " + Num(scene.table_z) + " }\n";
  out += "images:\n";
  out += "  stripes: " + PairYaml(scene.stripes) + "\n";
  if (scene.ambient) out += "  ambient: " + PairYaml(*scene.ambient) + "\n";
  if (!scene.laser.empty()) out += "laser:\n";
  for (const LaserFrame& frame : scene.laser) {
    const std::string head = "  - { t: " + Num(frame.t) + ", ";
    out += head + "pointer_off: " + PairYaml(frame.pointer_off) + ",\n";
    out += std::string(head.size(), ' ') + "pointer_on:  " + PairYaml(frame.pointer_on) + " }\n";
  }
  return out;
}

Expected<Scene> ParseSceneYaml(const std::string& text, const std::string& source) {
  std::optional<YAML::Node> root;
  try {
    root.emplace(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    // yaml-cpp's marks count from 0; editors count lines and columns from 1.
    const std::string where = e.mark.is_null()
                                  ? std::string()
                                  : " at line " + std::to_string(e.mark.line + 1) + ", column " +
                                        std::to_string(e.mark.column + 1);
    return Unexpected(source + ": YAML syntax error" + where + ": " + Printable(e.msg));
  }
  try {
    return ParseRoot(*root);
  } catch (const BadScene& bad) {
    return Unexpected(source + ": " + bad.what);
  } catch (const YAML::Exception& e) {  // a lookup yaml-cpp refused: still bad input, not a bug
    return Unexpected(source + ": malformed scene: " + Printable(e.msg));
  }
}

}  // namespace stereo
