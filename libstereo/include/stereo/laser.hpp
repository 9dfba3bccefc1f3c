// The laser pointer: the spot in one camera's laser-off / laser-on pair, and its 3D point from
// both cameras.
//
// One camera (DetectSpot): the difference d = on - g * dilate(off) of the laser's channel (red
// for colour images), where g is a global gain between the frames (the median of on / off over
// well-exposed pixels: lamp flicker, auto-exposure) and the 3x3 dilation of the off frame
// absorbs a small head movement between the frames (an edge that moves by a pixel gives no
// positive difference). The threshold adapts to the noise: median(d) + k * 1.4826 * MAD(d)
// (never below a floor). Connected components of d > threshold are the candidates; a candidate
// is a spot when its area, compactness (area over the disc of its bounding box's larger side)
// and peak contrast pass. Exactly one spot: its sub-pixel centre is the centroid of the
// difference weighted by d - threshold / 2 over the spot's pixels grown by one. None, two or
// more, or only weak candidates: no detection with the reason.
//
// Stereo (DetectSpotStereo): a spot in both cameras, the epipolar check (the distance of the
// right spot to the left spot's epipolar line, from the fundamental matrix of the two P), then
// TriangulatePoint. Pixel (0, 0) is the centre of the top-left pixel; world = robot base frame,
// metres (docs/conventions.md).
#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"
#include "stereo/scene.hpp"

namespace stereo {

struct SpotOptions {
  int colour_channel = 2;              // channel of a colour (BGR) image: the red laser
  double threshold_mads = 8.0;         // threshold = median + k * sigma, sigma = 1.4826 MAD
  double min_threshold_dn = 6.0;       // floor of the threshold (a noise-free image has MAD 0)
  double min_peak_contrast_dn = 25.0;  // a spot's peak difference must reach this
  double min_peak_snr = 12.0;          // ... and this many noise sigmas
  int min_area_px = 3;
  int max_area_px = 2500;
  double min_compactness = 0.35;    // area / (pi (max(w, h) / 2)^2): a disc ~0.8, a line ~0
  double gain_min_level_dn = 20.0;  // pixels used for the gain: (off + on) / 2 >= level
  bool tolerate_shift = true;       // subtract the 3x3 dilation of the off frame

  // An Error naming the first field out of range.
  Expected<void> Validate() const;
};

// One camera's result. `pixel` is set only when exactly one spot was found; otherwise `reason`
// says why not ("no spot: ...", "two spots: ...", "spot too weak: ...").
struct SpotDetection {
  std::optional<Eigen::Vector2d> pixel;  // sub-pixel centre, pixels
  std::string reason;                    // empty when found
  double confidence = 0.0;               // 0..1: peak SNR and compactness
  double peak_contrast_dn = 0.0;         // the strongest candidate's peak difference
  int area_px = 0;
  int candidates = 0;         // components above the threshold
  double gain = 1.0;          // on / off, estimated
  double noise_dn = 0.0;      // 1.4826 MAD of the difference
  double threshold_dn = 0.0;  // the adaptive threshold used
};

// Finds the laser spot in one camera's pair. `off` and `on`: the same size, 8-bit, 1 or 3
// channels alike. Bad input (empty, sizes or types that differ, not 8-bit) is an Error; a
// missing or ambiguous spot is a SpotDetection without pixel and with its reason.
Expected<SpotDetection> DetectSpot(const cv::Mat& off, const cv::Mat& on,
                                   const SpotOptions& options = {});

struct StereoSpotOptions {
  SpotOptions spot;
  double epipolar_tolerance_px = 2.0;  // right spot's distance to the left spot's epipolar line
  bool refine = true;                  // Gauss-Newton after the linear triangulation
};

struct StereoSpot {
  SpotDetection left;
  SpotDetection right;
  std::optional<Eigen::Vector3d> point_in_world;  // set only when both spots agree
  std::string reason;                             // empty when point_in_world is set
  double epipolar_error_px = 0.0;
  double reprojection_error_px = 0.0;
  double confidence = 0.0;  // the smaller of the two cameras'
};

// The distance (pixels) of `pixel_right` to the epipolar line of `pixel_left` in the right
// image, from the fundamental matrix F = [e_r]x P_right pinv(P_left).
double EpipolarDistance(const Matrix34d& P_left, const Eigen::Vector2d& pixel_left,
                        const Matrix34d& P_right, const Eigen::Vector2d& pixel_right);

// The spot of one laser frame in both cameras and its 3D point. An Error for bad images in
// either camera; a spot missing in either, an epipolar mismatch or a degenerate triangulation is
// a StereoSpot without point and with its reason ("left: no spot: ...", "epipolar: ...").
Expected<StereoSpot> DetectSpotStereo(const LaserFrame& frame, const Matrix34d& P_left,
                                      const Matrix34d& P_right,
                                      const StereoSpotOptions& options = {});

}  // namespace stereo
