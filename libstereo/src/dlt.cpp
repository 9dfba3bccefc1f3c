// The normalised DLT, its degeneracy checks, and the RQ decomposition of a 3x4 matrix.
#include "stereo/dlt.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <numeric>

#include "calibrate_internal.hpp"

namespace stereo {
namespace {

constexpr const char* kDegenerate = "degenerate configuration: ";

// Below this ratio of the smallest to the largest spread of the normalised points (or singular
// values of the DLT system) the configuration does not determine P: far above rounding, far
// below any real spread of marker positions.
constexpr double kFlatTolerance = 1e-8;

// Hartley's similarity: centroid to the origin, mean distance from it sqrt(D).
template <int D>
Eigen::Matrix<double, D + 1, D + 1> Normalisation(
    const std::vector<Eigen::Matrix<double, D, 1>>& x) {
  Eigen::Matrix<double, D, 1> centroid = Eigen::Matrix<double, D, 1>::Zero();
  for (const auto& p : x) centroid += p;
  centroid /= static_cast<double>(x.size());
  double mean = 0.0;
  for (const auto& p : x) mean += (p - centroid).norm();
  mean /= static_cast<double>(x.size());
  const double s = mean > 0.0 ? std::sqrt(double(D)) / mean : 1.0;
  Eigen::Matrix<double, D + 1, D + 1> T = Eigen::Matrix<double, D + 1, D + 1>::Identity();
  T.template topLeftCorner<D, D>() *= s;
  T.template topRightCorner<D, 1>() = -s * centroid;
  return T;
}

// The first reason the correspondences cannot determine P, or empty.
std::string Degeneracy(std::span<const Eigen::Vector3d> X, std::span<const Eigen::Vector2d> x) {
  if (X.size() != x.size()) {
    return std::to_string(X.size()) + " points but " + std::to_string(x.size()) + " pixels";
  }
  if (X.size() < 6) {
    return std::to_string(X.size()) + " correspondences; at least 6 non-coplanar are needed";
  }
  for (std::size_t i = 0; i < X.size(); ++i) {
    if (!X[i].allFinite() || !x[i].allFinite()) {
      return "correspondence " + std::to_string(i) + " is not finite";
    }
  }
  // Coincident points: sorted by x, neighbours within a millionth of a millimetre per metre.
  std::vector<std::size_t> order(X.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(X[a].data(), X[a].data() + 3, X[b].data(), X[b].data() + 3);
  });
  double scale = 0.0;
  for (const auto& p : X) scale = std::max(scale, p.cwiseAbs().maxCoeff());
  for (std::size_t k = 1; k < order.size(); ++k) {
    if ((X[order[k]] - X[order[k - 1]]).norm() <= 1e-9 * std::max(scale, 1.0)) {
      return "points " + std::to_string(std::min(order[k], order[k - 1])) + " and " +
             std::to_string(std::max(order[k], order[k - 1])) + " coincide";
    }
  }
  // Coplanar (or collinear) points: the scatter matrix has a vanishing eigenvalue.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : X) centroid += p;
  centroid /= static_cast<double>(X.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : X) scatter += (p - centroid) * (p - centroid).transpose();
  const Eigen::Vector3d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter).eigenvalues();
  if (!(spread(2) > 0.0) || spread(0) < kFlatTolerance * spread(2)) {
    return "the points lie on one plane or line (a 3x4 matrix needs points off any plane)";
  }
  return {};
}

}  // namespace

