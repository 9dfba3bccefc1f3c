// stripe-scene/1 (scene.hpp, truth.hpp): what is written reads back bit for bit, the text is
// stable, and every malformed scene or truth file is refused with its file name and key.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cfloat>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "temp_folder.hpp"

namespace stereo {
namespace {

namespace fs = std::filesystem;
using testing::Contains;
using testing::TempFolder;

constexpr int kWidth = 64;
constexpr int kHeight = 48;

// ---------------------------------------------------------------------------------------------
// Fixtures: a small scene with every optional part, and a truth file that goes with it.

cv::Mat RandomImage(int type, std::uint64_t seed) {
  cv::Mat image(kHeight, kWidth, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

CameraModel MakeCamera(double x, bool calibrated) {
  Eigen::Matrix3d K;
  K << 80.25, 0.0, 31.5, 0.0, 80.125, 23.5, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.1 + x, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(x, 0.02, 0.7);
  CameraModel camera;
  camera.P = ComposeProjection(K, R, t);
  if (calibrated) {
    camera.K = K;
    camera.dist = Distortion{0.1, -0.05, 0.001, -0.002, 0.01};
    camera.R = R;
    camera.t = t;
  }
  return camera;
}

Scene MakeScene() {
  Scene scene;
  scene.width = kWidth;
  scene.height = kHeight;
  scene.left = MakeCamera(0.06, true);
  scene.right = MakeCamera(-0.06, false);
  scene.table_z = -0.0125;
  scene.stripes = {"", "", RandomImage(CV_8UC1, 1), RandomImage(CV_8UC1, 2)};
  // Own names, one in a subfolder, to show that names are kept and folders created.
  scene.ambient = StereoImages{"ambient/left.png", "ambient_r.png", RandomImage(CV_8UC3, 3),
                               RandomImage(CV_8UC3, 4)};
  for (int i = 0; i < 2; ++i) {
    LaserFrame frame;
    frame.t = i == 0 ? 0.4 : 1.0 / 3.0;
    frame.pointer_off = {"", "", RandomImage(CV_8UC3, 10 + i), RandomImage(CV_8UC1, 20 + i)};
    frame.pointer_on = {"", "", RandomImage(CV_8UC3, 30 + i), RandomImage(CV_8UC1, 40 + i)};
    scene.laser.push_back(frame);
  }
  return scene;
}

SceneTruth MakeTruth() {
  SceneTruth truth;
  truth.objects.push_back({1, "box", {0.52, 0.08, 0.03}, 0.31, {0.20, 0.13, 0.06}});
  truth.objects.push_back({2, "cup", {0.41, -0.1, 0.045}, -1.0 / 3.0, {0.08, 0.08, 0.09}});
  truth.laser.push_back({0.4, Eigen::Vector3d(0.5, 0.05, 0.06), Eigen::Vector2d(31.25, 24.1),
                         Eigen::Vector2d(28.0, 24.1), 1});
  truth.laser.push_back({1.0 / 3.0, std::nullopt, std::nullopt, std::nullopt, -1});
  for (int i = 0; i < 5; ++i) {
    truth.segments_left.push_back({3 + i, 12 + i, 1, 20, {10.25, 10.5 + i, 1.0 / 3.0}});
    truth.segments_right.push_back({10 + i, 12 + i, i == 4 ? 0 : 1, 21, {8.0, 8.125, -0.0}});
  }
  truth.pairs = {{3, 10}, {4, 11}, {7, 14}};
  return truth;
}

// ---------------------------------------------------------------------------------------------
// Bit-exact comparisons.

void ExpectSameBits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}

template <typename A, typename B>
void ExpectSameNumbers(const A& a, const B& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < static_cast<std::size_t>(a.size()); ++i) {
    ExpectSameBits(a.data()[i], b.data()[i], what + "[" + std::to_string(i) + "]");
  }
}

template <typename T>
void ExpectSameOptional(const std::optional<T>& a, const std::optional<T>& b,
                        const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) ExpectSameNumbers(*a, *b, what);
}

void ExpectSameCamera(const CameraModel& a, const CameraModel& b, const std::string& what) {
  ExpectSameNumbers(a.P, b.P, what + ".P");
  ExpectSameOptional(a.K, b.K, what + ".K");
  ExpectSameOptional(a.dist, b.dist, what + ".dist");
  ExpectSameOptional(a.R, b.R, what + ".R");
  ExpectSameOptional(a.t, b.t, what + ".t");
}

void ExpectSameImage(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what;
}

void ExpectSameImages(const StereoImages& a, const StereoImages& b, const std::string& what) {
  EXPECT_EQ(a.left_file, b.left_file) << what;
  EXPECT_EQ(a.right_file, b.right_file) << what;
  ExpectSameImage(a.left, b.left, what + ".left");
  ExpectSameImage(a.right, b.right, what + ".right");
}

void ExpectSameTruth(const SceneTruth& a, const SceneTruth& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_EQ(a.objects[i].class_name, b.objects[i].class_name);
    ExpectSameNumbers(a.objects[i].center, b.objects[i].center, "center");
    ExpectSameBits(a.objects[i].yaw, b.objects[i].yaw, "yaw");
    ExpectSameNumbers(a.objects[i].size, b.objects[i].size, "size");
  }
  ASSERT_EQ(a.laser.size(), b.laser.size());
  for (std::size_t i = 0; i < a.laser.size(); ++i) {
    ExpectSameBits(a.laser[i].t, b.laser[i].t, "laser t");
    ExpectSameOptional(a.laser[i].point, b.laser[i].point, "laser point");
    ExpectSameOptional(a.laser[i].left, b.laser[i].left, "laser left");
    ExpectSameOptional(a.laser[i].right, b.laser[i].right, "laser right");
    EXPECT_EQ(a.laser[i].object, b.laser[i].object);
  }
  for (const auto& [sa, sb] : {std::pair(&a.segments_left, &b.segments_left),
                               std::pair(&a.segments_right, &b.segments_right)}) {
    ASSERT_EQ(sa->size(), sb->size());
    for (std::size_t i = 0; i < sa->size(); ++i) {
      EXPECT_EQ((*sa)[i].id, (*sb)[i].id);
      EXPECT_EQ((*sa)[i].stripe, (*sb)[i].stripe);
      EXPECT_EQ((*sa)[i].object, (*sb)[i].object);
      EXPECT_EQ((*sa)[i].y_first, (*sb)[i].y_first);
      ExpectSameNumbers((*sa)[i].x, (*sb)[i].x, "segment x");
    }
  }
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_EQ(a.pairs[i].left, b.pairs[i].left);
    EXPECT_EQ(a.pairs[i].right, b.pairs[i].right);
  }
}

