// The renderer's stereo rig and stripe projector.
//
// Two pinhole cameras displaced horizontally with parallel optical axes, as in the paper
// ("Geometric constraints"), looking down at the table; optionally with lens distortion, or a
// general non-parallel rig (vergence, roll, a vertical offset). Between them a projector of N
// stripe planes whose images are nearly vertical, neighbouring stripes tilted by small angles of
// alternating sign. Camera frame: x right, y down, z forward (OpenCV). Pixel (0, 0) is the
// centre of the top-left pixel (docs/conventions.md). Metres, radians.
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "stereo/camera.hpp"
#include "synth/shapes.hpp"

namespace synth {

struct PinholeCamera {
  int width = 640;
  int height = 486;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  stereo::Distortion dist{};  // k1 k2 p1 p2 k3; all zero: none
  Eigen::Matrix3d camera_from_world = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // world

  bool HasDistortion() const;
  // The world ray through pixel (x, y) of the (distorted) image.
  Ray PixelRay(double x, double y) const;
  // The (distorted) pixel of a world point; nothing when the point is behind the camera.
  std::optional<Eigen::Vector2d> Project(const Eigen::Vector3d& point_in_world) const;
  // P = K [R | t], with K, dist, R, t filled in.
  stereo::CameraModel Model() const;
};

struct RigOptions {
  int width = 640;
  int height = 486;
  double focal_px = 700.0;
  double baseline = 0.12;            // metres between the camera centres
  double height_above_table = 0.75;  // rig centre, metres
  double rig_x = -0.25;              // world X of the rig centre (the table spans X > 0)
  double tilt = 0.7854;              // optical axes below the horizontal, radians (45 degrees)
  stereo::Distortion distortion{};   // both cameras
  bool general = false;              // a non-parallel rig:
  double vergence = 0.04;            //   each camera turned toward the other, radians
  double roll = 0.015;               //   the right camera rolled about its axis, radians
  double vertical_offset = 0.008;    //   the right camera raised, metres
  double projector_up = 0.03;        // projector centre above the rig centre, metres
  double projector_right = 0.0;      // projector centre along the baseline from the rig centre, m
};

struct ProjectorOptions {
  int stripes = 40;
  double half_fov = 0.44;  // horizontal half-angle the stripes cover, radians
  double tilt = 0.015;     // tilt of each stripe plane, alternating in sign, radians
  double sigma = 0.0015;   // angular standard deviation of a stripe's profile, radians
};

// One stripe plane through the projector centre: n . x + d = 0, n unit. `along` is the in-plane
// direction that runs down the stripe in the image.
struct StripePlane {
  Eigen::Vector3d normal;
  double d = 0.0;
  Eigen::Vector3d along;
};

class StripeProjector {
 public:
  StripeProjector(const Eigen::Vector3d& centre, const Eigen::Matrix3d& projector_from_world,
                  const ProjectorOptions& options);

  int count() const { return static_cast<int>(planes_.size()); }
  const Eigen::Vector3d& centre() const { return centre_; }
  const StripePlane& plane(int k) const { return planes_[k]; }

  // Sine of the signed angle between (point - centre) and stripe plane k.
  double SignedSine(int k, const Eigen::Vector3d& point_in_world) const;
  // The stripe whose untilted plane is nearest in angle (may lie outside 0..count-1).
  int NominalStripe(const Eigen::Vector3d& point_in_world) const;
  // Relative irradiance, 0..1: the sum of the Gaussian profiles of the nearby stripes.
  double Profile(const Eigen::Vector3d& point_in_world) const;

 private:
  Eigen::Vector3d centre_;
  Eigen::Matrix3d projector_from_world_;
  ProjectorOptions options_;
  double step_ = 0.0;
  std::vector<StripePlane> planes_;
};

struct Rig {
  PinholeCamera left;
  PinholeCamera right;
  Eigen::Vector3d projector_centre;
  Eigen::Matrix3d projector_from_world;
};

Rig MakeRig(const RigOptions& options, double table_z);

}  // namespace synth
