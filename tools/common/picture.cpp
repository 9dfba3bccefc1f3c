#include "picture.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/file_io.hpp"
#include "stereo/rectify.hpp"

namespace tools {
namespace {

cv::Mat ToBgr(const cv::Mat& image) {
  cv::Mat bgr;
  if (image.channels() == 1) {
    cv::cvtColor(image, bgr, cv::COLOR_GRAY2BGR);
  } else if (image.channels() == 4) {
    cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
  } else {
    bgr = image.clone();
  }
  return bgr;
}

}  // namespace

cv::Mat SideBySide(const cv::Mat& left, const cv::Mat& right, double gain) {
  cv::Mat canvas;
  cv::hconcat(ToBgr(left), ToBgr(right), canvas);
  if (gain != 1.0) canvas *= gain;
  return canvas;
}

cv::Scalar PairColour(int index) {
  cv::Mat3b hsv(1, 1, cv::Vec3b(static_cast<uchar>((index * 47) % 180), 230, 255)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

namespace {

// A box from the table up to `height` over the rectangle of `size` (x, y) about `centre` (XY)
// turned by `yaw`, drawn into both images through the segments' matrices, with its label.
void DrawBox(cv::Mat& canvas, const stereo::SceneStripes& stripes, double table_z, int width,
             const Eigen::Vector2d& centre, double yaw, const Eigen::Vector2d& size, double height,
             const cv::Scalar& colour, const std::string& label) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  std::vector<Eigen::Vector3d> corners;
  for (const double z : {table_z, table_z + height}) {
    for (const auto& [u, v] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      const double dx = u * size.x() / 2, dy = v * size.y() / 2;
      corners.emplace_back(centre.x() + c * dx - s * dy, centre.y() + s * dx + c * dy, z);
    }
  }
  for (const auto& [P, offset] : {std::pair{&stripes.P_left, 0}, {&stripes.P_right, width}}) {
    std::vector<cv::Point2f> px;
    for (const auto& corner : corners) {
      const Eigen::Vector2d p = stereo::ProjectPoint(*P, corner);
      px.emplace_back(static_cast<float>(p.x() + offset), static_cast<float>(p.y()));
    }
    for (int i = 0; i < 4; ++i) {
      for (const auto& [a, e] : {std::pair{i, (i + 1) % 4}, {i + 4, (i + 1) % 4 + 4}, {i, i + 4}}) {
        cv::line(canvas, px[a], px[e], colour, 1, cv::LINE_AA);
      }
    }
    cv::putText(canvas, label, px[4], cv::FONT_HERSHEY_SIMPLEX, 0.45, colour, 1, cv::LINE_AA);
  }
}

}  // namespace

cv::Mat PerceptionOverlay(const stereo::Scene& scene, const stereo::SceneStripes& stripes,
                          const std::vector<stereo::SegmentPair>& pairs,
                          const std::vector<stereo::Blob>& blobs) {
  const auto& left = stripes.left.segments;
  const auto& right = stripes.right.segments;
  const stereo::Rectification* r = stripes.rectification.get();
  cv::Mat canvas = SideBySide(
      r ? stereo::RectifyImage(*r, scene.stripes.left, true) : scene.stripes.left,
      r ? stereo::RectifyImage(*r, scene.stripes.right, false) : scene.stripes.right, 0.6);
  std::vector<int> left_colour(left.size(), -1), right_colour(right.size(), -1);
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    left_colour[pairs[i].left] = static_cast<int>(i);
    right_colour[pairs[i].right] = static_cast<int>(i);
  }
  auto draw = [&canvas](const stereo::StripeSegment& s, int offset, const cv::Scalar& c) {
    for (int i = 0; i + 1 < s.length(); ++i) {
      cv::line(canvas, cv::Point2f(s.x[i] + offset, float(s.y_first + i)),
               cv::Point2f(s.x[i + 1] + offset, float(s.y_first + i + 1)), c, 1, cv::LINE_AA);
    }
  };
  for (std::size_t i = 0; i < left.size(); ++i) {
    draw(left[i], 0, left_colour[i] < 0 ? cv::Scalar(110, 110, 110) : PairColour(left_colour[i]));
  }
  for (std::size_t i = 0; i < right.size(); ++i) {
    draw(right[i], scene.width,
         right_colour[i] < 0 ? cv::Scalar(110, 110, 110) : PairColour(right_colour[i]));
  }
  for (const stereo::Blob& b : blobs) {
    DrawBox(canvas, stripes, scene.table_z, scene.width, b.centroid.head<2>(), b.yaw,
            b.size.head<2>(), b.height, cv::Scalar(255, 255, 255), std::to_string(b.id));
  }
  return canvas;
}

void DrawFailures(cv::Mat& canvas, const stereo::Scene& scene, const stereo::SceneStripes& stripes,
                  const stereo::SceneTruth& truth, const std::vector<stereo::Blob>& blobs,
                  const std::vector<stereo::BlobFailure>& failures) {
  for (const stereo::BlobFailure& f : failures) {
    if (f.object >= 0 && f.object < static_cast<int>(truth.objects.size())) {
      const stereo::TruthObject& o = truth.objects[f.object];
      DrawBox(canvas, stripes, scene.table_z, scene.width, o.center.head<2>(), o.yaw,
              o.size.head<2>(), o.size.z(), cv::Scalar(60, 60, 255), o.class_name + " " + f.kind);
    } else if (f.blob >= 0 && f.blob < static_cast<int>(blobs.size())) {
      const stereo::Blob& b = blobs[f.blob];
      DrawBox(canvas, stripes, scene.table_z, scene.width, b.centroid.head<2>(), b.yaw,
              b.size.head<2>(), b.height, cv::Scalar(0, 165, 255),
              std::to_string(b.id) + " spurious");
    }
  }
}

stereo::Expected<void> WritePng(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) {
    return stereo::Unexpected(file.string() + ": cannot encode the picture as PNG");
  }
  return stereo::WriteFileAtomically(
      file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace tools
