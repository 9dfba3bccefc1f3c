// laser-spot: the laser pointer's spot in every laser frame of a scene, its 3D point and the
// blob it falls on.
//
//   laser-spot datasets/samples/put-that-there --json /tmp/spots.json --overlay /tmp/spots.png
//
// JSON (../shared/DATASET.md): { "spots": [ { "t", "left", "right", "point", "blob" } ] }; a frame
// with no spot has "point": null and a "reason". Extra keys: "confidence", "on_table",
// "epipolar_error_px". The blob is the one whose fitted box (grown by 1 cm) holds the point.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "common/picture.hpp"
#include "common/tool.hpp"
#include "stereo/file_io.hpp"
#include "stereo/laser.hpp"
#include "stereo/perception.hpp"
#include "stereo/scene.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "laser-spot";
constexpr double kBlobToleranceM = 0.01;

nlohmann::json PixelJson(const std::optional<Eigen::Vector2d>& pixel) {
  if (!pixel) return nullptr;
  return {std::round(pixel->x() * 1000.0) / 1000.0, std::round(pixel->y() * 1000.0) / 1000.0};
}

// The id of the blob whose box (footprint rectangle from the table to its height, grown by the
// tolerance) holds `point`, or -1.
int BlobAt(const std::vector<stereo::Blob>& blobs, double table_z, const Eigen::Vector3d& point) {
  for (const stereo::Blob& b : blobs) {
    const double dx = point.x() - b.centroid.x(), dy = point.y() - b.centroid.y();
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    const double own_x = c * dx + s * dy, own_y = -s * dx + c * dy;
    if (std::abs(own_x) <= b.size.x() / 2 + kBlobToleranceM &&
        std::abs(own_y) <= b.size.y() / 2 + kBlobToleranceM &&
        point.z() <= table_z + b.height + kBlobToleranceM)
      return b.id;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Finds the laser spot in every laser frame of a scene and triangulates it.\n"
      "  e.g. laser-spot datasets/samples/put-that-there --json /tmp/spots.json "
      "--overlay /tmp/spots.png",
      kTool};
  fs::path scene_folder, json_out, overlay_out;
  app.add_option("scene", scene_folder, "scene folder (stripe-scene/1)")->required();
  app.add_option("--json", json_out, "write one entry per laser frame here");
  app.add_option("--overlay", overlay_out, "write the spots over the first laser-on pair here");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;
  for (const fs::path& out : {json_out, overlay_out}) {
    const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!out.empty() && !fs::is_directory(folder))
      return tools::BadInput(kTool,
                             out.string() + ": the folder " + folder.string() + " does not exist");
  }

  const auto scene = stereo::ReadScene(scene_folder);
  if (!scene) return tools::BadInput(kTool, scene.error().message);
  if (scene->laser.empty())
    return tools::BadInput(kTool, scene_folder.string() + ": the scene has no laser frames");
  // Blobs for the spot's location; a scene whose stripes give none still gets its spots.
  std::vector<stereo::Blob> blobs;
  if (const auto perception = stereo::Perceive(*scene)) {
    blobs = perception->segmentation.blobs;
  } else {
    std::printf("blobs: none (%s)\n", perception.error().message.c_str());
  }

  nlohmann::json spots = nlohmann::json::array();
  std::vector<stereo::StereoSpot> found;
  for (std::size_t f = 0; f < scene->laser.size(); ++f) {
    const stereo::LaserFrame& frame = scene->laser[f];
    auto spot = stereo::DetectSpotStereo(frame, scene->left.P, scene->right.P);
    if (!spot)
      return tools::BadInput(kTool, scene_folder.string() + ": laser[" + std::to_string(f) +
                                        "]: " + spot.error().message);
    nlohmann::json entry = {{"t", frame.t},
                            {"left", PixelJson(spot->left.pixel)},
                            {"right", PixelJson(spot->right.pixel)},
                            {"point", nullptr},
                            {"blob", nullptr}};
    if (spot->point_in_world) {
      const Eigen::Vector3d& p = *spot->point_in_world;
      entry["point"] = {p.x(), p.y(), p.z()};
      const int blob = BlobAt(blobs, scene->table_z, p);
      if (blob >= 0) entry["blob"] = blob;
      entry["on_table"] = blob < 0 && std::abs(p.z() - scene->table_z) <= kBlobToleranceM;
      entry["confidence"] = spot->confidence;
      entry["epipolar_error_px"] = spot->epipolar_error_px;
      std::printf("t %.2f: (%.4f, %.4f, %.4f) m, blob %s, confidence %.2f\n", frame.t, p.x(), p.y(),
                  p.z(), blob >= 0 ? std::to_string(blob).c_str() : "none", spot->confidence);
    } else {
      entry["reason"] = spot->reason;
      std::printf("t %.2f: no spot (%s)\n", frame.t, spot->reason.c_str());
    }
    spots.push_back(entry);
    found.push_back(std::move(*spot));
  }

  if (!json_out.empty()) {
    const nlohmann::json out = {{"spots", spots}};
    if (auto w = stereo::WriteFileAtomically(json_out, out.dump(1) + "\n"); !w)
      return tools::BadInput(kTool, w.error().message);
  }
  if (!overlay_out.empty()) {
    const auto& first = scene->laser.front().pointer_on;
    cv::Mat canvas = tools::SideBySide(first.left, first.right);
    for (const stereo::StereoSpot& s : found) {
      const cv::Scalar colour = s.point_in_world ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255);
      if (s.left.pixel)
        cv::circle(canvas, cv::Point2d(s.left.pixel->x(), s.left.pixel->y()), 8, colour, 1,
                   cv::LINE_AA);
      if (s.right.pixel)
        cv::circle(canvas, cv::Point2d(s.right.pixel->x() + scene->width, s.right.pixel->y()), 8,
                   colour, 1, cv::LINE_AA);
    }
    if (auto w = tools::WritePng(overlay_out, canvas); !w)
      return tools::BadInput(kTool, w.error().message);
  }
  return tools::kExitOk;
}