// Staging folders and temporary files are hidden siblings ".NAME.tmp-XXXXXX".
bool HasHiddenSibling(const fs::path& parent) {
  for (const auto& entry : fs::directory_iterator(parent)) {
    if (entry.path().filename().string().front() == '.') return true;
  }
  return false;
}

// ---------------------------------------------------------------------------------------------
// Round trips.

// A scene written with WriteScene reads back field for field, bit for bit, pixels included, with
// the standard names filled in where the names were empty; truth.json likewise.
TEST(SceneWriter, RoundTripPreservesEveryField) {
  const TempFolder temp;
  const Scene scene = MakeScene();
  const SceneTruth truth = MakeTruth();
  const fs::path folder = temp / "scene_0001";
  const Expected<void> written = WriteScene(folder, scene, &truth);
  ASSERT_TRUE(written.has_value()) << written.error().message;

  const Expected<Scene> read = ReadScene(folder);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_EQ(read->width, kWidth);
  EXPECT_EQ(read->height, kHeight);
  ExpectSameCamera(read->left, scene.left, "left");
  ExpectSameCamera(read->right, scene.right, "right");
  ExpectSameBits(read->table_z, scene.table_z, "table_z");
  StereoImages stripes = scene.stripes;
  stripes.left_file = "stripes_left.png";
  stripes.right_file = "stripes_right.png";
  ExpectSameImages(read->stripes, stripes, "stripes");
  ASSERT_TRUE(read->ambient.has_value());
  ExpectSameImages(*read->ambient, *scene.ambient, "ambient");
  ASSERT_EQ(read->laser.size(), scene.laser.size());
  for (std::size_t i = 0; i < scene.laser.size(); ++i) {
    const std::string n = std::to_string(i);
    ExpectSameBits(read->laser[i].t, scene.laser[i].t, "laser t");
    StereoImages off = scene.laser[i].pointer_off, on = scene.laser[i].pointer_on;
    off.left_file = "laser_off_l" + n + ".png";
    off.right_file = "laser_off_r" + n + ".png";
    on.left_file = "laser_on_l" + n + ".png";
    on.right_file = "laser_on_r" + n + ".png";
    ExpectSameImages(read->laser[i].pointer_off, off, "pointer_off " + n);
    ExpectSameImages(read->laser[i].pointer_on, on, "pointer_on " + n);
  }

  const Expected<SceneTruth> read_truth = ReadTruth(folder / "truth.json");
  ASSERT_TRUE(read_truth.has_value()) << read_truth.error().message;
  ExpectSameTruth(*read_truth, truth);
  EXPECT_FALSE(HasHiddenSibling(temp.path())) << temp.Listing();
}

// SceneYaml text read back and written again is the same text, and reads as the same scene.
TEST(SceneYaml, TextIsIdempotent) {
  const std::string text = SceneYaml(MakeScene());
  const Expected<Scene> parsed = ParseSceneYaml(text, "scene.yaml");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message << "\n" << text;
  EXPECT_EQ(SceneYaml(*parsed), text);
  ExpectSameCamera(parsed->left, MakeScene().left, "left");
}

