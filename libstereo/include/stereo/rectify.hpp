// Rectification of a stereo pair whose rows are not epipolar lines (cameras turned toward each
// other, rolled, offset vertically) or whose lenses distort: both images are resampled so that
// the pair becomes the parallel rig the matcher needs (docs/conventions.md), with OpenCV's
// stereoRectify and remap.
//
// The cameras' K, R, t (and dist) are used when the scene gives them; otherwise they are read
// off P (a pinhole camera without distortion). The rectified matrices map world points to the
// rectified pixels, so triangulation in rectified pixels gives world points directly. The
// remap tables also take a rectified pixel back to the original image, which the scoring needs
// (the renderer's truth describes the original images).
#pragma once

#include <memory>
#include <opencv2/core/mat.hpp>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"
#include "stereo/scene.hpp"

namespace stereo {

// True when rows are already epipolar lines: P_right equals P_left but for its first row (up to
// scale), the right camera lies along +x, and neither camera has lens distortion.
bool IsRectified(const Scene& scene);

struct Rectification {
  Matrix34d P_left = Matrix34d::Zero();  // world -> rectified left pixels
  Matrix34d P_right = Matrix34d::Zero();
  // For each rectified pixel, where it lies in the original image (CV_32FC1, image size).
  cv::Mat left_x, left_y, right_x, right_y;
  // The original pixel of rectified pixel (x, y), by bilinear interpolation in the tables.
  cv::Point2d LeftOriginal(double x, double y) const;
  cv::Point2d RightOriginal(double x, double y) const;
};

// The rectification of the scene's rig. Errors: cameras that cannot be rectified (coincident
// centres, non-finite parameters).
Expected<Rectification> ComputeRectification(const Scene& scene);

// The image resampled into the rectified frame (bilinear); `left` picks the table.
cv::Mat RectifyImage(const Rectification& r, const cv::Mat& image, bool left);

}  // namespace stereo
