// Pinhole cameras with OpenCV's distortion model, and the stripe projector's planes.
#include "synth/rig.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace synth {

bool PinholeCamera::HasDistortion() const {
  for (const double k : dist) {
    if (k != 0.0) return true;
  }
  return false;
}

Ray PinholeCamera::PixelRay(double x, double y) const {
  // Normalised distorted coordinates, then OpenCV's fixed-point undistortion.
  const double xd = (x - K(0, 2) - K(0, 1) * (y - K(1, 2)) / K(1, 1)) / K(0, 0);
  const double yd = (y - K(1, 2)) / K(1, 1);
  double xu = xd, yu = yd;
  if (HasDistortion()) {
    const auto [k1, k2, p1, p2, k3] = dist;
    for (int iteration = 0; iteration < 20; ++iteration) {
      const double r2 = xu * xu + yu * yu;
      const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
      const double dx = 2.0 * p1 * xu * yu + p2 * (r2 + 2.0 * xu * xu);
      const double dy = p1 * (r2 + 2.0 * yu * yu) + 2.0 * p2 * xu * yu;
      xu = (xd - dx) / radial;
      yu = (yd - dy) / radial;
    }
  }
  const Eigen::Vector3d direction_in_camera = Eigen::Vector3d(xu, yu, 1.0).normalized();
  return {centre, camera_from_world.transpose() * direction_in_camera};
}

std::optional<Eigen::Vector2d> PinholeCamera::Project(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d q = camera_from_world * (point_in_world - centre);
  if (q.z() <= 0.0) return std::nullopt;
  double x = q.x() / q.z(), y = q.y() / q.z();
  if (HasDistortion()) {
    const auto [k1, k2, p1, p2, k3] = dist;
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double xd = x * radial + 2.0 * p1 * x * y + p2 * (r2 + 2.0 * x * x);
    const double yd = y * radial + p1 * (r2 + 2.0 * y * y) + 2.0 * p2 * x * y;
    x = xd;
    y = yd;
  }
  return Eigen::Vector2d(K(0, 0) * x + K(0, 1) * y + K(0, 2), K(1, 1) * y + K(1, 2));
}

stereo::CameraModel PinholeCamera::Model() const {
  stereo::CameraModel model;
  const Eigen::Vector3d t = -camera_from_world * centre;
  model.P = stereo::ComposeProjection(K, camera_from_world, t);
  model.K = K;
  model.dist = dist;
  model.R = camera_from_world;
  model.t = t;
  return model;
}

StripeProjector::StripeProjector(const Eigen::Vector3d& centre,
                                 const Eigen::Matrix3d& projector_from_world,
                                 const ProjectorOptions& options)
    : centre_(centre), projector_from_world_(projector_from_world), options_(options) {
  step_ = 2.0 * options.half_fov / options.stripes;
  const Eigen::Matrix3d world_from_projector = projector_from_world.transpose();
  for (int k = 0; k < options.stripes; ++k) {
    // Plane k contains the central ray d = (sin th, 0, cos th) and the image-vertical y axis
    // turned about d by tau = +-tilt: n = cos(tau) (cos th, 0, -sin th) + sin(tau) (0, 1, 0).
    const double theta = -options.half_fov + (k + 0.5) * step_;
    const double tau = (k % 2 == 0) ? options.tilt : -options.tilt;
    const Eigen::Vector3d central(std::sin(theta), 0.0, std::cos(theta));
    const Eigen::Vector3d normal(std::cos(tau) * std::cos(theta), std::sin(tau),
                                 -std::cos(tau) * std::sin(theta));
    StripePlane plane;
    plane.normal = world_from_projector * normal;
    plane.d = -plane.normal.dot(centre);
    plane.along = world_from_projector * central.cross(normal).normalized();
    if (plane.along.dot(world_from_projector * Eigen::Vector3d::UnitY()) < 0.0) {
      plane.along = -plane.along;
    }
    planes_.push_back(plane);
  }
}

double StripeProjector::SignedSine(int k, const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d v = point_in_world - centre_;
  return planes_[k].normal.dot(v) / v.norm();
}

int StripeProjector::NominalStripe(const Eigen::Vector3d& point_in_world) const {
  const Eigen::Vector3d q = projector_from_world_ * (point_in_world - centre_);
  const double theta = std::atan2(q.x(), q.z());
  return static_cast<int>(std::floor((theta + options_.half_fov) / step_));
}

double StripeProjector::Profile(const Eigen::Vector3d& point_in_world) const {
  const int nominal = NominalStripe(point_in_world);
  const double inv_two_sigma2 = 1.0 / (2.0 * options_.sigma * options_.sigma);
  double sum = 0.0;
  for (int k = nominal - 2; k <= nominal + 2; ++k) {
    if (k < 0 || k >= count()) continue;
    const double s = SignedSine(k, point_in_world);
    sum += std::exp(-s * s * inv_two_sigma2);
  }
  return std::min(sum, 1.0);
}

namespace {

// Rows: camera x (right), y (down), z (forward) in world coordinates.
Eigen::Matrix3d CameraFromWorld(const Eigen::Vector3d& forward, const Eigen::Vector3d& down_hint) {
  const Eigen::Vector3d z = forward.normalized();
  const Eigen::Vector3d x = down_hint.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x.transpose();
  r.row(1) = y.transpose();
  r.row(2) = z.transpose();
  return r;
}

}  // namespace

Rig MakeRig(const RigOptions& options, double table_z) {
  const Eigen::Vector3d rig_centre(options.rig_x, 0.0, table_z + options.height_above_table);
  const Eigen::Vector3d forward(std::cos(options.tilt), 0.0, -std::sin(options.tilt));
  const Eigen::Vector3d down(-std::sin(options.tilt), 0.0, -std::cos(options.tilt));
  const Eigen::Matrix3d rig_from_world = CameraFromWorld(forward, down);
  const Eigen::Vector3d right_axis = rig_from_world.row(0).transpose();

  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  K(0, 0) = K(1, 1) = options.focal_px;
  K(0, 2) = (options.width - 1) / 2.0;  // pixel (0, 0) is the top-left pixel's centre
  K(1, 2) = (options.height - 1) / 2.0;

  Rig rig;
  for (PinholeCamera* camera : {&rig.left, &rig.right}) {
    camera->width = options.width;
    camera->height = options.height;
    camera->K = K;
    camera->dist = options.distortion;
    camera->camera_from_world = rig_from_world;
  }
  rig.left.centre = rig_centre - 0.5 * options.baseline * right_axis;
  rig.right.centre = rig_centre + 0.5 * options.baseline * right_axis;
  if (options.general) {
    const double v = std::tan(options.vergence);
    rig.left.camera_from_world = CameraFromWorld(forward + v * right_axis, down);
    Eigen::Matrix3d right = CameraFromWorld(forward - v * right_axis, down);
    const Eigen::Matrix3d roll =
        Eigen::AngleAxisd(options.roll, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    rig.right.camera_from_world = roll * right;
    rig.right.centre += options.vertical_offset * (-down);
  }
  rig.projector_centre =
      rig_centre - options.projector_up * down + options.projector_right * right_axis;
  rig.projector_from_world = rig_from_world;
  return rig;
}

}  // namespace synth
