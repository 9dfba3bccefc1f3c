#include "picture.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string_view>
#include <vector>

#include "stereo/file_io.hpp"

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

stereo::Expected<void> WritePng(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", image, bytes)) {
    return stereo::Unexpected(file.string() + ": cannot encode the picture as PNG");
  }
  return stereo::WriteFileAtomically(
      file, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace tools
