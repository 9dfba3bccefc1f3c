// A rendered marker run: the input of the paper's DLT calibration, made by the renderer so that
// the calibration loop is closed on rendered data (issue 4).
//
// Paper, "Vision system: coordinate transfer": the arm moves a marker through known positions in
// the robot frame and each camera's 3x4 matrix is estimated from the marker's pixels. Here the
// marker is a small sphere of even brightness (an LED on the gripper; the arm itself is not
// drawn) moved through a grid of positions above the table. Each position is rendered in both
// cameras of the renderer's rig (MakeRig, the cameras of every rendered scene) with the sensor
// model of RenderScene (supersampled rays, defocus blur, read and shot noise, 8 bits), and the
// marker is found in each image by DetectMarker, from the pixels alone. The rows
// X, Y, Z, u_left, v_left, u_right, v_right are what `stereo-calib dlt --points` reads.
//
// Conventions as rig.hpp: world = robot base frame, metres, Z up; pixel (0, 0) is the centre of
// the top-left pixel.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"
#include "synth/render.hpp"
#include "synth/rig.hpp"

namespace synth {

struct MarkerRunOptions {
  RigOptions rig;          // the cameras (the renderer's rig)
  ImagingOptions imaging;  // the sensor: noise, shot noise, blur; supersample of the table
  double table_z = 0.0;
  double table_albedo = 0.45;
  // The grid of marker centres, robot frame (metres): `grid_count` positions per axis from
  // grid_min to grid_max (a count of 1 puts the positions at grid_min).
  Eigen::Vector3d grid_min = Eigen::Vector3d(0.35, -0.15, 0.05);
  Eigen::Vector3d grid_max = Eigen::Vector3d(0.65, 0.15, 0.25);
  std::array<int, 3> grid_count = {4, 4, 3};
  double marker_radius = 0.005;    // metres
  double marker_radiance = 220.0;  // DN, even over the marker's image (an emitter)
  int marker_supersample = 8;      // S x S rays per pixel near the marker

  // Refuses counts below 1 or above 50 per axis, a grid_max below grid_min, a marker radius
  // outside (0, 0.05] m, a radiance outside (0, 255], a supersample outside 1..16, or a grid
  // point within a marker radius of the table.
  stereo::Expected<void> Validate() const;
};

struct MarkerPosition {
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();  // the marker's centre
  // The centre's pixel through each camera (with its lens distortion), and nothing where the
  // centre is behind the camera.
  std::optional<Eigen::Vector2d> left_truth, right_truth;
  // Where DetectMarker found the marker, or why it did not.
  stereo::Expected<Eigen::Vector2d> left = stereo::Unexpected("not rendered");
  stereo::Expected<Eigen::Vector2d> right = stereo::Unexpected("not rendered");
  cv::Mat1b left_image, right_image;  // empty unless the images were kept
};

struct MarkerRun {
  int width = 0;
  int height = 0;
  stereo::CameraModel left, right;  // the truth: P = K [R | t] (and dist) of each camera
  std::vector<MarkerPosition> positions;
};

// Renders the run: every grid position in both cameras, x fastest, then y, then z. Deterministic
// in `seed` (the sensor noise) and the options. `keep_images` keeps each rendered image.
stereo::Expected<MarkerRun> RenderMarkerRun(const MarkerRunOptions& options, std::uint64_t seed,
                                            bool keep_images);

// The marker in a grey image: the brightest spot after a 3 x 3 smoothing, its extent where the
// smoothed image is above halfway between the spot's peak and the image median, a window of that
// extent grown by half its size (at least 4 pixels) a side, the background as the least-squares
// plane through the window's border pixels (smooth shading does not shift the result), and the
// centroid of (image - background) over the window (negative weights kept, so that zero-mean noise
// does not pull the centroid toward the window's centre). Errors: the spot is less than
// `min_contrast` DN above the image median or its background (no marker), or its window leaves the
// image.
stereo::Expected<Eigen::Vector2d> DetectMarker(const cv::Mat1b& image, double min_contrast = 40.0);

}  // namespace synth
