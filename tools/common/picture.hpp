// Pictures the tools draw for a person: the two images of a pair side by side, one colour per
// matched pair, and an atomic PNG write.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>

#include "stereo/expected.hpp"

namespace tools {

// Left and right (grey or BGR) side by side as one BGR image, scaled by `gain`.
cv::Mat SideBySide(const cv::Mat& left, const cv::Mat& right, double gain = 1.0);

// A bright colour for pair `index`; golden-angle hues keep neighbouring pairs apart.
cv::Scalar PairColour(int index);

// Encodes `image` as PNG and writes FILE atomically; the message names the file.
stereo::Expected<void> WritePng(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace tools
