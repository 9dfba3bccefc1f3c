// stereo-calib: cameras from chessboard target images, and the paper's two 3x4 matrices.
//
//   stereo-calib --left 'data/left*.jpg' --right 'data/right*.jpg' --board 9x6 --square 0.025
//                --json calib.json --yaml calib.yml --plot residuals.png --scene-cameras cams.yaml
//   stereo-calib --images 'cam/*.png' --board 9x6 --square 0.025 --json camera.json
//   stereo-calib dlt --points marker_run.csv --json dlt.json   (the paper's DLT, dlt_command.hpp)
//
// Views whose board is not found are listed and skipped. Every output is written after the whole
// calibration succeeded, each through a temporary file and a rename.
#include <glob.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/picture.hpp"
#include "common/progress.hpp"
#include "common/tool.hpp"
#include "dlt_command.hpp"
#include "residual_plot.hpp"
#include "stereo/calibrate.hpp"
#include "stereo/file_io.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "stereo-calib";

// The files GLOB matches, sorted; an Error when it matches none.
stereo::Expected<std::vector<std::string>> Glob(const std::string& flag,
                                                const std::string& pattern) {
  glob_t matches{};
  const int code = ::glob(pattern.c_str(), 0, nullptr, &matches);
  std::vector<std::string> files;
  for (std::size_t i = 0; code == 0 && i < matches.gl_pathc; ++i) {
    files.emplace_back(matches.gl_pathv[i]);
  }
  ::globfree(&matches);
  if (files.empty()) return stereo::Unexpected(flag + " '" + pattern + "': no files match");
  return files;
}

// One image as grey pixels, all of one size.
stereo::Expected<cv::Mat> Load(const std::string& file, cv::Size& size, std::string& first) {
  const cv::Mat image = cv::imread(file, cv::IMREAD_GRAYSCALE);
  if (image.empty()) return stereo::Unexpected(file + ": cannot be read as an image");
  if (first.empty()) {
    first = file;
    size = image.size();
  } else if (image.size() != size) {
    return stereo::Unexpected(file + ": " + std::to_string(image.cols) + "x" +
                              std::to_string(image.rows) + " pixels, but " + first + " is " +
                              std::to_string(size.width) + "x" + std::to_string(size.height));
  }
  return image;
}

nlohmann::json Flat(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  }
  return out;
}

nlohmann::json CameraJson(const stereo::CameraIntrinsics& camera) {
  nlohmann::json out = {{"K", Flat(camera.K)},
                        {"dist", camera.dist},
                        {"rms", camera.rms_px},
                        {"rms_inliers", camera.rms_inliers_px}};
  if (!camera.sigma.empty()) {
    out["sigma"] = {{"fx", camera.sigma[0]},
                    {"fy", camera.sigma[1]},
                    {"cx", camera.sigma[2]},
                    {"cy", camera.sigma[3]},
                    {"dist", std::vector<double>(camera.sigma.begin() + 4, camera.sigma.end())}};
  }
  if (camera.projection_sigma_px.size() == 5) {
    const auto& s = camera.projection_sigma_px;
    out["projection_sigma_px"] = {{"centre", s[0]},
                                  {"top_left", s[1]},
                                  {"top_right", s[2]},
                                  {"bottom_left", s[3]},
                                  {"bottom_right", s[4]}};
  }
  return out;
}

// The indices of the flags that are set (the corners rejected, in ChessboardPoints' order).
nlohmann::json Indices(const std::vector<bool>& flags) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < flags.size(); ++i) {
    if (flags[i]) out.push_back(i);
  }
  return out;
}

// The view files, parallel to the views given to the calibration.
struct ViewFiles {
  std::string left;
  std::string right;
};

