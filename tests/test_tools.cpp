// End-to-end runs of stripe-synth and scene-view as a user runs them: exit codes, one-line
// messages that name the bad value or file, and nothing half-written left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "stereo/file_io.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "temp_folder.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;
using stereo::testing::Contains;
using stereo::testing::RunTool;
using stereo::testing::TempFolder;
using stereo::testing::ToolRun;

namespace {

ToolRun Synth(const std::string& args, const fs::path& scratch) {
  return RunTool(STRIPE_SYNTH, args, scratch);
}
ToolRun View(const std::string& args, const fs::path& scratch) {
  return RunTool(SCENE_VIEW, args, scratch);
}
ToolRun Match(const std::string& args, const fs::path& scratch) {
  return RunTool(STRIPE_MATCH, args, scratch);
}

ToolRun Eval(const std::string& args, const fs::path& scratch) {
  return RunTool(STRIPE_EVAL, args, scratch);
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

TEST(StripeSynth, RendersAPresetThatTheReaderAccepts) {
  // One scene at --out: scene.yaml, every image and truth.json, readable by libstereo.
  TempFolder tmp;
  const fs::path scene = tmp / "ptt";
  const ToolRun run =
      Synth("--out '" + scene.string() + "' --preset put-that-there --supersample 1", tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto read = stereo::ReadScene(scene);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_EQ(read->laser.size(), 4u);
  EXPECT_TRUE(read->ambient.has_value());
  const auto truth = stereo::ReadTruth(scene / "truth.json");
  ASSERT_TRUE(truth.has_value()) << truth.error().message;
  ASSERT_EQ(truth->objects.size(), 2u);
  EXPECT_EQ(truth->objects[0].class_name, "book");
  EXPECT_EQ(truth->objects[1].class_name, "box");
  EXPECT_GT(truth->pairs.size(), 30u);
}

TEST(StripeSynth, RendersADatasetOneFolderPerSeed) {
  // --count K: K scene folders named by seed, and synth.json with the command that made them.
  TempFolder tmp;
  const fs::path dataset = tmp / "set";
  const ToolRun run = Synth(
      "--out '" + dataset.string() + "' --seed 10 --count 3 --jobs 2 --supersample 1 --objects 2",
      tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(TempFolder::Listing(dataset), "seed-000010 seed-000011 seed-000012 synth.json");
  for (const char* name : {"seed-000010", "seed-000011", "seed-000012"}) {
    const auto read = stereo::ReadScene(dataset / name, {.load_images = false});
    EXPECT_TRUE(read.has_value()) << read.error().message;
    const auto truth = stereo::ReadTruth(dataset / name / "truth.json");
    ASSERT_TRUE(truth.has_value()) << truth.error().message;
    EXPECT_EQ(truth->objects.size(), 2u);
  }
  EXPECT_TRUE(Contains(*stereo::ReadTextFile(dataset / "synth.json"), "\"first_seed\": 10"));
}

TEST(StripeSynth, SameSeedWritesTheSameFiles) {
  // Two runs with one seed give byte-identical images and truth.
  TempFolder tmp;
  for (const char* name : {"a", "b"}) {
    ASSERT_EQ(
        Synth("--out '" + (tmp / name).string() + "' --seed 77 --supersample 1", tmp.path()).code,
        0);
  }
  for (const char* file : {"stripes_left.png", "laser_on_r1.png", "truth.json", "scene.yaml"}) {
    EXPECT_EQ(*stereo::ReadTextFile(tmp / "a" / file), *stereo::ReadTextFile(tmp / "b" / file))
        << file;
  }
}

TEST(StripeSynth, BadArgumentsExitTwoWithOneLineAndWriteNothing) {
  // Each bad value: exit code 2, one line on stderr naming the option, no output folder.
  TempFolder tmp;
  const fs::path out = tmp / "never";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--noise -1", "--noise"},
      {"--preset nope", "nope"},
      {"--distortion 0.1,0.2", "--distortion"},
      {"--stripes 0", "--stripes"},
      {"--size 10x10", "--size"},
      {"--size big", "--size"},
      {"--objects 9", "--objects"},
      {"--count -2", "--count"},
      {"--supersample 0", "--supersample"},
      {"--tilt 95", "--tilt"},
      {"--frobnicate", "frobnicate"},
      {"--seed notanumber", "--seed"},
  };
  for (const auto& [args, named] : cases) {
    const ToolRun run = Synth("--out '" + out.string() + "' " + args, tmp.path());
    EXPECT_EQ(run.code, 2) << args << ": " << run.err;
    EXPECT_EQ(Lines(run.err), 1) << args << ": " << run.err;
    EXPECT_TRUE(Contains(run.err, named)) << args;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  const ToolRun missing = Synth("--seed 3", tmp.path());
  EXPECT_EQ(missing.code, 2);
  EXPECT_TRUE(Contains(missing.err, "--out"));
}

TEST(StripeSynth, RefusesAFolderInUseUnlessOverwriteIsGiven) {
  // A non-empty --out is left exactly as it was; with --overwrite it is replaced whole.
  TempFolder tmp;
  const fs::path out = tmp / "mine";
  fs::create_directories(out);
  ASSERT_TRUE(stereo::WriteFileAtomically(out / "notes.txt", "my notes").has_value());
  const ToolRun refused = Synth("--out '" + out.string() + "' --supersample 1", tmp.path());
  EXPECT_EQ(refused.code, 2);
  EXPECT_TRUE(Contains(refused.err, "--overwrite"));
  EXPECT_EQ(TempFolder::Listing(out), "notes.txt");
  EXPECT_EQ(TempFolder::Listing(tmp.path()), "mine");
  const ToolRun replaced =
      Synth("--out '" + out.string() + "' --supersample 1 --overwrite", tmp.path());
  ASSERT_EQ(replaced.code, 0) << replaced.err;
  EXPECT_FALSE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(stereo::ReadScene(out).has_value());
  EXPECT_EQ(TempFolder::Listing(tmp.path()), "mine");  // no staging folder left beside it
}

TEST(StripeSynth, MarkerRunWritesTheCsvThatDltReadsAndRefusesBadOptions) {
  // marker-run: a folder with marker_run.csv (a header, then X,Y,Z,u_left,v_left,u_right,
  // v_right per position found in both cameras), marker_run.json (the true P_left, P_right and
  // every position) and two images per position; no staging folder left beside it. Bad
  // options: exit 2, one line naming the option, nothing written.
  TempFolder tmp;
  const fs::path out = tmp / "run";
  const ToolRun run =
      Synth("marker-run --out '" + out.string() + "' --seed 2 --grid 2x2x2", tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "8 marker positions, 8 found in both cameras"));
  const auto csv = stereo::ReadTextFile(out / "marker_run.csv");
  ASSERT_TRUE(csv.has_value());
  EXPECT_TRUE(Contains(*csv, "\nX,Y,Z,u_left,v_left,u_right,v_right\n0.35,-0.15,0.05,"));
  EXPECT_EQ(Lines(*csv), 2 + 8);
  const auto json = nlohmann::json::parse(*stereo::ReadTextFile(out / "marker_run.json"));
  EXPECT_EQ(json["P_left"].size(), 12u);
  EXPECT_EQ(json["positions"].size(), 8u);
  EXPECT_EQ(json["rows"].get<int>(), 8);
  const cv::Mat image =
      cv::imread((out / json["positions"][7]["right_image"].get<std::string>()).string());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(TempFolder::Listing(tmp.path()), "run");
  const fs::path never = tmp / "never";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--grid 4x4", "--grid"},
      {"--grid 0x4x3", "grid"},
      {"--grid-min 0.3,0,0.002", "table"},
      {"--count 3", "--count"},
      {"--marker-radius 0.2", "radius"},
  };
  for (const auto& [args, named] : cases) {
    const ToolRun bad = Synth("marker-run --out '" + never.string() + "' " + args, tmp.path());
    EXPECT_EQ(bad.code, 2) << args << ": " << bad.err;
    EXPECT_EQ(Lines(bad.err), 1) << args << ": " << bad.err;
    EXPECT_TRUE(Contains(bad.err, named)) << args << ": " << bad.err;
    EXPECT_FALSE(fs::exists(never)) << args;
  }
}

class SceneViewTest : public ::testing::Test {
 protected:
  void SetUp() override {
    scene_ = tmp_ / "scene";
    ASSERT_EQ(
        Synth("--out '" + scene_.string() + "' --seed 5 --supersample 1 --laser 1", tmp_.path())
            .code,
        0);
  }
  TempFolder tmp_;
  fs::path scene_;
};

TEST_F(SceneViewTest, PrintsTheSceneAndDrawsIt) {
  // A good scene: a summary on stdout and a side-by-side picture twice the image width.
  const fs::path png = tmp_ / "view.png";
  const ToolRun run = View("'" + scene_.string() + "' --png '" + png.string() + "'", tmp_.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "640x486"));
  EXPECT_TRUE(Contains(run.out, "true pairs"));
  const cv::Mat picture = cv::imread(png.string());
  EXPECT_EQ(picture.cols, 2 * 640);
  EXPECT_EQ(picture.rows, 486);
}

TEST_F(SceneViewTest, BadScenesExitTwoNamingTheFile) {
  // Missing folder, corrupt image, wrong-size image, wrong format tag: exit 2, one line naming
  // the file, no picture written.
  const fs::path png = tmp_ / "view.png";
  auto view = [&](const fs::path& folder) {
    return View("'" + folder.string() + "' --png '" + png.string() + "'", tmp_.path());
  };
  ToolRun run = view(tmp_ / "absent");
  EXPECT_EQ(run.code, 2);
  EXPECT_TRUE(Contains(run.err, "absent"));

  const std::string good_left = *stereo::ReadTextFile(scene_ / "stripes_left.png");
  ASSERT_TRUE(stereo::WriteFileAtomically(scene_ / "stripes_left.png", good_left.substr(0, 300))
                  .has_value());
  run = view(scene_);
  EXPECT_EQ(run.code, 2);
  EXPECT_EQ(Lines(run.err), 1) << run.err;
  EXPECT_TRUE(Contains(run.err, "stripes_left.png"));

  cv::imwrite((scene_ / "stripes_left.png").string(), cv::Mat(100, 120, CV_8UC1, cv::Scalar(9)));
  run = view(scene_);
  EXPECT_EQ(run.code, 2);
  EXPECT_TRUE(Contains(run.err, "stripes_left.png"));
  EXPECT_TRUE(Contains(run.err, "120"));

  ASSERT_TRUE(stereo::WriteFileAtomically(scene_ / "stripes_left.png", good_left).has_value());
  std::string yaml = *stereo::ReadTextFile(scene_ / "scene.yaml");
  yaml.replace(yaml.find("stripe-scene/1"), 14, "stripe-scene/9");
  ASSERT_TRUE(stereo::WriteFileAtomically(scene_ / "scene.yaml", yaml).has_value());
  run = view(scene_);
  EXPECT_EQ(run.code, 2);
  EXPECT_TRUE(Contains(run.err, "scene.yaml"));
  EXPECT_TRUE(Contains(run.err, "format"));
  EXPECT_FALSE(fs::exists(png));
}

TEST_F(SceneViewTest, StripeMatchWritesTheDatasetMdJson) {
  // stripe-match on a rendered scene: exit 0, JSON with segments.left/right and pairs (left,
  // right, penalty) naming segment ids, PLY and PCD files (PCL's) holding as many points as
  // the JSON counts, a score against truth.
  const fs::path json = tmp_ / "match.json", ply = tmp_ / "points.ply", pcd = tmp_ / "points.pcd";
  const ToolRun run =
      Match("'" + scene_.string() + "' --matcher ordered --epipolar overlap --json '" +
                json.string() + "' --ply '" + ply.string() + "' --pcd '" + pcd.string() + "'",
            tmp_.path());
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_TRUE(Contains(run.out, "pair precision"));
  const auto parsed = nlohmann::json::parse(*stereo::ReadTextFile(json));
  ASSERT_TRUE(parsed["segments"]["left"].is_array());
  ASSERT_GT(parsed["pairs"].size(), 10u);
  const auto& pair = parsed["pairs"][0];
  EXPECT_TRUE(pair.contains("left") && pair.contains("right") && pair.contains("penalty"));
  ASSERT_TRUE(parsed["blobs"].is_array());
  for (const auto& blob : parsed["blobs"]) {
    EXPECT_TRUE(blob.contains("id") && blob.contains("centroid") && blob.contains("yaw") &&
                blob.contains("size") && blob.contains("points"));
  }
  const std::string points = std::to_string(parsed["points"].get<long>());
  EXPECT_TRUE(Contains(*stereo::ReadTextFile(ply), "element vertex " + points + "\n"));
  EXPECT_TRUE(Contains(*stereo::ReadTextFile(pcd), "\nPOINTS " + points + "\n"));
  EXPECT_TRUE(Contains(*stereo::ReadTextFile(pcd), "FIELDS x y z label"));
}

TEST_F(SceneViewTest, StripeMatchBadArgumentsExitTwo) {
  // Unknown matcher, two weights, a missing scene: exit 2, one line, no output file.
  const fs::path json = tmp_ / "never.json";
  for (const std::string& args :
       {"'" + scene_.string() + "' --matcher nope", "'" + scene_.string() + "' --weights 0.5,0.5",
        "'" + scene_.string() + "' --weights 0.3,nan,0.4", "'" + (tmp_ / "absent").string() + "'",
        "'" + scene_.string() + "' --epipolar sideways",
        "'" + scene_.string() + "' --ply '" + (tmp_ / "cloud.txt").string() + "'",
        "'" + scene_.string() + "' --pcd '" + (tmp_ / "no-folder" / "c.pcd").string() + "'"}) {
    const ToolRun run = Match(args + " --json '" + json.string() + "'", tmp_.path());
    EXPECT_EQ(run.code, 2) << args << ": " << run.err;
    EXPECT_EQ(Lines(run.err), 1) << args << ": " << run.err;
    EXPECT_FALSE(fs::exists(json)) << args;
  }
}

// stripe-eval over a small dataset with one broken scene: the broken one listed with its reason,
// the rest scored; four shards merged give exactly the unsharded figures; bad arguments exit 2
// with one line and no file.
class StripeEvalTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One dataset for the suite (rendering is the slow part): a folder of its own, as TempFolder
    // needs a running test for its name.
    root_ = fs::temp_directory_path() / ("hmi_StripeEval_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    dataset_ = root_ / "set";
    const ToolRun run = Synth(
        "--out '" + dataset_.string() + "' --seed 740 --count 4 --supersample 1 --laser 0", root_);
    ASSERT_EQ(run.code, 0) << run.err;
    // A fifth scene whose scene.yaml is not YAML.
    fs::create_directories(dataset_ / "seed-broken");
    std::ofstream(dataset_ / "seed-broken" / "scene.yaml") << "format: [unclosed\n";
  }
  static void TearDownTestSuite() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }
  static fs::path root_;
  static fs::path dataset_;
};
fs::path StripeEvalTest::root_;
fs::path StripeEvalTest::dataset_;

