// scene.yaml text (ParseSceneYaml, SceneYaml): stable text that reads back bit for bit, and every
// malformed text refused with its file name and key.
#include "scene_fixtures.hpp"

namespace stereo {
namespace {

using namespace fixtures;  // NOLINT: the suites share one set of fixtures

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

}  // namespace
}  // namespace stereo