// DATASET.md's example, as a person would type it (0.40, flow maps over two lines), parses and
// then settles: its SceneYaml text reads back to the same text.
TEST(SceneYaml, HandWrittenDatasetExampleParsesAndSettles) {
  const std::string text = R"(format: stripe-scene/1
image_size: [640, 486]            # width, height in pixels
cameras:
  left:  { P: [800, 0, 320, 0, 0, 800, 243, 0, 0, 0, 1, 0] }
  right: { P: [800, 0, 320, -48, 0, 800, 243, 0, 0, 0, 1, 0], dist: [0, 0, 0, 0, 0] }
table: { z: 0.0 }
images:
  stripes: { left: stripes_left.png, right: stripes_right.png }   # projector on
laser:
  - { t: 0.40, pointer_off: { left: laser_off_l0.png, right: laser_off_r0.png },
               pointer_on:  { left: laser_on_l0.png,  right: laser_on_r0.png } }
)";
  const Expected<Scene> parsed = ParseSceneYaml(text, "scene.yaml");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->width, 640);
  EXPECT_EQ(parsed->height, 486);
  EXPECT_EQ(parsed->right.P(0, 3), -48.0);
  EXPECT_TRUE(parsed->right.dist.has_value());
  EXPECT_FALSE(parsed->left.K.has_value());
  EXPECT_FALSE(parsed->ambient.has_value());
  ASSERT_EQ(parsed->laser.size(), 1u);
  EXPECT_EQ(parsed->laser[0].t, 0.40);
  EXPECT_EQ(parsed->laser[0].pointer_on.right_file, "laser_on_r0.png");
  const std::string written = SceneYaml(*parsed);
  const Expected<Scene> again = ParseSceneYaml(written, "scene.yaml");
  ASSERT_TRUE(again.has_value()) << again.error().message << "\n" << written;
  EXPECT_EQ(SceneYaml(*again), written);
}

// Doubles that decimal text tends to lose (thirds, -0, the smallest subnormal, the largest
// double, huge and tiny exponents) come back with the same bits.
TEST(SceneYaml, NumbersRoundTripBitExactly) {
  const std::vector<double> awkward = {
      0.1,  1.0 / 3.0,          -0.0,      4.9406564584124654e-324, DBL_MAX,          1e20,
      1e-7, 123456789.12345679, -2.5e-300, 3.141592653589793,       2.0 / 3.0 * 1e10, DBL_MIN};
  for (double value : awkward) {
    SCOPED_TRACE(value);
    Scene scene = MakeScene();
    scene.table_z = value;
    scene.laser[0].t = -value;
    (*scene.left.dist)[2] = value;
    (*scene.left.t)(1) = value;
    const Expected<Scene> parsed = ParseSceneYaml(SceneYaml(scene), "scene.yaml");
    ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
    ExpectSameBits(parsed->table_z, value, "table_z");
    ExpectSameBits(parsed->laser[0].t, -value, "laser t");
    ExpectSameBits((*parsed->left.dist)[2], value, "dist");
    ExpectSameBits((*parsed->left.t)(1), value, "t");
  }
}

// A float is always written with a '.', so that YAML 1.1 readers (PyYAML) read a float, and the
// file reads like DATASET.md.
TEST(SceneYaml, LayoutFollowsDatasetMd) {
  const std::string text = SceneYaml(MakeScene());
  EXPECT_TRUE(
      Contains(text, "format: stripe-scene/1\nimage_size: [64, 48]\ncameras:\n  left:  { P: ["));
  EXPECT_TRUE(Contains(text, "\n  right: { P: ["));
  EXPECT_TRUE(Contains(text, "\n           K: ["));
  EXPECT_TRUE(Contains(text, "table: { z: -0.0125 }\n"));
  EXPECT_TRUE(Contains(text, "stripes: { left: stripes_left.png, right: stripes_right.png }"));
  EXPECT_TRUE(Contains(text, "ambient: { left: ambient/left.png, right: ambient_r.png }"));
  EXPECT_TRUE(Contains(text,
                       "  - { t: 0.4, pointer_off: { left: laser_off_l0.png, right: "
                       "laser_off_r0.png },\n              pointer_on:  { left: "
                       "laser_on_l0.png, right: laser_on_r0.png } }\n"));
  EXPECT_TRUE(Contains(text, "pointer_on:  { left: laser_on_l1.png, right: laser_on_r1.png }"));
}

// File names that YAML would read as something else (booleans, null, numbers, text with quotes,
// spaces, colons, tabs) are quoted and come back unchanged.
TEST(SceneYaml, FileNamesThatYamlWouldMisreadRoundTrip) {
  const std::vector<std::string> names = {
      "on",        "NULL",       "0x1f",      "1.5", "a b: c.png", "q\"uote\\.png", "tab\there.png",
      "#hash.png", "- dash.png", "ümlaut.png"};
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    Scene scene = MakeScene();
    scene.stripes.left_file = name;
    const std::string text = SceneYaml(scene);
    const Expected<Scene> parsed = ParseSceneYaml(text, "scene.yaml");
    ASSERT_TRUE(parsed.has_value()) << parsed.error().message << "\n" << text;
    EXPECT_EQ(parsed->stripes.left_file, name);
  }
}