TEST_F(StripeEvalTest, ScoresTheSceneAndListsTheBrokenOne) {
  const fs::path json = root_ / "eval.json", csv = root_ / "eval.csv";
  const ToolRun run = Eval("--dataset '" + dataset_.string() + "' --quiet --json '" +
                               json.string() + "' --csv '" + csv.string() + "'",
                           root_);
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(*stereo::ReadTextFile(json));
  EXPECT_EQ(j["scenes"], 4);
  ASSERT_EQ(j["broken"].size(), 1u);
  EXPECT_EQ(j["broken"][0]["scene"], "seed-broken");
  EXPECT_TRUE(Contains(j["broken"][0]["reason"].get<std::string>(), "scene.yaml"));
  ASSERT_EQ(j["results"].size(), 3u);  // paper, assignment, ordered
  for (const auto& r : j["results"]) {
    for (const char* key : {"matcher", "weights", "precision", "recall", "f1", "rms_3d_m"}) {
      EXPECT_TRUE(r.contains(key)) << key;
    }
    ASSERT_TRUE(r.contains("blobs"));
    EXPECT_GT(r["recall"].get<double>(), 0.5);
    // Blobs by truth class add up to the totals.
    int objects = 0, whole = 0, missed = 0, split = 0, merged = 0;
    for (const auto& [name, c] : r["blobs"]["by_class"].items()) {
      objects += c["objects"].get<int>(), whole += c["whole"].get<int>();
      missed += c["missed"].get<int>(), split += c["split"].get<int>();
      merged += c["merged"].get<int>();
    }
    EXPECT_GT(r["blobs"]["by_class"].size(), 1u);
    EXPECT_EQ(objects, r["blobs"]["objects"].get<int>());
    EXPECT_EQ(whole, r["blobs"]["whole"].get<int>());
    EXPECT_EQ(missed, r["blobs"]["missed"].get<int>());
    EXPECT_EQ(split, r["blobs"]["split"].get<int>());
    EXPECT_EQ(merged, r["blobs"]["merged"].get<int>());
  }
  EXPECT_TRUE(Contains(run.out, "by class (whole / objects):")) << run.out;
  EXPECT_EQ(Lines(*stereo::ReadTextFile(csv)), 4);  // header and three configurations
  ASSERT_EQ(j["per_scene"].size(), 4u);             // each scene's own scores and stage times
  int not_whole = 0;
  for (const auto& scene : j["per_scene"]) {
    ASSERT_EQ(scene["results"].size(), 3u);
    EXPECT_TRUE(scene["results"][2].contains("timing_ms"));
    not_whole += scene["results"][2]["blobs"]["scenes_whole"].get<int>() == 0 ? 1 : 0;
    // Each scene's failures: one for every object not whole and every spurious blob.
    for (const auto& r : scene["results"]) {
      const auto& b = r["blobs"];
      std::map<std::string, int> kinds;
      for (const auto& f : b["failures"]) {
        ++kinds[f["kind"].get<std::string>()];
        EXPECT_EQ(f.contains("class"), f["kind"] != "spurious") << f;
        EXPECT_EQ(f.contains("blob"), f["kind"] == "spurious") << f;
        if (f["kind"] == "missed") {
          EXPECT_EQ(f["blobs"], 0) << f;
        }
        if (f["kind"] == "split") {
          EXPECT_GE(f["blobs"].get<int>(), 2) << f;
        }
      }
      for (const char* kind : {"missed", "split", "merged", "spurious"}) {
        EXPECT_EQ(kinds[kind], b[kind].get<int>()) << kind;
      }
    }
  }
  // The summary names the scenes whose blobs were not all whole.
  EXPECT_EQ(not_whole, j["results"][2]["blobs"]["scenes"].get<int>() -
                           j["results"][2]["blobs"]["scenes_whole"].get<int>());
  if (not_whole > 0) {
    EXPECT_TRUE(Contains(run.out, "scenes not whole (")) << run.out;
  }
}