Expected<ProjectionEstimate> EstimateProjection(std::span<const Eigen::Vector3d> points_in_world,
                                                std::span<const Eigen::Vector2d> pixels,
                                                const ProjectionOptions& options) {
  if (const std::string why = Degeneracy(points_in_world, pixels); !why.empty()) {
    return Unexpected(kDegenerate + why);
  }
  const std::vector<Eigen::Vector3d> X(points_in_world.begin(), points_in_world.end());
  const std::vector<Eigen::Vector2d> x(pixels.begin(), pixels.end());
  const Eigen::Matrix4d T3 = Normalisation<3>(X);
  const Eigen::Matrix3d T2 = Normalisation<2>(x);

  // Each correspondence gives two rows of A p = 0 (p: P's rows stacked):
  //   [ X^T   0^T  -u X^T ]
  //   [ 0^T   X^T  -v X^T ]   with X and (u, v) normalised.
  const Eigen::Index n = static_cast<Eigen::Index>(X.size());
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * n, 12);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::RowVector4d Xn = (T3 * X[i].homogeneous()).transpose();
    const Eigen::Vector3d xn = T2 * x[i].homogeneous();
    A.block<1, 4>(2 * i, 0) = Xn;
    A.block<1, 4>(2 * i, 8) = -xn.x() * Xn;
    A.block<1, 4>(2 * i + 1, 4) = Xn;
    A.block<1, 4>(2 * i + 1, 8) = -xn.y() * Xn;
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  // 2n >= 12 rows: twelve singular values, descending (fixed size, so no bounds to check).
  const Eigen::Matrix<double, 12, 1> sigma = svd.singularValues();
  // A unique solution needs a one-dimensional null space: the second smallest singular value
  // well away from zero.
  if (sigma(10) < kFlatTolerance * sigma(0)) {
    return Unexpected(std::string(kDegenerate) +
                      "the correspondences admit more than one 3x4 matrix (points and camera on "
                      "a twisted cubic, or too few independent points)");
  }
  const Eigen::Matrix<double, 12, 1> p = svd.matrixV().col(11);
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> Pn;
  for (int r = 0; r < 3; ++r) Pn.row(r) = p.segment<4>(4 * r).transpose();
  Matrix34d P = T2.inverse() * Matrix34d(Pn) * T3;

  if (options.refine) {
    std::array<double, 12> row_major;
    Eigen::Map<Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(row_major.data()) = P / P.norm();
    if (auto refined = internal::RefineProjectionMatrix(row_major, X, x); !refined) {
      return refined.error();
    }
    P = Eigen::Map<const Eigen::Matrix<double, 3, 4, Eigen::RowMajor>>(row_major.data());
  }

  // Scale: unit third row of the left block, points in front of the camera (positive depth).
  const double norm = P.block<1, 3>(2, 0).norm();
  if (!(norm > 0.0) || !P.allFinite()) {
    return Unexpected(std::string(kDegenerate) + "the estimated matrix is not a finite camera");
  }
  P /= norm;
  int in_front = 0;
  for (const auto& point : X) in_front += (P.row(2).dot(point.homogeneous()) > 0.0) ? 1 : -1;
  if (in_front < 0) P = -P;
  if (std::abs(P.leftCols<3>().determinant()) < 1e-12 * std::pow(P.leftCols<3>().norm(), 3)) {
    return Unexpected(std::string(kDegenerate) + "the estimated matrix has a singular left block");
  }

  ProjectionEstimate estimate;
  estimate.P = P;
  double squared = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r = (x[i] - ProjectPoint(P, X[i])).norm();
    estimate.residual_px.push_back(r);
    squared += r * r;
    estimate.max_px = std::max(estimate.max_px, r);
  }
  estimate.rms_px = std::sqrt(squared / static_cast<double>(n));
  return estimate;
}

Expected<ProjectionDecomposition> DecomposeProjection(const Matrix34d& P_input) {
  Matrix34d P = P_input;
  Eigen::Matrix3d M = P.leftCols<3>();
  if (!P.allFinite() || std::abs(M.determinant()) <= 1e-12 * std::pow(M.norm(), 3)) {
    return Unexpected("the 3x4 matrix has a singular left block: not a finite camera");
  }
  if (M.determinant() < 0.0) {  // P and -P are one camera; R needs det +1
    P = -P;
    M = -M;
  }
  // RQ by a QR of the reversed transpose: with E the reversal permutation,
  // (E M)^T = Q U  =>  M = (E U^T E)(E Q^T), E U^T E upper triangular, E Q^T orthogonal.
  Eigen::Matrix3d E;
  E << 0, 0, 1, 0, 1, 0, 1, 0, 0;
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr((E * M).transpose());
  const Eigen::Matrix3d Q = qr.householderQ();
  const Eigen::Matrix3d U = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d K = E * U.transpose() * E;
  Eigen::Matrix3d R = E * Q.transpose();
  // A positive diagonal of K: K D and D R with D = diag(sign K_ii), D^2 = I.
  const Eigen::Vector3d signs = K.diagonal().array().sign();
  K = K * signs.asDiagonal();
  R = signs.asDiagonal() * R;
  ProjectionDecomposition d;
  d.t = K.inverse() * P.col(3);
  d.K = K / K(2, 2);
  d.R = R;
  return d;
}

}  // namespace stereo
