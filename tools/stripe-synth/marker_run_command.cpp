#include "marker_run_command.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "common/picture.hpp"
#include "common/tool.hpp"
#include "stereo/file_io.hpp"

namespace fs = std::filesystem;

namespace tools {
namespace {

constexpr const char* kTool = "stripe-synth marker-run";

nlohmann::json Flat(const Eigen::MatrixXd& m) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) out.push_back(m(r, c));
  }
  return out;
}

nlohmann::json Pixel(const std::optional<Eigen::Vector2d>& pixel) {
  return pixel ? nlohmann::json::array({pixel->x(), pixel->y()}) : nlohmann::json();
}

nlohmann::json CameraJson(const stereo::CameraModel& camera) {
  nlohmann::json out = {{"P", Flat(camera.P)}};
  if (camera.K) out["K"] = Flat(*camera.K);
  if (camera.R) out["R"] = Flat(*camera.R);
  if (camera.t) out["t"] = Flat(*camera.t);
  if (camera.dist) out["dist"] = *camera.dist;
  return out;
}

std::string ImageName(std::size_t position, const char* side) {
  char name[64];
  std::snprintf(name, sizeof name, "images/marker_%03zu_%s.png", position, side);
  return name;
}

// The folder's contents, written into `folder` (which exists and is empty).
stereo::Expected<void> WriteRun(const fs::path& folder, const MarkerRunArgs& args,
                                const synth::MarkerRun& run, int& rows, double& rms_px,
                                double& max_px) {
  std::string csv = "# stripe-synth marker-run --seed " + std::to_string(args.seed) +
                    ": marker centres (robot frame, metres) and the pixels found in each camera\n"
                    "X,Y,Z,u_left,v_left,u_right,v_right\n";
  nlohmann::json positions = nlohmann::json::array();
  double squared = 0.0;
  int detected = 0;
  rows = 0;
  max_px = 0.0;
  if (args.images) fs::create_directory(folder / "images");
  for (std::size_t i = 0; i < run.positions.size(); ++i) {
    const synth::MarkerPosition& p = run.positions[i];
    const Eigen::Vector3d& X = p.point_in_world;
    nlohmann::json row = {{"point", {X.x(), X.y(), X.z()}}};
    for (int c = 0; c < 2; ++c) {
      const char* side = c ? "right" : "left";
      const auto& found = c ? p.right : p.left;
      const auto& truth = c ? p.right_truth : p.left_truth;
      row[std::string(side) + "_truth"] = Pixel(truth);
      if (found) {
        row[side] = Pixel(*found);
        if (truth) {
          const double e = (*found - *truth).norm();
          squared += e * e;
          max_px = std::max(max_px, e);
          ++detected;
        }
      } else {
        row[side] = nullptr;
        row[std::string(side) + "_problem"] = found.error().message;
      }
      if (args.images) {
        row[std::string(side) + "_image"] = ImageName(i, side);
        if (auto w = WritePng(folder / ImageName(i, side), c ? p.right_image : p.left_image); !w) {
          return w.error();
        }
      }
    }
    row["in_csv"] = p.left.has_value() && p.right.has_value();
    if (p.left && p.right) {
      char line[256];
      std::snprintf(line, sizeof line, "%.10g,%.10g,%.10g,%.6f,%.6f,%.6f,%.6f\n", X.x(), X.y(),
                    X.z(), p.left->x(), p.left->y(), p.right->x(), p.right->y());
      csv += line;
      ++rows;
    }
    positions.push_back(row);
  }
  rms_px = detected ? std::sqrt(squared / detected) : 0.0;
  const synth::MarkerRunOptions& o = args.options;
  const nlohmann::json json = {
      {"generator", "stripe-synth marker-run"},
      {"command", args.command},
      {"seed", args.seed},
      {"image_size", {run.width, run.height}},
      {"P_left", Flat(run.left.P)},
      {"P_right", Flat(run.right.P)},
      {"cameras", {{"left", CameraJson(run.left)}, {"right", CameraJson(run.right)}}},
      {"marker", {{"radius_m", o.marker_radius}, {"radiance_dn", o.marker_radiance}}},
      {"grid",
       {{"min", {o.grid_min.x(), o.grid_min.y(), o.grid_min.z()}},
        {"max", {o.grid_max.x(), o.grid_max.y(), o.grid_max.z()}},
        {"count", o.grid_count}}},
      {"imaging",
       {{"noise_dn", o.imaging.noise_sigma},
        {"shot_gain", o.imaging.shot_gain},
        {"blur_px", o.imaging.defocus_sigma},
        {"supersample", o.imaging.supersample},
        {"marker_supersample", o.marker_supersample}}},
      {"rows", rows},
      {"detection", {{"rms_px", rms_px}, {"max_px", max_px}, {"pixels", detected}}},
      {"positions", positions}};
  if (auto w = stereo::WriteFileAtomically(folder / "marker_run.csv", csv); !w) return w.error();
  return stereo::WriteFileAtomically(folder / "marker_run.json", json.dump(1) + "\n");
}

}  // namespace

int RunMarkerRun(const MarkerRunArgs& args) {
  if (auto valid = args.options.Validate(); !valid) return BadInput(kTool, valid.error().message);
  std::error_code ec;
  if (fs::exists(args.out, ec) && !fs::is_directory(args.out, ec)) {
    return BadInput(kTool, args.out.string() + ": exists and is not a folder");
  }
  if (!args.overwrite && fs::is_directory(args.out, ec) && !fs::is_empty(args.out, ec)) {
    return BadInput(kTool,
                    args.out.string() + ": folder exists and is not empty (use --overwrite)");
  }
  const fs::path destination = fs::absolute(args.out).lexically_normal();
  const fs::path parent = destination.parent_path();
  if (!fs::is_directory(parent, ec)) {
    return BadInput(kTool, parent.string() + ": parent folder does not exist");
  }
  const auto run = synth::RenderMarkerRun(args.options, args.seed, args.images);
  if (!run) return BadInput(kTool, run.error().message);

  // Built beside the destination, then renamed into place.
  const fs::path building =
      parent / ("." + destination.filename().string() + ".building-" + std::to_string(::getpid()));
  fs::remove_all(building, ec);
  fs::create_directory(building, ec);
  if (ec) return BadInput(kTool, building.string() + ": cannot create folder: " + ec.message());
  int rows = 0;
  double rms_px = 0.0, max_px = 0.0;
  if (auto written = WriteRun(building, args, *run, rows, rms_px, max_px); !written) {
    fs::remove_all(building, ec);
    return BadInput(kTool, written.error().message);
  }
  if (fs::exists(destination, ec)) fs::remove_all(destination, ec);
  fs::rename(building, destination, ec);
  if (ec) {
    fs::remove_all(building, ec);
    return BadInput(kTool, destination.string() + ": cannot move the run into place");
  }
  if (!args.quiet) {
    std::printf(
        "%s: %zu marker positions, %d found in both cameras (marker_run.csv); detected pixels "
        "against the true projection of the centre: RMS %.4f px, max %.4f px\n",
        args.out.string().c_str(), run->positions.size(), rows, rms_px, max_px);
  }
  return kExitOk;
}

}  // namespace tools
