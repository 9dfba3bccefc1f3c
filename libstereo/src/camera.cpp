// Camera models: validity checks and the projective identities built on the 3x4 matrix P.
#include "stereo/camera.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <sstream>

namespace stereo {
namespace {

// Below this ratio of smallest to largest singular value a matrix is treated as singular: a few
// thousand ulps of relative noise, far below anything a calibration produces, far above the
// rounding left in a matrix built exactly singular.
constexpr double kRankTolerance = 1e-12;

template <typename Derived>
bool AllFinite(const Eigen::MatrixBase<Derived>& m) {
  return m.array().isFinite().all();
}

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

Expected<void> ValidateCamera(const CameraModel& camera, const std::string& name) {
  const Matrix34d& P = camera.P;
  if (!AllFinite(P)) return Unexpected(name + ".P must be 12 finite numbers");

  // rank(P) = 3: all three singular values well away from zero relative to the largest.
  const Eigen::JacobiSVD<Matrix34d> svd(P);
  const Eigen::Vector3d sigma = svd.singularValues();  // descending
  if (!(sigma(0) > 0.0) || sigma(2) / sigma(0) < kRankTolerance) {
    return Unexpected(name + ".P is rank-deficient (sigma_min / sigma_max = " +
                      Number(sigma(0) > 0.0 ? sigma(2) / sigma(0) : 0.0) +
                      "): it is not a projection matrix");
  }

  // A finite camera has an invertible left block M = K R. det(M) scales with the cube of M, so
  // it is compared with ||M||^3 to make the test independent of how P happens to be scaled.
  const Eigen::Matrix3d M = P.leftCols<3>();
  const double norm = M.norm();
  if (std::abs(M.determinant()) <= kRankTolerance * norm * norm * norm) {
    return Unexpected(
        name + ".P has a singular left 3x3 block: a camera at infinity, not a finite camera");
  }

  if (camera.K && !AllFinite(*camera.K)) return Unexpected(name + ".K must be 9 finite numbers");
  if (camera.dist) {
    for (double d : *camera.dist) {
      if (!std::isfinite(d)) return Unexpected(name + ".dist must be 5 finite numbers");
    }
  }
  if (camera.R && !AllFinite(*camera.R)) return Unexpected(name + ".R must be 9 finite numbers");
  if (camera.t && !AllFinite(*camera.t)) return Unexpected(name + ".t must be 3 finite numbers");
  return {};
}

Eigen::Vector2d ProjectPoint(const Matrix34d& P, const Eigen::Vector3d& point_in_world) {
  // x = P [X; 1], pixel = (x0 / x2, x1 / x2).
  const Eigen::Vector3d x = P * point_in_world.homogeneous();
  return x.hnormalized();
}

Matrix34d ComposeProjection(const Eigen::Matrix3d& K, const Eigen::Matrix3d& camera_from_world_R,
                            const Eigen::Vector3d& camera_from_world_t) {
  Matrix34d Rt;
  Rt << camera_from_world_R, camera_from_world_t;
  return K * Rt;
}

bool HasDistortion(const CameraModel& camera) {
  if (!camera.dist) return false;
  return std::any_of(camera.dist->begin(), camera.dist->end(), [](double k) { return k != 0.0; });
}

std::optional<ScaledPair> RowAlignedPair(const Matrix34d& P_left, const Matrix34d& P_right,
                                         double tolerance) {
  const double scale_l = P_left.block<1, 3>(2, 0).norm();
  const double scale_r = P_right.block<1, 3>(2, 0).norm();
  if (!(scale_l > 0.0) || !(scale_r > 0.0)) return std::nullopt;
  ScaledPair pair{P_left / scale_l, P_right / scale_r};
  const double size = pair.left.norm();
  if ((pair.left.row(1) - pair.right.row(1)).norm() > tolerance * size ||
      (pair.left.row(2) - pair.right.row(2)).norm() > tolerance * size) {
    return std::nullopt;
  }
  return pair;
}

Eigen::Vector3d CameraCentre(const Matrix34d& P) {
  // P C = 0 for the homogeneous centre C: the right singular vector of the smallest singular
  // value (the fourth column of V, since P has only three rows).
  const Eigen::JacobiSVD<Matrix34d> svd(P, Eigen::ComputeFullV);
  const Eigen::Vector4d C = svd.matrixV().col(3);
  return C.hnormalized();
}

}  // namespace stereo