nlohmann::json ResultJson(const stereo::Calibration& c, const std::vector<ViewFiles>& files,
                          const nlohmann::json& without_board, const nlohmann::json& settings) {
  nlohmann::json out = {
      {"rms", c.rms_px},
      {"rms_all_views", c.rms_all_views_px},
      {"views_used", static_cast<int>(c.views.size() - c.rejected.size())},
      {"views_rejected", c.rejected},
      {"views_without_board", without_board},
      {"image_size", {c.image_size.width, c.image_size.height}},
      {"board", {{"size", {c.board.columns, c.board.rows}}, {"square_m", c.board.square_m}}},
      {"settings", settings},
      {"world_frame", c.world_frame},
      {"iterations", c.iterations},
      {"corners_used", c.corners_used},
      {"corners_rejected", c.corners_rejected},
      {"rms_inliers", c.rms_inliers_px},
      {"corner_rejection",
       {{"sigma_px", c.corner_sigma_px},
        {"threshold_px", c.corner_threshold_px},
        {"solves", c.rejection_rounds},
        {"settled", c.rejection_settled}}}};
  if (c.stereo) {
    out["epipolar_error"] = c.epipolar_error_px;
    out["epipolar_error_inliers"] = c.epipolar_error_inliers_px;
    out["left"] = CameraJson(c.left);
    out["right"] = CameraJson(c.right);
    out["R"] = Flat(c.R);
    out["T"] = Flat(c.T);
    out["baseline_m"] = c.baseline_m;
    out["baseline_sigma_m"] = c.baseline_sigma_m;
    out["P_left"] = Flat(c.left_camera.P);
    out["P_right"] = Flat(c.right_camera.P);
    out["rectification"] = {{"R1", Flat(c.R1)},
                            {"R2", Flat(c.R2)},
                            {"P1", Flat(c.P1)},
                            {"P2", Flat(c.P2)},
                            {"Q", Flat(c.Q)}};
  } else {
    out["camera"] = CameraJson(c.left);
    out["P"] = Flat(c.left_camera.P);
  }
  nlohmann::json views = nlohmann::json::array();
  for (std::size_t v = 0; v < c.views.size(); ++v) {
    const stereo::ViewFit& f = c.views[v];
    nlohmann::json view = {{"name", f.name},
                           {"left", files[v].left},
                           {"rms", f.rms_px},
                           {"rejected", f.rejected},
                           {"corners_rejected", f.corners_rejected_left + f.corners_rejected_right},
                           {"outliers_left", Indices(f.outlier_left)}};
    if (c.stereo) {
      view["right"] = files[v].right;
      view["rms_left"] = f.rms_left_px;
      view["rms_right"] = f.rms_right_px;
      view["corners_rejected_left"] = f.corners_rejected_left;
      view["corners_rejected_right"] = f.corners_rejected_right;
      view["outliers_right"] = Indices(f.outlier_right);
    }
    views.push_back(view);
  }
  out["views"] = views;
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Calibrates a stereo pair (or one camera) from chessboard images: intrinsics, distortion,\n"
      "the stereo pose with standard deviations, rectification and the two 3x4 matrices.\n"
      "  e.g. stereo-calib --left 'data/left*.jpg' --right 'data/right*.jpg' --board 9x6 "
      "--square 0.025 --json calib.json --yaml calib.yml --plot residuals.png",
      kTool};
  std::string left_glob, right_glob, images_glob, board_text, loss_name = "none", world = "first";
  double square_m = 0.0, reject_factor = 0.0, reject_corners = 0.0, loss_scale = 1.0;
  bool rational = false, no_refine = false, quiet = false;
  int min_views = 3;
  fs::path json_out, yaml_out, plot_out, cameras_out;
  auto* left_flag = app.add_option("--left", left_glob, "left images (a quoted glob)");
  auto* right_flag = app.add_option("--right", right_glob, "right images (a quoted glob)");
  auto* images_flag =
      app.add_option("--images", images_glob, "one camera's images (a quoted glob): one camera");
  left_flag->needs(right_flag);
  right_flag->needs(left_flag);
  images_flag->excludes(left_flag)->excludes(right_flag);
  // --board, --square and --json are required unless the dlt subcommand runs (checked below).
  app.add_option("--board", board_text, "inner corners WxH, e.g. 9x6 (required)");
  auto* square_flag = app.add_option("--square", square_m, "the side of a square in metres");
  app.add_option("--json", json_out, "write the calibration here (JSON; required)");
  app.add_option("--yaml", yaml_out, "write an OpenCV FileStorage YAML here");
  app.add_option("--plot", plot_out, "write the residual plot here (PNG)");
  app.add_option("--scene-cameras", cameras_out,
                 "write image_size and the cameras block of a stripe-scene/1 scene.yaml here");
  app.add_flag("--rational", rational, "the rational lens model (8 coefficients)");
  app.add_option("--loss", loss_name, "robust loss of the refinement: none | huber | cauchy")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "huber", "cauchy"}));
  app.add_option("--loss-scale", loss_scale, "where the robust loss leaves the quadratic (px)")
      ->capture_default_str();
  app.add_option("--reject", reject_factor,
                 "reject views whose RMS exceeds this many times the median, and solve again "
                 "(0: off)")
      ->capture_default_str();
  app.add_option("--reject-corners", reject_corners,
                 "reject corners whose x or y residual exceeds this many robust sigmas (1.4826 x "
                 "the median absolute residual), solve again until none changes (3: the usual "
                 "rule; 0: off)")
      ->capture_default_str();
  app.add_option("--world", world,
                 "world frame of the 3x4 matrices: first (the first view's board) | camera | "
                 "the file name of a view")
      ->capture_default_str();
  app.add_option("--min-views", min_views, "fewest usable views")->capture_default_str();
  app.add_flag("--no-refine", no_refine, "keep OpenCV's estimates (no Ceres refinement)");
  app.add_flag("--quiet", quiet, "no progress lines");
  tools::DltRun dlt_run;
  std::string dlt_size;
  auto* dlt = app.add_subcommand(
      "dlt",
      "The paper's method: each camera's 3x4 matrix from a marker run (normalised DLT, then a "
      "Ceres refinement), and each row's triangulation error in the robot frame.\n"
      "  e.g. stereo-calib dlt --points marker_run.csv --json dlt.json");
  dlt->add_option("--points", dlt_run.points_csv,
                  "CSV rows X,Y,Z (robot frame, metres),u_left,v_left,u_right,v_right")
      ->required();
  dlt->add_option("--json", dlt_run.json_out, "write the matrices and residuals here")->required();
  auto* dlt_cameras = dlt->add_option("--scene-cameras", dlt_run.cameras_out,
                                      "write a stripe-scene/1 cameras block here");
  dlt->add_option("--image-size", dlt_size, "WxH pixels, for --scene-cameras")->needs(dlt_cameras);
  dlt_cameras->needs("--image-size");
  dlt->add_flag("--quiet", dlt_run.quiet, "no summary line");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;
  if (dlt->parsed()) {
    if (!dlt_size.empty()) {
      int width = 0, height = 0;
      char extra = 0;
      if (std::sscanf(dlt_size.c_str(), "%dx%d%c", &width, &height, &extra) != 2 || width <= 0 ||
          height <= 0) {
        return tools::BadInput("stereo-calib dlt",
                               "--image-size '" + dlt_size + "' must be WxH pixels (e.g. 640x486)");
      }
      dlt_run.image_size = cv::Size(width, height);
    }
    return tools::RunDlt(dlt_run);
  }
  for (const auto& [value, flag] : {std::pair{!board_text.empty(), "--board"},
                                    {square_flag->count() > 0, "--square"},
                                    {!json_out.empty(), "--json"}}) {
    if (!value) return tools::BadInput(kTool, std::string(flag) + " is required (see --help)");
  }

  const bool stereo_rig = !left_glob.empty();
  if (!stereo_rig && images_glob.empty()) {
    return tools::BadInput(kTool,
                           "give --left and --right (a stereo pair) or --images (one camera)");
  }
  const auto board = stereo::ParseChessboard(board_text, square_m);
  if (!board) return tools::BadInput(kTool, "--board/--square: " + board.error().message);
  stereo::CalibrationOptions options;
  options.lens = rational ? stereo::LensModel::kRational : stereo::LensModel::kFiveParameter;
  options.refine = !no_refine;
  options.loss = loss_name == "huber"    ? stereo::RobustLoss::kHuber
                 : loss_name == "cauchy" ? stereo::RobustLoss::kCauchy
                                         : stereo::RobustLoss::kNone;
  options.loss_scale_px = loss_scale;
  options.reject_factor = reject_factor;
  options.corner_reject_k = reject_corners;
  options.min_views = min_views;
  options.world = world == "first" ? "" : world;
  if (auto valid = options.Validate(); !valid) return tools::BadInput(kTool, valid.error().message);
  if (!stereo_rig && !cameras_out.empty()) {
    return tools::BadInput(kTool, "--scene-cameras needs a stereo pair (--left and --right)");
  }
  if (rational && !cameras_out.empty()) {
    return tools::BadInput(kTool,
                           "--scene-cameras: a stripe-scene/1 camera holds five distortion "
                           "coefficients; leave out --rational");
  }
  for (const fs::path& out : {json_out, yaml_out, plot_out, cameras_out}) {
    const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!out.empty() && !fs::is_directory(folder)) {
      return tools::BadInput(kTool,
                             out.string() + ": the folder " + folder.string() + " does not exist");
    }
  }

  const auto left_files =
      Glob(stereo_rig ? "--left" : "--images", stereo_rig ? left_glob : images_glob);
  if (!left_files) return tools::BadInput(kTool, left_files.error().message);
  std::vector<std::string> right_files;
  if (stereo_rig) {
    auto found = Glob("--right", right_glob);
    if (!found) return tools::BadInput(kTool, found.error().message);
    right_files = *found;
    if (right_files.size() != left_files->size()) {
      return tools::BadInput(kTool, "--left matches " + std::to_string(left_files->size()) +
                                        " files but --right matches " +
                                        std::to_string(right_files.size()) +
                                        ": the images pair up in sorted order");
    }
  }

  // Detection: a view is used when the board is found in each of its images.
  cv::Size size;
  std::string first;
  std::vector<stereo::BoardView> views;
  std::vector<ViewFiles> view_files;
  std::vector<cv::Mat> backgrounds;
  nlohmann::json without_board = nlohmann::json::array();
  {
    tools::Progress progress("views", static_cast<int>(left_files->size()),
                             !quiet && isatty(STDERR_FILENO));
    for (std::size_t i = 0; i < left_files->size(); ++i) {
      stereo::BoardView view;
      view.name = fs::path((*left_files)[i]).filename().string();
      std::string reason;
      for (int side = 0; side < (stereo_rig ? 2 : 1); ++side) {
        const std::string& file = side == 0 ? (*left_files)[i] : right_files[i];
        const auto image = Load(file, size, first);
        if (!image) return tools::BadInput(kTool, image.error().message);
        if (i == 0) backgrounds.push_back(*image);
        const auto corners = stereo::DetectChessboard(*image, *board);
        if (!corners) {
          reason += (reason.empty() ? "" : "; ") + fs::path(file).filename().string() + ": " +
                    corners.error().message;
          continue;
        }
        (side == 0 ? view.left : view.right) = *corners;
      }
      if (reason.empty()) {
        stereo::MatchCornerOrder(view);
        views.push_back(std::move(view));
        view_files.push_back({(*left_files)[i], stereo_rig ? right_files[i] : std::string()});
      } else {
        if (!quiet) std::printf("skipped %s: %s\n", view.name.c_str(), reason.c_str());
        without_board.push_back({{"name", view.name}, {"reason", reason}});
      }
      progress.Advance();
    }
  }
  if (static_cast<int>(views.size()) < options.min_views) {
    return tools::BadInput(kTool, (stereo_rig ? left_glob : images_glob) + ": the board " +
                                      board_text + " was found in " + std::to_string(views.size()) +
                                      " of " + std::to_string(left_files->size()) + " views; " +
                                      std::to_string(options.min_views) + " are needed");
  }
  const auto say = [quiet](const std::string& line) {
    if (!quiet) std::printf("%s\n", line.c_str());
  };
  const auto calibration = stereo_rig ? stereo::CalibrateStereo(views, size, *board, options, say)
                                      : stereo::CalibrateCamera(views, size, *board, options, say);
  if (!calibration) return tools::BadInput(kTool, calibration.error().message);
  const stereo::Calibration& c = *calibration;

  std::printf("%zu views used, %zu rejected, %zu without the board\n",
              c.views.size() - c.rejected.size(), c.rejected.size(), without_board.size());
  for (const stereo::CameraIntrinsics* cam : {&c.left, &c.right}) {
    if (cam == &c.right && !c.stereo) break;
    const bool sigma = cam->sigma.size() >= 4;
    std::printf("%s: fx %.2f fy %.2f cx %.2f cy %.2f",
                cam == &c.left ? (c.stereo ? "left" : "camera") : "right", cam->K(0, 0),
                cam->K(1, 1), cam->K(0, 2), cam->K(1, 2));
    if (sigma) {
      std::printf(" (sigma %.2f %.2f %.2f %.2f)", cam->sigma[0], cam->sigma[1], cam->sigma[2],
                  cam->sigma[3]);
    }
    std::printf(", RMS %.4f px\n", cam->rms_px);
  }
  std::printf("RMS %.4f px (all views before rejection %.4f px)", c.rms_px, c.rms_all_views_px);
  if (c.stereo) {
    std::printf(", epipolar error %.4f px, baseline %.5f m (sigma %.5f m)", c.epipolar_error_px,
                c.baseline_m, c.baseline_sigma_m);
  }
  std::printf("\n");
  for (const std::string& name : c.rejected) std::printf("rejected: %s\n", name.c_str());
  if (reject_corners > 0.0) {
    std::printf(
        "corners rejected: %d of %d (residual x or y > %.3f px = %.1f x sigma %.4f px, %d "
        "solves%s); inliers RMS %.4f px",
        c.corners_rejected, c.corners_used, c.corner_threshold_px, reject_corners,
        c.corner_sigma_px, c.rejection_rounds, c.rejection_settled ? "" : ", not settled",
        c.rms_inliers_px);
    if (c.stereo) {
      std::printf(" (left %.4f, right %.4f), epipolar error %.4f px", c.left.rms_inliers_px,
                  c.right.rms_inliers_px, c.epipolar_error_inliers_px);
    }
    std::printf("\n");
    for (const stereo::ViewFit& f : c.views) {
      if (f.corners_rejected_left + f.corners_rejected_right == 0) continue;
      if (c.stereo) {
        std::printf("  %s: %d left, %d right\n", f.name.c_str(), f.corners_rejected_left,
                    f.corners_rejected_right);
      } else {
        std::printf("  %s: %d\n", f.name.c_str(), f.corners_rejected_left);
      }
    }
  }

  const nlohmann::json settings = {{"lens_model", rational ? "rational" : "five-parameter"},
                                   {"refined", !no_refine},
                                   {"loss", loss_name},
                                   {"loss_scale_px", loss_scale},
                                   {"reject_factor", reject_factor},
                                   {"reject_corners", reject_corners}};
  const std::string json = ResultJson(c, view_files, without_board, settings).dump(1) + "\n";
  std::string cameras;
  if (!cameras_out.empty()) {
    auto block = stereo::SceneCamerasYaml(c);
    if (!block) return tools::BadInput(kTool, "--scene-cameras: " + block.error().message);
    cameras = *block;
  }
  if (auto w = stereo::WriteFileAtomically(json_out, json); !w) {
    return tools::BadInput(kTool, w.error().message);
  }
  if (!yaml_out.empty()) {
    if (auto w = stereo::WriteFileAtomically(yaml_out, stereo::OpenCvYaml(c)); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  if (!cameras_out.empty()) {
    if (auto w = stereo::WriteFileAtomically(cameras_out, cameras); !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  if (!plot_out.empty()) {
    if (auto w = tools::WritePng(plot_out, tools::ResidualPlot(c, backgrounds, reject_factor));
        !w) {
      return tools::BadInput(kTool, w.error().message);
    }
  }
  return tools::kExitOk;
}
