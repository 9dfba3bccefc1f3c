// Scene folders (ReadScene, WriteScene): what is written reads back bit for bit, pixels
// included; damaged folders are refused naming the file and key; a failed write leaves nothing.
#include "scene_fixtures.hpp"

namespace stereo {
namespace {

using namespace fixtures;  // NOLINT: the suites share one set of fixtures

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

}  // namespace
}  // namespace stereo
