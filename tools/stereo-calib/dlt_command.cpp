#include "dlt_command.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "common/tool.hpp"
#include "stereo/calibrate.hpp"
#include "stereo/dlt.hpp"
#include "stereo/file_io.hpp"
#include "stereo/triangulate.hpp"

namespace tools {
namespace {

constexpr const char* kTool = "stereo-calib dlt";

struct MarkerRun {
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> left, right;
};

bool ParseNumber(std::string text, double& value) {
  text.erase(0, text.find_first_not_of(" \t\r"));
  text.erase(text.find_last_not_of(" \t\r") + 1);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  return error == std::errc() && end == text.data() + text.size() && !text.empty();
}

// Rows "X,Y,Z,u_left,v_left,u_right,v_right"; blank lines and '#' comments skipped; a first
// line that is not numbers is a header.
stereo::Expected<MarkerRun> ReadMarkerRun(const std::filesystem::path& file) {
  const auto text = stereo::ReadTextFile(file);
  if (!text) return text.error();
  MarkerRun run;
  std::istringstream lines(*text);
  std::string line;
  bool first = true;
  for (int number = 1; std::getline(lines, line); ++number) {
    if (line.find_first_not_of(" \t\r") == std::string::npos || line[0] == '#') continue;
    std::vector<double> values;
    std::stringstream cells(line);
    bool numeric = true;
    for (std::string cell; std::getline(cells, cell, ',');) {
      double v = 0.0;
      numeric = numeric && ParseNumber(cell, v);
      values.push_back(v);
    }
    const bool header = first && !numeric;
    first = false;
    if (header) continue;
    if (!numeric || values.size() != 7) {
      return stereo::Unexpected(file.string() + ":" + std::to_string(number) +
                                ": expected 7 numbers X,Y,Z,u_left,v_left,u_right,v_right");
    }
    run.points.emplace_back(values[0], values[1], values[2]);
    run.left.emplace_back(values[3], values[4]);
    run.right.emplace_back(values[5], values[6]);
  }
  return run;
}

nlohmann::json Flat(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  }
  return out;
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

int RunDlt(const DltRun& args) {
  for (const auto& out : {args.json_out, args.cameras_out}) {
    const auto folder = out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
    if (!out.empty() && !std::filesystem::is_directory(folder)) {
      return BadInput(kTool, out.string() + ": the folder " + folder.string() + " does not exist");
    }
  }
  const auto run = ReadMarkerRun(args.points_csv);
  if (!run) return BadInput(kTool, run.error().message);
  const auto left = stereo::EstimateProjection(run->points, run->left);
  if (!left)
    return BadInput(kTool, args.points_csv.string() + ": left camera: " + left.error().message);
  const auto right = stereo::EstimateProjection(run->points, run->right);
  if (!right) {
    return BadInput(kTool, args.points_csv.string() + ": right camera: " + right.error().message);
  }

  // Each row triangulated from the two matrices, against the robot's position of the marker.
  std::vector<double> error_mm, reprojection_px;
  nlohmann::json rows = nlohmann::json::array();
  for (std::size_t i = 0; i < run->points.size(); ++i) {
    const auto point =
        stereo::TriangulatePoint(left->P, run->left[i], right->P, run->right[i], true);
    if (!point) {
      return BadInput(kTool, args.points_csv.string() + ": row " + std::to_string(i + 1) + ": " +
                                 point.error().message);
    }
    error_mm.push_back(1000.0 * (point->point_in_world - run->points[i]).norm());
    reprojection_px.push_back(point->reprojection_error_px);
    rows.push_back({{"left_px", left->residual_px[i]},
                    {"right_px", right->residual_px[i]},
                    {"error_mm", error_mm.back()}});
  }
  double squared = 0.0;
  for (const double e : error_mm) squared += e * e;
  const double rms_mm = std::sqrt(squared / error_mm.size());
  const double max_mm = *std::max_element(error_mm.begin(), error_mm.end());

  nlohmann::json out = {{"points", run->points.size()},
                        {"P_left", Flat(left->P)},
                        {"P_right", Flat(right->P)},
                        {"triangulation",
                         {{"rms_mm", rms_mm},
                          {"median_mm", Median(error_mm)},
                          {"max_mm", max_mm},
                          {"median_reprojection_px", Median(reprojection_px)}}},
                        {"rows", rows}};
  stereo::CameraModel cameras[2];
  for (int side = 0; side < 2; ++side) {
    const stereo::ProjectionEstimate& e = side ? *right : *left;
    nlohmann::json camera = {{"reprojection_rms_px", e.rms_px}, {"reprojection_max_px", e.max_px}};
    cameras[side].P = e.P;
    if (const auto d = stereo::DecomposeProjection(e.P)) {
      camera["K"] = Flat(d->K);
      camera["R"] = Flat(d->R);
      camera["t"] = Flat(d->t);
      cameras[side].K = d->K;
      cameras[side].R = d->R;
      cameras[side].t = d->t;
    }
    out[side ? "right" : "left"] = camera;
  }
  if (!args.quiet) {
    std::printf(
        "%zu points: reprojection RMS %.4f px (left), %.4f px (right); triangulation error RMS "
        "%.3f mm, median %.3f mm, max %.3f mm (robot frame)\n",
        run->points.size(), left->rms_px, right->rms_px, rms_mm, Median(error_mm), max_mm);
  }
  const std::string json = out.dump(1) + "\n";
  if (auto w = stereo::WriteFileAtomically(args.json_out, json); !w) {
    return BadInput(kTool, w.error().message);
  }
  if (!args.cameras_out.empty()) {
    const std::string block = stereo::SceneCamerasYaml(
        cameras[0], cameras[1], args.image_size,
        "world frame: the robot's (DLT from " + args.points_csv.filename().string() + ")");
    if (auto w = stereo::WriteFileAtomically(args.cameras_out, block); !w) {
      return BadInput(kTool, w.error().message);
    }
  }
  return kExitOk;
}

}  // namespace tools