// Keys a later version adds are ignored, not refused: the format only grows.
TEST(SceneYaml, UnknownKeysAreAllowed) {
  std::string text = SceneYaml(MakeScene());
  text.replace(text.find("cameras:\n  left:  { P:"), 22,
               "generator: { name: synth, seed: 7 }\ncameras:\n  left:  { serial: 12, P:");
  text += "projector: { stripes: 64 }\n";
  const Expected<Scene> parsed = ParseSceneYaml(text, "scene.yaml");
  EXPECT_TRUE(parsed.has_value()) << parsed.error().message << "\n" << text;
}

// ---------------------------------------------------------------------------------------------
// Refusals of scene.yaml text.

constexpr const char* kGoodYaml = R"(format: stripe-scene/1
image_size: [64, 48]
cameras:
  left:  { P: [80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0] }
  right: { P: [80, 0, 32, -4.8, 0, 80, 24, 0, 0, 0, 1, 0] }
table: { z: 0.0 }
images:
  stripes: { left: stripes_left.png, right: stripes_right.png }
  ambient: { left: ambient_left.png, right: ambient_right.png }
laser:
  - { t: 0.40, pointer_off: { left: laser_off_l0.png, right: laser_off_r0.png },
               pointer_on:  { left: laser_on_l0.png,  right: laser_on_r0.png } }
  - { t: 0.90, pointer_off: { left: laser_off_l1.png, right: laser_off_r1.png },
               pointer_on:  { left: laser_on_l1.png,  right: laser_on_r1.png } }
)";

constexpr const char* kSource = "datasets/scene_0007/scene.yaml";

struct BadYaml {
  std::string from;      // text in kGoodYaml ...
  std::string to;        // ... replaced by this
  std::string expected;  // in the message, besides the file name
};

// Each mistake gives one line naming the file and the key (or line and column for syntax).
TEST(SceneReader, RefusesBadSceneYamlNamingFileAndKey) {
  const std::string left_p = "left:  { P: [80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]";
  const std::vector<BadYaml> cases = {
      {"format: stripe-scene/1\n", "", "key 'format' is missing"},
      {"stripe-scene/1", "stripe-scene/2", "format must be exactly 'stripe-scene/1'"},
      {"stripe-scene/1", "[stripe-scene/1]", "format"},
      {"image_size: [64, 48]\n", "", "key 'image_size' is missing"},
      {"[64, 48]", "[64]", "image_size must be two positive integers"},
      {"[64, 48]", "[64, -48]", "image_size must be two positive integers"},
      {"[64, 48]", "[64.5, 48]", "image_size"},
      {"[64, 48]", "{ w: 64, h: 48 }", "image_size"},
      {"cameras:", "kameras:", "key 'cameras' is missing"},
      {"left:  { P:", "left:  { Q:", "key 'cameras.left.P' is missing"},
      {"  right: {", "  rite: {", "key 'cameras.right' is missing"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1]",
       "cameras.left.P must be exactly 12 finite numbers"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[80, 0, 32, 0, 0, 80, .nan, 0, 0, 0, 1, 0]",
       "cameras.left.P[6]"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1e999, 0]",
       "cameras.left.P must be exactly 12 finite numbers"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, one, 0]",
       "cameras.left.P[10]"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "\"80 0 32 0 0 80 24 0 0 0 1 0\"",
       "cameras.left.P must be exactly 12"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]",
       "cameras.left.P is rank-deficient"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[80, 0, 32, 0, 160, 0, 64, 0, 0, 0, 1, 0]",
       "cameras.left.P is rank-deficient"},
      {"[80, 0, 32, 0, 0, 80, 24, 0, 0, 0, 1, 0]", "[1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1]",
       "cameras.left.P has a singular left 3x3 block"},
      {left_p, left_p + ", K: [80, 0, 32, 0, 80, 24, 0, 0]",
       "cameras.left.K must be exactly 9 finite numbers"},
      {left_p, left_p + ", dist: [0, 0, 0, 0]",
       "cameras.left.dist must be exactly 5 finite numbers"},
      {left_p, left_p + ", R: [1, 0, 0, 0, 1, 0, 0, 0, .inf]", "cameras.left.R[8]"},
      {left_p, left_p + ", t: [0, 0]", "cameras.left.t must be exactly 3"},
      {"table: { z: 0.0 }\n", "", "key 'table' is missing"},
      {"table: { z: 0.0 }", "table: { height: 0.0 }", "key 'table.z' is missing"},
      {"table: { z: 0.0 }", "table: { z: low }", "table.z must be a finite number (found 'low')"},
      {"table: { z: 0.0 }", "table: 0.0", "table must be a map"},
      {"images:", "imagery:", "key 'images' is missing"},
      {"  stripes:", "  strips:", "key 'images.stripes' is missing"},
      {"stripes: { left: stripes_left.png, ", "stripes: { ",
       "key 'images.stripes.left' is missing"},
      {"right: ambient_right.png", "right: ", "key 'images.ambient.right' is missing"},
      {"left: stripes_left.png", "left: [a.png]", "images.stripes.left must be a file name"},
      {"left: stripes_left.png", "left: \"\"", "images.stripes.left is empty"},
      {"stripes_left.png", "/etc/passwd", "images.stripes.left is an absolute path"},
      {"stripes_left.png", "../other/stripes_left.png", "images.stripes.left escapes the scene"},
      {"stripes_left.png", "sub/../../stripes_left.png", "images.stripes.left escapes the scene"},
      {"stripes_left.png", "sub/", "images.stripes.left names a folder"},
      {"laser_on_l1.png", "/tmp/x.png", "laser[1].pointer_on.left is an absolute path"},
      {"laser:\n", "laser: 3\nignored:\n", "laser must be a list of frames"},
      {"  - { t: 0.40, ", "  - { ", "key 'laser[0].t' is missing"},
      {"t: 0.90", "t: soon", "laser[1].t must be a finite number"},
      {"t: 0.90", "t: .inf", "laser[1].t must be a finite number"},
      {"pointer_off: { left: laser_off_l0", "off: { left: laser_off_l0",
       "laser[0] has the key 'off': the keys are pointer_off / pointer_on"},
      {"pointer_on:  { left: laser_on_l1", "on:  { left: laser_on_l1",
       "laser[1] has the key 'on': the keys are pointer_off / pointer_on"},
      {"pointer_on:  { left: laser_on_l0.png,  right: laser_on_r0.png }",
       "pointer_on:  { left: laser_on_l0.png }", "key 'laser[0].pointer_on.right' is missing"},
      {"[64, 48]", "[64, 48", "YAML syntax error at line "},
      {"images:\n", "images:\n\t", "YAML syntax error at line "},
  };
  for (const BadYaml& c : cases) {
    std::string text = kGoodYaml;
    const std::size_t at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    SCOPED_TRACE(text);
    const Expected<Scene> parsed = ParseSceneYaml(text, kSource);
    ASSERT_FALSE(parsed.has_value()) << c.expected;
    const std::string& message = parsed.error().message;
    EXPECT_EQ(message.rfind(std::string(kSource) + ": ", 0), 0u) << message;
    EXPECT_TRUE(Contains(message, c.expected));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// The good text itself parses (so the refusals above are caused by the edits alone).
TEST(SceneReader, AcceptsTheUneditedText) {
  const Expected<Scene> parsed = ParseSceneYaml(kGoodYaml, kSource);
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->laser.size(), 2u);
}

