// stereo-calib dlt: the paper's calibration from a marker run (robot-frame points and the pixel
// of the marker in each camera).
#pragma once

#include <filesystem>
#include <opencv2/core/types.hpp>

namespace tools {

struct DltRun {
  std::filesystem::path points_csv;  // rows X,Y,Z (metres),u_left,v_left,u_right,v_right
  std::filesystem::path json_out;
  std::filesystem::path cameras_out;  // optional: a stripe-scene/1 cameras block
  cv::Size image_size;                // for cameras_out
  bool quiet = false;
};

// Estimates both 3x4 matrices, reports the reprojection residuals (pixels) and the triangulation
// error of every row (millimetres in the robot frame), writes the outputs. Returns the exit code.
int RunDlt(const DltRun& run);

}  // namespace tools
