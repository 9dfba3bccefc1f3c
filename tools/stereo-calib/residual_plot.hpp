// stereo-calib's residual plot: for a person to see where a calibration fits badly.
#pragma once

#include <opencv2/core/mat.hpp>
#include <vector>

#include "stereo/calibrate.hpp"

namespace tools {

// One panel per camera (the first view's image, dimmed, for orientation) with every corner's
// residual vector drawn from the corner, magnified (the factor is written on the panel), one
// colour per view, rejected views in red and rejected corners ringed in red; below, a bar chart of
// the views' RMS (left and right camera), the median and the rejection limit when there is one.
// `backgrounds` holds one image per camera (grey or colour, the calibration's image size).
cv::Mat ResidualPlot(const stereo::Calibration& calibration,
                     const std::vector<cv::Mat>& backgrounds, double reject_factor);

}  // namespace tools
