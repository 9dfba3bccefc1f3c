// stereo-calib end to end, as a user runs it: the outputs on OpenCV's sample, and bad input
// (no images, unreadable or mixed-size images, no board, too few views, bad arguments): exit
// code 2, one line on stderr naming the file or value, and no output file left behind; and the
// paper's DLT loop closed on a marker run that stripe-synth renders.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core/persistence.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "calibrate_fixtures.hpp"
#include "dlt_fixtures.hpp"
#include "stereo/file_io.hpp"
#include "stereo/scene.hpp"
#include "stereo/triangulate.hpp"
#include "temp_folder.hpp"
#include "tool_run.hpp"

namespace fs = std::filesystem;
using stereo::testing::Contains;
using stereo::testing::OpenCvSampleFolder;
using stereo::testing::RunTool;
using stereo::testing::TempFolder;
using stereo::testing::ToolRun;

namespace {

ToolRun Calib(const std::string& args, const fs::path& scratch) {
  return RunTool(STEREO_CALIB, args, scratch);
}

int Lines(const std::string& text) {
  return static_cast<int>(std::count(text.begin(), text.end(), '\n'));
}

// --left/--right globs over the sample folder.
std::string SampleGlobs(const fs::path& folder) {
  return "--left '" + (folder / "left[0-9]*.jpg").string() + "' --right '" +
         (folder / "right[0-9]*.jpg").string() + "' --board 9x6 --square 0.025";
}

TEST(StereoCalibTool, CalibratesOpenCvsSampleIntoEveryFormat) {
  // Exit 0; the JSON has every DATASET.md key; the YAML opens in cv::FileStorage; the cameras
  // block and the plot are written; with --reject 3 view 02 is named as rejected.
  const fs::path sample = OpenCvSampleFolder();
  ASSERT_FALSE(sample.empty());
  TempFolder tmp;
  const ToolRun run =
      Calib(SampleGlobs(sample) + " --reject 3 --json '" + (tmp / "c.json").string() +
                "' --yaml '" + (tmp / "c.yml").string() + "' --plot '" + (tmp / "p.png").string() +
                "' --scene-cameras '" + (tmp / "cams.yaml").string() + "'",
            tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto json = nlohmann::json::parse(*stereo::ReadTextFile(tmp / "c.json"));
  for (const char* key : {"rms", "epipolar_error", "left", "right", "R", "T", "P_left", "P_right",
                          "views_used", "views_rejected"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  for (const char* side : {"left", "right"}) {
    EXPECT_EQ(json[side]["K"].size(), 9u);
    EXPECT_EQ(json[side]["dist"].size(), 5u);
    EXPECT_GT(json[side]["rms"].get<double>(), 0.0);
    EXPECT_TRUE(json[side].contains("sigma"));
  }
  EXPECT_EQ(json["R"].size(), 9u);
  EXPECT_EQ(json["T"].size(), 3u);
  EXPECT_EQ(json["P_left"].size(), 12u);
  EXPECT_EQ(json["views_used"].get<int>(), 12);
  EXPECT_EQ(json["views_rejected"], nlohmann::json::array({"left02.jpg"}));
  cv::FileStorage fs((tmp / "c.yml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  cv::Mat K1;
  fs["K1"] >> K1;
  EXPECT_NEAR(K1.at<double>(0, 0), json["left"]["K"][0].get<double>(), 1e-6);
  EXPECT_TRUE(Contains(*stereo::ReadTextFile(tmp / "cams.yaml"), "cameras:\n  left:  { P: ["));
  const cv::Mat plot = cv::imread((tmp / "p.png").string());
  EXPECT_EQ(plot.cols, 1280);
  EXPECT_TRUE(Contains(run.out, "rejected: left02.jpg"));
}

TEST(StereoCalibTool, CornerRejectionIsReportedPerViewInTheJsonAndTheSummary) {
  // --reject-corners 3: the JSON counts the corners rejected, in all and per view and camera
  // (with their indices), keeps every DATASET.md key, and adds the inlier figures; the summary
  // names the count and the views that lost corners.
  const fs::path sample = OpenCvSampleFolder();
  ASSERT_FALSE(sample.empty());
  TempFolder tmp;
  const ToolRun run = Calib(SampleGlobs(sample) + " --reject-corners 3 --quiet --json '" +
                                (tmp / "c.json").string() + "'",
                            tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto json = nlohmann::json::parse(*stereo::ReadTextFile(tmp / "c.json"));
  for (const char* key : {"rms", "epipolar_error", "left", "right", "R", "T", "P_left", "P_right",
                          "views_used", "views_rejected", "epipolar_error_inliers", "rms_inliers",
                          "corners_rejected", "corners_used", "corner_rejection"}) {
    EXPECT_TRUE(json.contains(key)) << key;
  }
  EXPECT_EQ(json["corners_used"].get<int>(), 1404);
  const int rejected = json["corners_rejected"].get<int>();
  EXPECT_GT(rejected, 0);
  EXPECT_EQ(json["settings"]["reject_corners"].get<double>(), 3.0);
  EXPECT_TRUE(json["corner_rejection"]["settled"].get<bool>());
  EXPECT_LE(json["epipolar_error_inliers"].get<double>(), 0.247);
  int sum = 0;
  for (const auto& view : json["views"]) {
    const int l = view["corners_rejected_left"].get<int>();
    const int r = view["corners_rejected_right"].get<int>();
    EXPECT_EQ(view["corners_rejected"].get<int>(), l + r);
    EXPECT_EQ(static_cast<int>(view["outliers_left"].size()), l);
    EXPECT_EQ(static_cast<int>(view["outliers_right"].size()), r);
    sum += l + r;
  }
  EXPECT_EQ(sum, rejected);
  EXPECT_TRUE(Contains(run.out, "corners rejected: " + std::to_string(rejected) + " of 1404"));
  EXPECT_TRUE(Contains(run.out, "  left02.jpg: "));
}

TEST(StereoCalibTool, OneCameraMode) {
  // --images: one camera's intrinsics under "camera" and its 3x4 matrix under "P".
  const fs::path sample = OpenCvSampleFolder();
  ASSERT_FALSE(sample.empty());
  TempFolder tmp;
  const ToolRun run =
      Calib("--images '" + (sample / "left[0-9]*.jpg").string() +
                "' --board 9x6 --square 0.025 --quiet --json '" + (tmp / "c.json").string() + "'",
            tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto json = nlohmann::json::parse(*stereo::ReadTextFile(tmp / "c.json"));
  EXPECT_EQ(json["camera"]["K"].size(), 9u);
  EXPECT_EQ(json["P"].size(), 12u);
  EXPECT_EQ(json["views_used"].get<int>(), 13);
}

// A folder of test images: copies of sample pairs and images without a board.
struct BadImages {
  TempFolder tmp;
  fs::path sample = OpenCvSampleFolder();

  void CopyPair(const std::string& number, const std::string& as) {
    fs::copy_file(sample / ("left" + number + ".jpg"), tmp / ("left" + as + ".jpg"));
    fs::copy_file(sample / ("right" + number + ".jpg"), tmp / ("right" + as + ".jpg"));
  }
  void Blank(const std::string& name, cv::Size size = {640, 480}) {
    cv::imwrite((tmp / name).string(), cv::Mat(size, CV_8UC1, cv::Scalar(128)));
  }
  std::string Globs() const {
    return "--left '" + (tmp / "left*.jpg").string() + "' --right '" +
           (tmp / "right*.jpg").string() + "' --board 9x6 --square 0.025";
  }
  fs::path Out() const { return tmp / "out.json"; }
  ToolRun Run(const std::string& args) {
    return Calib(args + " --json '" + Out().string() + "'", tmp.path());
  }
};

void ExpectBadInput(const ToolRun& run, const std::string& named, const fs::path& out,
                    const std::string& what) {
  EXPECT_EQ(run.code, 2) << what << ": " << run.err;
  EXPECT_EQ(Lines(run.err), 1) << what << ": " << run.err;
  EXPECT_TRUE(Contains(run.err, named)) << what;
  EXPECT_FALSE(fs::exists(out)) << what;
}

TEST(StereoCalibTool, BadImagesExitTwoWithOneLineAndNoOutput) {
  // No match, an unreadable image, mixed sizes, unequal counts, no board anywhere, fewer than
  // three good views: each one line naming the glob or file, exit 2, no JSON.
  {
    BadImages b;
    ASSERT_FALSE(b.sample.empty());
    ExpectBadInput(b.Run(b.Globs()), "no files match", b.Out(), "empty glob");
  }
  {
    BadImages b;
    b.CopyPair("01", "01");
    b.CopyPair("03", "02");
    b.CopyPair("04", "03");
    std::ofstream(b.tmp / "left04.jpg") << "not a JPEG";
    b.Blank("right04.jpg");
    ExpectBadInput(b.Run(b.Globs()), "left04.jpg: cannot be read", b.Out(), "unreadable");
  }
  {
    BadImages b;
    b.CopyPair("01", "01");
    b.CopyPair("03", "02");
    b.Blank("left03.jpg", {320, 240});
    b.Blank("right03.jpg", {320, 240});
    ExpectBadInput(b.Run(b.Globs()), "left03.jpg: 320x240 pixels", b.Out(), "mixed sizes");
  }
  {
    BadImages b;
    b.CopyPair("01", "01");
    b.CopyPair("03", "02");
    b.Blank("left03.jpg");
    ExpectBadInput(b.Run(b.Globs()), "--right matches 2", b.Out(), "unequal counts");
  }
  {
    BadImages b;
    for (const char* n : {"1", "2", "3", "4"}) {
      b.Blank(std::string("left") + n + ".jpg");
      b.Blank(std::string("right") + n + ".jpg");
    }
    ExpectBadInput(b.Run(b.Globs()), "found in 0 of 4 views", b.Out(), "board never found");
  }
  {
    BadImages b;
    b.CopyPair("01", "01");
    b.CopyPair("03", "02");
    b.Blank("left03.jpg");
    b.Blank("right03.jpg");
    b.Blank("left04.jpg");
    b.CopyPair("05", "05");
    fs::remove(b.tmp / "left05.jpg");
    fs::rename(b.tmp / "right05.jpg", b.tmp / "right04.jpg");
    const ToolRun run = b.Run(b.Globs());
    ExpectBadInput(run, "found in 2 of 4 views; 3 are needed", b.Out(), "two good views");
    EXPECT_TRUE(Contains(run.out, "skipped left03.jpg"));
  }
}

TEST(StereoCalibTool, BadArgumentsExitTwoWithOneLineAndNoOutput) {
  // Each malformed argument: exit 2, one line on stderr naming it, no JSON.
  const fs::path sample = OpenCvSampleFolder();
  ASSERT_FALSE(sample.empty());
  TempFolder tmp;
  const fs::path out = tmp / "out.json";
  const std::string left = "--left '" + (sample / "left[0-9]*.jpg").string() + "'";
  const std::string right = "--right '" + (sample / "right[0-9]*.jpg").string() + "'";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {left + " " + right + " --board 9by6 --square 0.025", "9by6"},
      {left + " " + right + " --board 9x6 --square -1", "square"},
      {left + " " + right + " --board 9x6 --square abc", "--square"},
      {left + " " + right + " --board 9x6 --square 0.025 --reject 0.5", "reject factor"},
      {left + " " + right + " --board 9x6 --square 0.025 --reject-corners 0.5",
       "corner rejection k"},
      {left + " " + right + " --board 9x6 --square 0.025 --loss tukey", "--loss"},
      {left + " --board 9x6 --square 0.025", "--right"},
      {"--board 9x6 --square 0.025", "--images"},
      {left + " " + right + " --board 9x6 --square 0.025 --world nope.jpg", "nope.jpg"},
      {left + " " + right + " --board 9x6 --square 0.025 --rational --scene-cameras '" +
           (tmp / "c.yaml").string() + "'",
       "--scene-cameras"},
      {left + " " + right + " --board 9x6 --square 0.025 --yaml '" +
           (tmp / "missing" / "c.yml").string() + "'",
       "does not exist"},
  };
  for (const auto& [args, named] : cases) {
    const ToolRun run = Calib(args + " --quiet --json '" + out.string() + "'", tmp.path());
    ExpectBadInput(run, named, out, args);
  }
  EXPECT_EQ(tmp.Listing(), "");
  const ToolRun no_json = Calib(left + " " + right + " --board 9x6 --square 0.025", tmp.path());
  EXPECT_EQ(no_json.code, 2);
  EXPECT_TRUE(Contains(no_json.err, "--json"));
}

// The rig's marker run as the CSV stereo-calib dlt reads, with a header line.
std::string MarkerCsv(const stereo::testing::MarkerRunRig& rig) {
  std::string csv = "X,Y,Z,u_left,v_left,u_right,v_right\n";
  char row[256];
  for (std::size_t i = 0; i < rig.points.size(); ++i) {
    std::snprintf(row, sizeof row, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", rig.points[i].x(),
                  rig.points[i].y(), rig.points[i].z(), rig.left[i].x(), rig.left[i].y(),
                  rig.right[i].x(), rig.right[i].y());
    csv += row;
  }
  return csv;
}

TEST(StereoCalibTool, DltFromAMarkerRunReportsPixelsAndMillimetres) {
  // dlt on a noise-free run: both matrices, sub-0.05 px residuals, sub-0.01 mm triangulation,
  // and a cameras block that a scene.yaml reads back to the same matrices.
  stereo::testing::MarkerRunRig rig;
  rig.Run(0.0, 1);
  TempFolder tmp;
  ASSERT_TRUE(stereo::WriteFileAtomically(tmp / "run.csv", MarkerCsv(rig)).has_value());
  const ToolRun run = Calib("dlt --points '" + (tmp / "run.csv").string() + "' --json '" +
                                (tmp / "dlt.json").string() + "' --scene-cameras '" +
                                (tmp / "cams.yaml").string() + "' --image-size 640x486",
                            tmp.path());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto json = nlohmann::json::parse(*stereo::ReadTextFile(tmp / "dlt.json"));
  EXPECT_EQ(json["points"].get<int>(), 48);
  EXPECT_EQ(json["P_left"].size(), 12u);
  EXPECT_LT(json["left"]["reprojection_max_px"].get<double>(), 0.05);
  EXPECT_LT(json["right"]["reprojection_max_px"].get<double>(), 0.05);
  EXPECT_LT(json["triangulation"]["max_mm"].get<double>(), 0.01);
  const auto scene = stereo::ParseSceneYaml(
      "format: stripe-scene/1\n" + *stereo::ReadTextFile(tmp / "cams.yaml") +
          "table: { z: 0.0 }\nimages:\n  stripes: { left: l.png, right: r.png }\n",
      "scene.yaml");
  ASSERT_TRUE(scene.has_value()) << scene.error().message;
  const stereo::Matrix34d truth = rig.P_left / rig.P_left.block<1, 3>(2, 0).norm();
  EXPECT_LT((scene->left.P - truth).norm(), 1e-6 * truth.norm());
}

TEST(StereoCalibTool, DltRefusesDegenerateAndMalformedRuns) {
  // Coplanar markers, too few rows, a malformed row, a missing file: exit 2, one line, no JSON.
  stereo::testing::MarkerRunRig rig;
  rig.Run(0.0, 1);
  TempFolder tmp;
  stereo::testing::MarkerRunRig flat = rig;
  flat.points.clear();
  flat.left.clear();
  flat.right.clear();
  for (std::size_t i = 0; i < rig.points.size(); ++i) {
    if (rig.points[i].z() != 0.0) continue;
    flat.points.push_back(rig.points[i]);
    flat.left.push_back(rig.left[i]);
    flat.right.push_back(rig.right[i]);
  }
  stereo::testing::MarkerRunRig few = rig;
  few.points.resize(5);
  ASSERT_TRUE(stereo::WriteFileAtomically(tmp / "flat.csv", MarkerCsv(flat)).has_value());
  ASSERT_TRUE(stereo::WriteFileAtomically(tmp / "few.csv", MarkerCsv(few)).has_value());
  ASSERT_TRUE(stereo::WriteFileAtomically(tmp / "bad.csv", "X,Y,Z\n1,2,3,4,5,6\n").has_value());
  const fs::path out = tmp / "out.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"flat.csv", "degenerate configuration: the points lie on one plane"},
      {"few.csv", "degenerate configuration: 5 correspondences"},
      {"bad.csv", "bad.csv:2: expected 7 numbers"},
      {"missing.csv", "missing.csv: no such file"},
  };
  for (const auto& [file, named] : cases) {
    const ToolRun run = Calib(
        "dlt --points '" + (tmp / file).string() + "' --json '" + out.string() + "'", tmp.path());
    ExpectBadInput(run, named, out, file);
  }
  const ToolRun no_size =
      Calib("dlt --points '" + (tmp / "flat.csv").string() + "' --json '" + out.string() +
                "' --scene-cameras '" + (tmp / "c.yaml").string() + "'",
            tmp.path());
  ExpectBadInput(no_size, "--image-size", out, "no image size");
}

stereo::Matrix34d Matrix34(const nlohmann::json& numbers) {
  stereo::Matrix34d P;
  for (int i = 0; i < 12; ++i) P(i / 4, i % 4) = numbers.at(i).get<double>();
  return P;
}

Eigen::Vector3d Vector3(const nlohmann::json& numbers) {
  return {numbers.at(0).get<double>(), numbers.at(1).get<double>(), numbers.at(2).get<double>()};
}

Eigen::Vector2d Vector2(const nlohmann::json& numbers) {
  return {numbers.at(0).get<double>(), numbers.at(1).get<double>()};
}

// One turn of the loop: stripe-synth marker-run (the renderer's rig and sensor, `noise` options)
// then stereo-calib dlt on its CSV; the recovered matrices against the true ones.
struct MarkerLoop {
  int rows = 0;
  double detection_rms_px = 0.0;  // detected pixels against the true projection
  double truth_max_px = 0.0;      // every grid position: recovered P against true P
  double truth_rms_px = 0.0;
  double fit_max_px = 0.0;            // dlt's own reprojection maximum (of the detected pixels)
  double rms_mm = 0.0, max_mm = 0.0;  // triangulation through the recovered matrices
  double median_mm = 0.0;
  double true_rms_mm = 0.0;  // the same pixels through the true matrices
};

MarkerLoop CloseTheLoop(const std::string& noise, const fs::path& scratch) {
  MarkerLoop loop;
  const fs::path folder = scratch / "run", dlt = scratch / "dlt.json";
  const ToolRun synth = RunTool(STRIPE_SYNTH,
                                "marker-run --seed 1 --overwrite --no-images --quiet " + noise +
                                    " --out '" + folder.string() + "'",
                                scratch);
  EXPECT_EQ(synth.code, 0) << synth.err;
  const ToolRun calib = Calib("dlt --quiet --points '" + (folder / "marker_run.csv").string() +
                                  "' --json '" + dlt.string() + "'",
                              scratch);
  EXPECT_EQ(calib.code, 0) << calib.err;
  if (synth.code != 0 || calib.code != 0) return loop;
  const auto truth = nlohmann::json::parse(*stereo::ReadTextFile(folder / "marker_run.json"));
  const auto result = nlohmann::json::parse(*stereo::ReadTextFile(dlt));
  loop.rows = result["points"].get<int>();
  loop.detection_rms_px = truth["detection"]["rms_px"].get<double>();
  loop.fit_max_px = std::max(result["left"]["reprojection_max_px"].get<double>(),
                             result["right"]["reprojection_max_px"].get<double>());
  loop.rms_mm = result["triangulation"]["rms_mm"].get<double>();
  loop.median_mm = result["triangulation"]["median_mm"].get<double>();
  loop.max_mm = result["triangulation"]["max_mm"].get<double>();
  const stereo::Matrix34d true_left = Matrix34(truth["P_left"]);
  const stereo::Matrix34d true_right = Matrix34(truth["P_right"]);
  const stereo::Matrix34d left = Matrix34(result["P_left"]);
  const stereo::Matrix34d right = Matrix34(result["P_right"]);
  double squared = 0.0, true_squared = 0.0;
  int projected = 0, triangulated = 0;
  for (const auto& position : truth["positions"]) {
    const Eigen::Vector3d X = Vector3(position["point"]);
    for (const auto& [estimate, real] : {std::pair{&left, &true_left}, {&right, &true_right}}) {
      const double d = (stereo::ProjectPoint(*estimate, X) - stereo::ProjectPoint(*real, X)).norm();
      loop.truth_max_px = std::max(loop.truth_max_px, d);
      squared += d * d;
      ++projected;
    }
    if (!position["in_csv"].get<bool>()) continue;
    const auto ideal = stereo::TriangulatePoint(true_left, Vector2(position["left"]), true_right,
                                                Vector2(position["right"]), true);
    EXPECT_TRUE(ideal.has_value());
    if (!ideal) continue;
    true_squared += (ideal->point_in_world - X).squaredNorm();
    ++triangulated;
  }
  loop.truth_rms_px = std::sqrt(squared / std::max(1, projected));
  loop.true_rms_mm = 1000.0 * std::sqrt(true_squared / std::max(1, triangulated));
  std::printf(
      "marker run %s: %d rows, detection RMS %.4f px; recovered matrices reproject the grid "
      "within %.4f px of the true ones (RMS %.4f px), fit max %.4f px; triangulation RMS %.3f mm, "
      "median %.3f mm, max %.3f mm (through the true matrices: RMS %.3f mm)\n",
      noise.empty() ? "(default noise)" : noise.c_str(), loop.rows, loop.detection_rms_px,
      loop.truth_max_px, loop.truth_rms_px, loop.fit_max_px, loop.rms_mm, loop.median_mm,
      loop.max_mm, loop.true_rms_mm);
  return loop;
}

TEST(StereoCalibTool, DltClosesTheLoopOnARenderedMarkerRun) {
  // stripe-synth marker-run (48 grid positions rendered in both cameras, the marker found in
  // each image) then stereo-calib dlt. Noise-free sensor: the recovered matrices reproject
  // every grid position within 0.05 px of the true matrices (issue 4's bound). The renderer's
  // default sensor noise, and 25 DN read noise (about the issue's 0.3 px of pixel noise): the
  // triangulation error statistics are printed, and the recovered matrices triangulate the
  // detected pixels within 1.3 times the error of the true matrices (they add little to the
  // pixels' own error) and reproject the grid within 3 times the detection RMS of the truth.
  TempFolder tmp;
  const MarkerLoop clean = CloseTheLoop("--noise 0 --shot 0", tmp.path());
  EXPECT_EQ(clean.rows, 48);
  EXPECT_LT(clean.truth_max_px, 0.05);
  EXPECT_LT(clean.fit_max_px, 0.05);
  for (const std::string noise : {"", "--noise 25"}) {
    const MarkerLoop noisy = CloseTheLoop(noise, tmp.path());
    EXPECT_EQ(noisy.rows, 48) << noise;
    EXPECT_GT(noisy.detection_rms_px, clean.detection_rms_px) << noise;
    EXPECT_LT(noisy.rms_mm, 1.3 * noisy.true_rms_mm) << noise;
    EXPECT_LT(noisy.truth_rms_px, 3.0 * noisy.detection_rms_px) << noise;
    EXPECT_GE(noisy.max_mm, noisy.median_mm);
  }
}

}  // namespace
