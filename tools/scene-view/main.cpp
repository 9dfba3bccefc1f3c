// scene-view: reads a stripe-scene/1 folder, prints what it holds, and draws it for a person.
//
//   scene-view datasets/samples/put-that-there --png /tmp/ptt.png
//
// The picture: the left and right stripe images side by side; where truth.json exists, its
// stripe segments (a true pair in one colour on both sides), object ids and laser spots.
#include <cstdio>
#include <filesystem>
#include <map>
#include <opencv2/imgproc.hpp>

#include "common/picture.hpp"
#include "common/tool.hpp"
#include "stereo/file_io.hpp"
#include "stereo/scene.hpp"
#include "stereo/truth.hpp"

namespace fs = std::filesystem;

namespace {

constexpr const char* kTool = "scene-view";

void DrawSegment(cv::Mat& canvas, const stereo::TruthSegment& s, int x_offset,
                 const cv::Scalar& colour) {
  for (std::size_t i = 0; i < s.x.size(); ++i) {
    const int x = static_cast<int>(std::lround(s.x[i])) + x_offset;
    const int y = s.y_first + static_cast<int>(i);
    if (y >= 0 && y < canvas.rows && x >= 0 && x < canvas.cols) {
      canvas.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(colour[0]), static_cast<uchar>(colour[1]),
                    static_cast<uchar>(colour[2]));
    }
  }
}

cv::Mat Draw(const stereo::Scene& scene, const stereo::SceneTruth* truth) {
  cv::Mat canvas = tools::SideBySide(scene.stripes.left, scene.stripes.right);
  if (truth == nullptr) return canvas;
  const int w = scene.width;
  std::map<int, int> left_pair, right_pair;
  for (std::size_t i = 0; i < truth->pairs.size(); ++i) {
    left_pair[truth->pairs[i].left] = static_cast<int>(i);
    right_pair[truth->pairs[i].right] = static_cast<int>(i);
  }
  const cv::Scalar unpaired(90, 90, 90);
  for (const auto& s : truth->segments_left) {
    const auto it = left_pair.find(s.id);
    DrawSegment(canvas, s, 0, it == left_pair.end() ? unpaired : tools::PairColour(it->second));
  }
  for (const auto& s : truth->segments_right) {
    const auto it = right_pair.find(s.id);
    DrawSegment(canvas, s, w, it == right_pair.end() ? unpaired : tools::PairColour(it->second));
  }
  for (const auto& spot : truth->laser) {
    if (spot.left)
      cv::circle(canvas, {int(spot.left->x()), int(spot.left->y())}, 6, {0, 0, 255}, 1);
    if (spot.right)
      cv::circle(canvas, {int(spot.right->x()) + w, int(spot.right->y())}, 6, {0, 0, 255}, 1);
  }
  cv::putText(canvas, "left", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1);
  cv::putText(canvas, "right", {w + 8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {255, 255, 255}, 1);
  return canvas;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Prints a stripe-scene/1 folder's contents and draws it with its truth.\n"
      "  e.g. scene-view datasets/samples/put-that-there --png /tmp/ptt.png",
      kTool};
  fs::path folder, png;
  app.add_option("scene", folder, "scene folder")->required();
  app.add_option("--png", png, "write the picture here");
  if (const int code = tools::Parse(app, argc, argv); code >= 0) return code;

  auto scene = stereo::ReadScene(folder);
  if (!scene) return tools::BadInput(kTool, scene.error().message);
  std::optional<stereo::SceneTruth> truth;
  if (fs::exists(folder / "truth.json")) {
    auto read = stereo::ReadTruth(folder / "truth.json");
    if (!read) return tools::BadInput(kTool, read.error().message);
    truth = std::move(*read);
  }
  std::printf("scene %s: %dx%d, table z = %.3f m, %s ambient, %zu laser frames\n",
              folder.string().c_str(), scene->width, scene->height, scene->table_z,
              scene->ambient ? "with" : "no", scene->laser.size());
  const Eigen::Vector3d cl = stereo::CameraCentre(scene->left.P);
  const Eigen::Vector3d cr = stereo::CameraCentre(scene->right.P);
  std::printf("cameras: left at (%.3f, %.3f, %.3f), right at (%.3f, %.3f, %.3f), baseline %.3f m\n",
              cl.x(), cl.y(), cl.z(), cr.x(), cr.y(), cr.z(), (cr - cl).norm());
  if (truth) {
    for (const auto& o : truth->objects) {
      std::printf(
          "object %d: %-5s at (%.3f, %.3f, %.3f), yaw %+.2f rad, size %.3f x %.3f x %.3f m\n", o.id,
          o.class_name.c_str(), o.center.x(), o.center.y(), o.center.z(), o.yaw, o.size.x(),
          o.size.y(), o.size.z());
    }
    for (const auto& l : truth->laser) {
      if (l.point) {
        std::printf("laser t=%.2f s: (%.3f, %.3f, %.3f) on %s%s\n", l.t, l.point->x(), l.point->y(),
                    l.point->z(),
                    l.object == 0 ? "the table" : ("object " + std::to_string(l.object)).c_str(),
                    (l.left && l.right) ? "" : " (not seen by both cameras)");
      } else {
        std::printf("laser t=%.2f s: the pointer hits nothing\n", l.t);
      }
    }
    std::printf("truth: %zu left and %zu right stripe segments, %zu true pairs\n",
                truth->segments_left.size(), truth->segments_right.size(), truth->pairs.size());
  }
  if (!png.empty()) {
    if (auto written = tools::WritePng(png, Draw(*scene, truth ? &*truth : nullptr)); !written) {
      return tools::BadInput(kTool, written.error().message);
    }
    std::printf("picture: %s\n", png.string().c_str());
  }
  return tools::kExitOk;
}
