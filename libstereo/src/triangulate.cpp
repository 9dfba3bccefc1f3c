// Linear triangulation by the normal equations of the 4x3 system (a 3x3 solve per point, no
// SVD), with an optional Gauss-Newton refinement of the reprojection error; for the rows of a
// rectified pair, the same linear solution through one 4x4 reprojection matrix.
#include "stereo/triangulate.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <optional>

namespace stereo {
#if defined(HMI_STRIPE_SCAN_AVX2)
namespace triangulate_internal {
// triangulate_avx2.cpp: the points of rows 0 .. 4 floor(n / 4) - 1 of the loop below into
// out (three doubles a point, no checks); returns how many.
int ReprojectRowsAvx2(const double* Q, const float* lx, const float* rx, int y0, int n,
                      double* out);
}  // namespace triangulate_internal
#endif
namespace {

// Residuals (pixels) of X in both cameras, and their Jacobian (4x3).
bool Reproject(const Matrix34d& P, const Eigen::Vector2d& pixel, const Eigen::Vector3d& X,
               Eigen::Ref<Eigen::Vector2d> residual, Eigen::Ref<Eigen::Matrix<double, 2, 3>> J) {
  const Eigen::Vector3d h = P.leftCols<3>() * X + P.col(3);
  if (!(h.z() > 0.0)) return false;
  const double w = h.z();
  residual = h.head<2>() / w - pixel;
  // d(h_i / w)/dX = (P_i - (h_i / w) P_3) / w.
  J.row(0) = (P.block<1, 3>(0, 0) - (h.x() / w) * P.block<1, 3>(2, 0)) / w;
  J.row(1) = (P.block<1, 3>(1, 0) - (h.y() / w) * P.block<1, 3>(2, 0)) / w;
  return true;
}

// For a rectified pair (the right matrix equal to the left one but for its first row, once both
// are scaled alike) a pixel pair on one row, (x, y) and (x - d, y), is the world point
// Q (x, y, d, 1) in homogeneous coordinates, where Q inverts the rows (P_l0, P_l1, P_l0 - P_r0,
// P_l2): three equations for three unknowns, met exactly, so it is the linear solution itself at
// a 4x4 product per point. Empty when the pair is not rectified or Q does not exist.
struct Reprojection {
  Eigen::Matrix4d Q;
  Eigen::Vector4d depth_row;  // P_l2: a point is in front of the cameras when depth_row . X > 0
};

std::optional<Reprojection> RectifiedReprojection(const Matrix34d& P_left,
                                                  const Matrix34d& P_right) {
  const auto pair = RowAlignedPair(P_left, P_right, 1e-9);
  if (!pair) return std::nullopt;
  const Matrix34d& L = pair->left;
  const Matrix34d& R = pair->right;
  Eigen::Matrix4d H;
  H.row(0) = L.row(0);
  H.row(1) = L.row(1);
  H.row(2) = L.row(0) - R.row(0);
  H.row(3) = L.row(2);
  const Eigen::FullPivLU<Eigen::Matrix4d> lu(H);
  if (!lu.isInvertible()) return std::nullopt;
  return Reprojection{lu.inverse(), L.row(2).transpose()};
}

}  // namespace

Expected<TriangulatedPoint> TriangulatePoint(const Matrix34d& P_left,
                                             const Eigen::Vector2d& pixel_left,
                                             const Matrix34d& P_right,
                                             const Eigen::Vector2d& pixel_right, bool refine) {
  Eigen::Matrix<double, 4, 4> a;
  a.row(0) = pixel_left.x() * P_left.row(2) - P_left.row(0);
  a.row(1) = pixel_left.y() * P_left.row(2) - P_left.row(1);
  a.row(2) = pixel_right.x() * P_right.row(2) - P_right.row(0);
  a.row(3) = pixel_right.y() * P_right.row(2) - P_right.row(1);
  // Each row scaled to unit norm over X so that no camera dominates the least squares.
  for (int i = 0; i < 4; ++i) {
    const double n = a.row(i).head<3>().norm();
    if (n > 0.0) a.row(i) /= n;
  }
  const Eigen::Matrix3d normal = a.leftCols<3>().transpose() * a.leftCols<3>();
  const Eigen::Vector3d rhs = -a.leftCols<3>().transpose() * a.col(3);
  // The rows are unit vectors, so the normal matrix's trace is 4 and a determinant near zero
  // means parallel rays; a fixed-size 3x3 inverse is a closed form (cofactors), no iteration.
  Eigen::Matrix3d inverse;
  bool invertible = false;
  normal.computeInverseWithCheck(inverse, invertible, 1e-12);
  if (!invertible) return Unexpected("degenerate triangulation: the two rays are parallel");
  Eigen::Vector3d X = inverse * rhs;
  Eigen::Matrix<double, 4, 1> residual;
  Eigen::Matrix<double, 4, 3> J;
  auto evaluate = [&](const Eigen::Vector3d& point) {
    return Reproject(P_left, pixel_left, point, residual.head<2>(), J.topRows<2>()) &&
           Reproject(P_right, pixel_right, point, residual.tail<2>(), J.bottomRows<2>());
  };
  if (!X.allFinite() || !evaluate(X)) {
    return Unexpected("degenerate triangulation: the point lies behind a camera");
  }
  if (refine) {
    for (int iteration = 0; iteration < 3; ++iteration) {
      const Eigen::Vector3d step = (J.transpose() * J).ldlt().solve(-J.transpose() * residual);
      if (!step.allFinite()) break;
      X += step;
      if (!evaluate(X)) return Unexpected("degenerate triangulation: refinement diverged");
      if (step.norm() < 1e-12) break;
    }
  }
  return TriangulatedPoint{X, std::sqrt(residual.squaredNorm() / 2.0)};
}

std::vector<StripePolyline> TriangulatePairs(std::span<const StripeSegment> left,
                                             std::span<const StripeSegment> right,
                                             std::span<const SegmentPairIndex> pairs,
                                             const Matrix34d& P_left, const Matrix34d& P_right,
                                             bool refine) {
  std::vector<StripePolyline> polylines;
  polylines.reserve(pairs.size());
  // A rectified pair's rows go through its reprojection matrix (the linear solution, met
  // exactly: no reprojection error); any other pair, or refinement, through TriangulatePoint.
  const auto fast = refine ? std::nullopt : RectifiedReprojection(P_left, P_right);
#if defined(HMI_STRIPE_SCAN_AVX2)
  static const bool avx2 = __builtin_cpu_supports("avx2");
#endif
  for (const SegmentPairIndex& pair : pairs) {
    const StripeSegment& l = left[pair.left];
    const StripeSegment& r = right[pair.right];
    const int y0 = std::max(l.y_first, r.y_first), y1 = std::min(l.y_last(), r.y_last());
    if (y1 < y0) continue;
    StripePolyline polyline;
    polyline.left = pair.left;
    polyline.right = pair.right;
    polyline.y_first = y0;
    double squared = 0.0;
    if (fast) {
      // A row behind a camera ends the polyline: later rows are no better. Each coordinate of
      // h = Q (x, y, d, 1) is summed in the order Eigen's fixed-size product sums it, so the
      // points are those of `fast->Q * Eigen::Vector4d(x, y, d, 1.0)`.
      const Eigen::Matrix4d& Q = fast->Q;
      const float* lx = l.x.data() + (y0 - l.y_first);
      const float* rx = r.x.data() + (y0 - r.y_first);
      const int n = y1 - y0 + 1;
      polyline.points.resize(n);
      Eigen::Vector3d* out = polyline.points.data();
      // Every row's point first (four at a time where the CPU has AVX2: the divisions are most
      // of the time), then the rows kept. A row where w = 0 gives a point that is not finite.
      int computed = 0;
#if defined(HMI_STRIPE_SCAN_AVX2)
      if (avx2) {
        computed = triangulate_internal::ReprojectRowsAvx2(Q.data(), lx, rx, y0, n, out->data());
      }
#endif
      for (int k = computed; k < n; ++k) {
        const double x = lx[k], y = y0 + k, d = x - rx[k];
#if defined(__FMA__)  // Eigen's multiply-adds are then fused
        auto h = [&](int i) {
          return std::fma(Q(i, 2), d, std::fma(Q(i, 1), y, Q(i, 0) * x)) + Q(i, 3);
        };
#else
        auto h = [&](int i) { return ((Q(i, 0) * x + Q(i, 1) * y) + Q(i, 2) * d) + Q(i, 3); };
#endif
        const double w = h(3);
        out[k] = Eigen::Vector3d(h(0) / w, h(1) / w, h(2) / w);
      }
      int kept = 0;
      for (; kept < n; ++kept) {
        const Eigen::Vector3d& X = out[kept];
        if (!(fast->depth_row.head<3>().dot(X) + fast->depth_row.w() > 0.0) || !X.allFinite()) {
          break;
        }
      }
      polyline.points.resize(kept);
    } else {
      polyline.points.reserve(y1 - y0 + 1);
      for (int y = y0; y <= y1; ++y) {
        const auto point =
            TriangulatePoint(P_left, {l.x_at(y), y}, P_right, {r.x_at(y), y}, refine);
        if (!point) break;  // a row behind a camera ends the polyline
        polyline.points.push_back(point->point_in_world);
        squared += point->reprojection_error_px * point->reprojection_error_px;
      }
    }
    if (polyline.points.empty()) continue;
    polyline.rms_reprojection_px = std::sqrt(squared / polyline.points.size());
    polylines.push_back(std::move(polyline));
  }
  return polylines;
}

}  // namespace stereo