TEST_F(StripeEvalTest, ShardsMergeIntoTheUnshardedResult) {
  const fs::path whole = root_ / "whole.json";
  ASSERT_EQ(Eval("--dataset '" + dataset_.string() + "' --quiet --matcher ordered --matcher " +
                     "paper --json '" + whole.string() + "'",
                 root_)
                .code,
            0);
  std::string parts;
  for (int i = 0; i < 3; ++i) {
    const fs::path part = root_ / ("part" + std::to_string(i) + ".json");
    const ToolRun run = Eval("--dataset '" + dataset_.string() + "' --quiet --matcher ordered " +
                                 "--matcher paper --shard " + std::to_string(i) + "/3 --json '" +
                                 part.string() + "'",
                             root_);
    ASSERT_EQ(run.code, 0) << run.err;
    parts += " '" + part.string() + "'";
  }
  const fs::path merged = root_ / "merged.json";
  const ToolRun run = Eval("merge" + parts + " --json '" + merged.string() + "'", root_);
  ASSERT_EQ(run.code, 0) << run.err;
  const auto a = nlohmann::json::parse(*stereo::ReadTextFile(whole));
  const auto b = nlohmann::json::parse(*stereo::ReadTextFile(merged));
  EXPECT_EQ(a["scenes"], b["scenes"]);
  EXPECT_EQ(a["broken"].size(), b["broken"].size());
  // The parts' scenes, in name order, with the same scores (timings differ run to run).
  ASSERT_EQ(b["per_scene"].size(), 4u);
  ASSERT_EQ(a["per_scene"].size(), b["per_scene"].size());
  for (std::size_t k = 0; k < a["per_scene"].size(); ++k) {
    EXPECT_EQ(a["per_scene"][k]["scene"], b["per_scene"][k]["scene"]);
    EXPECT_EQ(a["per_scene"][k]["results"][0]["f1"], b["per_scene"][k]["results"][0]["f1"]);
  }
  ASSERT_EQ(a["results"].size(), b["results"].size());
  for (std::size_t k = 0; k < a["results"].size(); ++k) {
    for (const char* key : {"precision", "recall", "f1", "rms_3d_m"}) {
      EXPECT_NEAR(a["results"][k][key].get<double>(), b["results"][k][key].get<double>(), 1e-12)
          << key;
    }
    EXPECT_EQ(a["results"][k]["blobs"]["whole"], b["results"][k]["blobs"]["whole"]);
    EXPECT_EQ(a["results"][k]["blobs"]["by_class"], b["results"][k]["blobs"]["by_class"]);
  }
}