// Text that is not a scene at all: empty, a scalar, a list.
TEST(SceneReader, RefusesTextThatIsNotAScene) {
  for (const char* text : {"", "# only a comment\n", "just words", "- 1\n- 2\n"}) {
    SCOPED_TRACE(text);
    const Expected<Scene> parsed = ParseSceneYaml(text, kSource);
    ASSERT_FALSE(parsed.has_value());
    EXPECT_TRUE(Contains(parsed.error().message, std::string(kSource) + ": "));
    EXPECT_TRUE(Contains(parsed.error().message, "stripe-scene/1"));
  }
}

// ---------------------------------------------------------------------------------------------
// Refusals of scene folders.

// A scene written to FOLDER, for tests that then damage it.
void WriteGoodScene(const fs::path& folder) {
  const Expected<void> written = WriteScene(folder, MakeScene(), nullptr);
  ASSERT_TRUE(written.has_value()) << written.error().message;
}

// No folder, or a folder without scene.yaml: the message names the path.
TEST(SceneReader, RefusesAMissingFolderOrSceneYaml) {
  const TempFolder temp;
  const Expected<Scene> no_folder = ReadScene(temp / "nowhere");
  ASSERT_FALSE(no_folder.has_value());
  EXPECT_TRUE(Contains(no_folder.error().message, "nowhere: no such scene folder"));
  fs::create_directories(temp / "empty");
  const Expected<Scene> no_yaml = ReadScene(temp / "empty");
  ASSERT_FALSE(no_yaml.has_value());
  EXPECT_TRUE(Contains(no_yaml.error().message, "empty/scene.yaml: no such file"));
}

// A damaged image is refused naming the image file, the key that names it, and what is wrong.
TEST(SceneReader, RefusesMissingCorruptWrongSizeAnd16BitImages) {
  const TempFolder temp;
  const fs::path folder = temp / "scene";
  struct Case {
    const char* file;
    const char* key;
    std::function<void(const fs::path&)> damage;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"stripes_right.png", "images.stripes.right", [](const fs::path& f) { fs::remove(f); },
       "image file does not exist"},
      {"laser_on_l1.png", "laser[1].pointer_on.left",
       [](const fs::path& f) { std::ofstream(f) << "not a png"; }, "is not a PNG file"},
      {"laser_on_r1.png", "laser[1].pointer_on.right",
       [](const fs::path& f) { fs::resize_file(f, fs::file_size(f) / 2); }, "is a truncated PNG"},
      {"stripes_right.png", "images.stripes.right",
       [](const fs::path& f) {
         std::fstream png(f, std::ios::in | std::ios::out | std::ios::binary);
         png.seekp(40);  // inside IHDR or the first data chunk: its CRC no longer matches
         png.put('\x5a');
       },
       "is a corrupt PNG (CRC mismatch"},
      {"ambient/left.png", "images.ambient.left",
       [](const fs::path& f) { cv::imwrite(f.string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar(1))); },
       "is 32x24 pixels but image_size is 64x48"},
      {"laser_off_r0.png", "laser[0].pointer_off.right",
       [](const fs::path& f) {
         cv::imwrite(f.string(), cv::Mat(kHeight, kWidth, CV_16UC1, cv::Scalar(1000)));
       },
       "is 16-bit; images must be 8-bit"},
      {"stripes_left.png", "images.stripes.left",
       [](const fs::path& f) {
         fs::remove(f);
         fs::create_directories(f);
       },
       "is not a regular file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    WriteGoodScene(temp / "fresh");
    fs::remove_all(folder);
    fs::rename(temp / "fresh", folder);
    c.damage(folder / c.file);
    const Expected<Scene> read = ReadScene(folder);
    ASSERT_FALSE(read.has_value());
    const std::string& message = read.error().message;
    EXPECT_TRUE(Contains(message, (folder / c.file).string() + ": "));
    EXPECT_TRUE(Contains(message, c.key));
    EXPECT_TRUE(Contains(message, c.expected));
  }
}

// A 4-channel PNG is read as its BGR channels; a grey one stays grey.
TEST(SceneReader, ConvertsBgraToBgr) {
  const TempFolder temp;
  const fs::path folder = temp / "scene";
  WriteGoodScene(folder);
  const cv::Mat bgr = RandomImage(CV_8UC3, 99);
  cv::Mat bgra;
  cv::cvtColor(bgr, bgra, cv::COLOR_BGR2BGRA);
  bgra.forEach<cv::Vec4b>([](cv::Vec4b& pixel, const int*) { pixel[3] = 17; });
  ASSERT_TRUE(cv::imwrite((folder / "laser_on_l0.png").string(), bgra));
  const Expected<Scene> read = ReadScene(folder);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  ExpectSameImage(read->laser[0].pointer_on.left, bgr, "laser_on_l0");
  EXPECT_EQ(read->stripes.left.type(), CV_8UC1);
}

// load_images = false: files must exist, but no pixels are read (a corrupt file passes).
TEST(SceneReader, LoadImagesFalseChecksFilesButReadsNoPixels) {
  const TempFolder temp;
  const fs::path folder = temp / "scene";
  WriteGoodScene(folder);
  std::ofstream(folder / "stripes_left.png") << "not a png";
  ReadSceneOptions options;
  options.load_images = false;
  const Expected<Scene> read = ReadScene(folder, options);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_TRUE(read->stripes.left.empty());
  EXPECT_TRUE(read->laser[1].pointer_on.right.empty());
  EXPECT_EQ(read->laser[1].pointer_on.right_file, "laser_on_r1.png");
  fs::remove(folder / "laser_off_l1.png");
  const Expected<Scene> missing = ReadScene(folder, options);
  ASSERT_FALSE(missing.has_value());
  EXPECT_TRUE(Contains(missing.error().message, "laser_off_l1.png"));
  EXPECT_TRUE(Contains(missing.error().message, "laser[1].pointer_off.left"));
}

// ---------------------------------------------------------------------------------------------
// Writer refusals.

// An existing non-empty folder is refused and left exactly as it was; overwrite replaces it.
TEST(SceneWriter, RefusesAnExistingFolderAndLeavesItUntouched) {
  const TempFolder temp;
  const fs::path folder = temp / "scene";
  fs::create_directories(folder);
  std::ofstream(folder / "notes.txt") << "keep me";
  const Expected<void> refused = WriteScene(folder, MakeScene(), nullptr);
  ASSERT_FALSE(refused.has_value());
  EXPECT_TRUE(Contains(refused.error().message, folder.string() + ": already exists"));
  EXPECT_EQ(TempFolder::Listing(folder), "notes.txt");
  EXPECT_EQ(temp.Listing(), "scene");

  WriteSceneOptions overwrite;
  overwrite.overwrite = true;
  const Expected<void> replaced = WriteScene(folder, MakeScene(), nullptr, overwrite);
  ASSERT_TRUE(replaced.has_value()) << replaced.error().message;
  EXPECT_FALSE(fs::exists(folder / "notes.txt"));
  EXPECT_TRUE(ReadScene(folder).has_value());
  EXPECT_EQ(temp.Listing(), "scene");
}