// --failures-dir: a picture of each scene not whole, and of no other.
TEST_F(StripeEvalTest, PicturesTheScenesNotWhole) {
  const fs::path json = root_ / "failures.json", pictures = root_ / "failures";
  const ToolRun run =
      Eval("--dataset '" + dataset_.string() + "' --quiet --matcher paper" + " --json '" +
               json.string() + "' --failures-dir '" + pictures.string() + "'",
           root_);
  ASSERT_EQ(run.code, 0) << run.err;
  const auto j = nlohmann::json::parse(*stereo::ReadTextFile(json));
  int not_whole = 0;
  for (const auto& scene : j["per_scene"]) {
    const fs::path png = pictures / (scene["scene"].get<std::string>() + ".png");
    const bool failed = !scene["results"][0]["blobs"]["failures"].empty();
    EXPECT_EQ(fs::exists(png), failed) << png;
    if (!failed) continue;
    ++not_whole;
    const cv::Mat picture = cv::imread(png.string());
    ASSERT_FALSE(picture.empty()) << png;
    EXPECT_EQ(picture.cols, 2 * 640);
    EXPECT_EQ(picture.rows, 486);
  }
  // The paper's matcher leaves some of these scenes not whole (else the test shows nothing).
  EXPECT_GT(not_whole, 0);
}

TEST_F(StripeEvalTest, BadArgumentsExitTwo) {
  const fs::path json = root_ / "never.json";
  for (const std::string& args : {"--dataset '" + dataset_.string() + "' --sweep 0.3",
                                  "--dataset '" + dataset_.string() + "' --shard 3/2",
                                  "--dataset '" + dataset_.string() + "' --matcher nope",
                                  "--dataset '" + dataset_.string() + "' --weights 0,0,0",
                                  "--dataset '" + dataset_.string() + "' --failures-dir '" +
                                      (root_ / "pictures").string() + "'",
                                  "--dataset '" + (root_ / "absent").string() + "'",
                                  "merge '" + (root_ / "absent.json").string() + "'"}) {
    const bool merge = args.rfind("merge", 0) == 0;
    const ToolRun run =
        Eval(args + (merge ? "" : " --quiet") + " --json '" + json.string() + "'", root_);
    EXPECT_EQ(run.code, 2) << args << ": " << run.err;
    if (merge) {
      EXPECT_TRUE(Contains(run.err, "absent.json")) << run.err;
    }
    EXPECT_EQ(Lines(run.err), 1) << args << ": " << run.err;
    EXPECT_FALSE(fs::exists(json)) << args;
  }
}

}  // namespace