// A scene that cannot be written whole is refused before anything is created: no destination
// folder, no staging folder. The message names the file and the key.
TEST(SceneWriter, FailedWriteLeavesNothingBehind) {
  struct Case {
    const char* why;
    std::function<void(Scene&, SceneTruth&)> spoil;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {"empty image", [](Scene& s, SceneTruth&) { s.laser[1].pointer_on.right.release(); },
       "laser_on_r1.png: has no pixels"},
      {"wrong size", [](Scene& s, SceneTruth&) { s.stripes.left = cv::Mat(10, 10, CV_8UC1); },
       "stripes_left.png: is 10x10 pixels but image_size is 64x48 (images.stripes.left"},
      {"16-bit",
       [](Scene& s, SceneTruth&) { s.stripes.right = cv::Mat(kHeight, kWidth, CV_16UC1); },
       "stripes_right.png: must be 8-bit"},
      {"same file twice", [](Scene& s, SceneTruth&) { s.ambient->right_file = "ambient/left.png"; },
       "is also the file of images.ambient.left"},
      {"image over scene.yaml", [](Scene& s, SceneTruth&) { s.stripes.left_file = "scene.yaml"; },
       "is also the file of scene.yaml"},
      {"escaping name", [](Scene& s, SceneTruth&) { s.stripes.left_file = "../x.png"; },
       "images.stripes.left escapes the scene folder"},
      {"rank-deficient P", [](Scene& s, SceneTruth&) { s.right.P.setZero(); },
       "scene.yaml: cameras.right.P is rank-deficient"},
      {"bad image size", [](Scene& s, SceneTruth&) { s.width = 0; }, "image_size"},
      {"bad truth",
       [](Scene&, SceneTruth& t) {
         t.pairs.push_back({3, 99});
       },
       "truth.json: pairs[3].right names segment 99"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.why);
    const TempFolder temp;
    Scene scene = MakeScene();
    SceneTruth truth = MakeTruth();
    c.spoil(scene, truth);
    const Expected<void> written = WriteScene(temp / "scene", scene, &truth);
    ASSERT_FALSE(written.has_value());
    EXPECT_TRUE(Contains(written.error().message, (temp / "scene").string()));
    EXPECT_TRUE(Contains(written.error().message, c.expected));
    EXPECT_EQ(temp.Listing(), "");
  }
}

// ---------------------------------------------------------------------------------------------
// truth.json.

// TruthJson text parses back to the same truth, bit for bit, and the text itself is stable.
TEST(SceneTruth, JsonRoundTripsBitExactly) {
  const SceneTruth truth = MakeTruth();
  const std::string text = TruthJson(truth);
  const Expected<SceneTruth> parsed = ParseTruthJson(text, "truth.json");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message << "\n" << text;
  ExpectSameTruth(*parsed, truth);
  EXPECT_EQ(TruthJson(*parsed), text);
  EXPECT_TRUE(Contains(text, R"({"id":1,"class":"box","center":[0.52,0.08,0.03],"yaw":0.31,)"));
  EXPECT_TRUE(Contains(text, R"("point":null,"left":null,"right":null,"object":-1})"));
}

// DATASET.md's example, with the segments its pair names, parses; "{}" reads as empty lists.
TEST(SceneTruth, DatasetExampleParses) {
  const std::string text =
      R"({ "objects": [ { "id": 1, "class": "box", "center": [0.52, 0.08, 0.03],
                 "yaw": 0.31, "size": [0.20, 0.13, 0.06] } ],
  "laser":   [ { "t": 0.40, "point": [0.50, 0.05, 0.06],
                 "left": [312.4, 240.1], "right": [288.0, 240.1], "object": 1 } ],
  "segments": { "left": [ { "id": 3, "stripe": 12, "object": 1, "y_first": 120, "x": [1.5] } ],
                "right": [ { "id": 5, "stripe": 12, "object": 1, "y_first": 121, "x": [] } ] },
  "pairs":   [ { "left": 3, "right": 5 } ] })";
  const Expected<SceneTruth> parsed = ParseTruthJson(text, "truth.json");
  ASSERT_TRUE(parsed.has_value()) << parsed.error().message;
  EXPECT_EQ(parsed->objects[0].class_name, "box");
  EXPECT_EQ(parsed->laser[0].object, 1);
  EXPECT_EQ(parsed->pairs[0].right, 5);
  const Expected<SceneTruth> empty = ParseTruthJson("{}", "truth.json");
  ASSERT_TRUE(empty.has_value()) << empty.error().message;
  EXPECT_TRUE(empty->objects.empty());
}

// Each inconsistency gives one line naming the file and the JSON path of the bad value.
TEST(SceneTruth, RefusesBadTruthNamingFileAndPath) {
  using Json = nlohmann::json;
  const Json good = Json::parse(TruthJson(MakeTruth()));
  struct Case {
    std::function<void(Json&)> spoil;
    const char* expected;
  };
  const std::vector<Case> cases = {
      {[](Json& j) { j["segments"]["left"][4]["x"][2] = nullptr; },
       "segments.left[4].x[2] is not a finite number"},
      {[](Json& j) { j["segments"]["right"][0]["id"] = 3; },
       "segments.right[0].id 3 is also used by segments.left[0]"},
      {[](Json& j) { j["segments"]["left"][1]["id"] = 3; },
       "segments.left[1].id 3 is also used by segments.left[0]"},
      {[](Json& j) { j["pairs"][0]["left"] = 10; },
       "pairs[0].left names segment 10, which is not in segments.left"},
      {[](Json& j) { j["pairs"][2]["right"] = 42; },
       "pairs[2].right names segment 42, which is not in segments.right"},
      {[](Json& j) { j["objects"][1]["id"] = 1; }, "objects[1].id 1 is also used by objects[0]"},
      {[](Json& j) { j["objects"][0]["id"] = 0; }, "objects[0].id must be >= 1"},
      {[](Json& j) { j["objects"][0]["id"] = 1.5; }, "objects[0].id is not an integer"},
      {[](Json& j) { j["objects"][0]["id"] = 1e12; }, "objects[0].id is not an integer"},
      {[](Json& j) { j["objects"][1]["size"][1] = -0.01; }, "objects[1].size[1] is negative"},
      {[](Json& j) {
         j["objects"][0]["center"] = {1, 2};
       },
       "objects[0].center must be a list of 3"},
      {[](Json& j) { j["objects"][0]["center"][0] = "x"; },
       "objects[0].center[0] is not a finite number"},
      {[](Json& j) { j["objects"][0].erase("class"); }, "objects[0].class is missing"},
      {[](Json& j) { j["objects"][0]["class"] = 7; }, "objects[0].class must be a string"},
      {[](Json& j) {
         j["objects"] = {{"id", 1}};
       },
       "objects must be a list"},
      {[](Json& j) { j["objects"][0] = 5; }, "objects[0] must be an object"},
      {[](Json& j) {
         j["laser"][0]["left"] = {1, 2, 3};
       },
       "laser[0].left must be a list of 2"},
      {[](Json& j) { j["laser"][1].erase("t"); }, "laser[1].t is missing"},
      {[](Json& j) { j["laser"][0]["object"] = -2; }, "laser[0].object must be -1"},
      {[](Json& j) { j["segments"]["right"][2]["y_first"] = -1; },
       "segments.right[2].y_first is negative"},
      {[](Json& j) { j["segments"]["right"][2]["x"] = 1.0; }, "segments.right[2].x must be a list"},
      {[](Json& j) { j["segments"] = Json::array(); }, "segments must be an object"},
      {[](Json& j) { j = Json::array(); }, "the top level must be an object"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Json spoiled = good;
    cases[i].spoil(spoiled);
    SCOPED_TRACE(cases[i].expected);
    const Expected<SceneTruth> parsed = ParseTruthJson(spoiled.dump(), "scene_0007/truth.json");
    ASSERT_FALSE(parsed.has_value());
    const std::string& message = parsed.error().message;
    EXPECT_TRUE(Contains(message, "scene_0007/truth.json: " + std::string(cases[i].expected)));
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// A number too large for a double (1e999) and a syntax error are refused, without the library's
// bracketed exception id.
TEST(SceneTruth, RefusesOverflowAndSyntaxErrors) {
  const Expected<SceneTruth> overflow = ParseTruthJson(
      R"({"objects": [{"id": 1, "class": "box", "center": [1e999, 0, 0], "yaw": 0,
          "size": [0, 0, 0]}]})",
      "truth.json");
  ASSERT_FALSE(overflow.has_value());
  EXPECT_TRUE(
      Contains(overflow.error().message, "truth.json: invalid JSON: number overflow parsing"));
  const Expected<SceneTruth> syntax = ParseTruthJson("{\"objects\": [}", "truth.json");
  ASSERT_FALSE(syntax.has_value());
  EXPECT_TRUE(
      Contains(syntax.error().message, "truth.json: JSON syntax error: parse error at line 1"));
  EXPECT_EQ(syntax.error().message.find("[json.exception"), std::string::npos);
}

// WriteTruth refuses an inconsistent truth and creates no file; ReadTruth names a missing file.
TEST(SceneTruth, WriteRefusesInvalidTruthAndReadNamesMissingFile) {
  const TempFolder temp;
  SceneTruth truth = MakeTruth();
  truth.segments_left[2].x[0] = std::numeric_limits<double>::infinity();
  const Expected<void> written = WriteTruth(temp / "truth.json", truth);
  ASSERT_FALSE(written.has_value());
  EXPECT_TRUE(
      Contains(written.error().message, "truth.json: segments.left[2].x[0] is not a finite"));
  EXPECT_EQ(temp.Listing(), "");
  const Expected<SceneTruth> read = ReadTruth(temp / "truth.json");
  ASSERT_FALSE(read.has_value());
  EXPECT_TRUE(Contains(read.error().message, "truth.json: no such file"));
}

}  // namespace
}  // namespace stereo
