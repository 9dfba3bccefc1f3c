// Disparity bounds of the segment matcher from the two 3x4 matrices of a parallel rig.
//
// Scale each P so that the left 3x3 block M has a unit third row and det(M) > 0; then the third
// homogeneous coordinate w of P [X; 1] is the depth of X along the optical axis. A parallel rig
// has M_left = M_right = M = K R and centres apart by b along the camera x axis, so
// P_right - P_left = [0 | -M b] = [0 | (-f B, 0, 0)^T] and disparity = x_left - x_right = f B / w.
// For the plane Z = h seen at left pixel p = (x, y, 1): the ray is X = M^-1 (w p - p4)
// = w M^-1 p + C, so h = w r . p + C_z with r the third row of M^-1, and
//   disparity(x, y) = f B (r . p) / (h - C_z),
// affine in (x, y).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "match_internal.hpp"
#include "stereo/match.hpp"

namespace stereo {
namespace {

// Relative agreement demanded of the two matrices of a parallel pair (about 6 digits).
constexpr double kParallelTolerance = 1e-6;

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

Expected<Matrix34d> Normalised(const Matrix34d& P, const char* name) {
  if (!P.allFinite()) return Unexpected(std::string(name) + ": P must be 12 finite numbers");
  const Eigen::Matrix3d M = P.leftCols<3>();
  const double row_norm = M.row(2).norm();
  const double norm = M.norm();
  if (!(row_norm > 0.0) || std::abs(M.determinant()) <= 1e-12 * norm * norm * norm) {
    return Unexpected(std::string(name) + ": P's left 3x3 block is singular: not a finite camera");
  }
  return Matrix34d(P * ((M.determinant() > 0.0 ? 1.0 : -1.0) / row_norm));
}

// The normalised left matrix and f B of a parallel pair.
struct ParallelPair {
  Matrix34d left;
  double f_baseline = 0.0;  // px m
};

Expected<ParallelPair> Parallel(const Matrix34d& P_left, const Matrix34d& P_right) {
  auto left = Normalised(P_left, "left camera");
  if (!left) return left.error();
  auto right = Normalised(P_right, "right camera");
  if (!right) return right.error();
  const Eigen::Matrix3d M = left->leftCols<3>();
  if ((right->leftCols<3>() - M).norm() > kParallelTolerance * M.norm()) {
    return Unexpected(
        "not a parallel rig: the cameras differ in rotation or intrinsics, so rows are not "
        "epipolar lines; rectify the images and pass the rectified matrices");
  }
  const Eigen::Vector3d offset = left->col(3) - right->col(3);  // = M b = (f B, 0, 0)
  const double baseline_m = (M.inverse() * offset).norm();
  if (std::abs(offset(1)) > kParallelTolerance * std::abs(offset(0)) ||
      std::abs(offset(2)) > kParallelTolerance * baseline_m) {
    return Unexpected(
        "not a parallel rig: the camera centres are apart vertically or along the optical axis, "
        "so rows are not epipolar lines; rectify the images and pass the rectified matrices");
  }
  if (!(offset(0) > 0.0)) {
    return Unexpected("the right camera is not to the right of the left one (f B = " +
                      Number(offset(0)) + " px m): are the cameras swapped?");
  }
  return ParallelPair{*left, offset(0)};
}

}  // namespace

Expected<double> MaxDisparityPx(const Matrix34d& P_left, const Matrix34d& P_right,
                                double nearest_depth_m) {
  if (!std::isfinite(nearest_depth_m) || !(nearest_depth_m > 0.0)) {
    return Unexpected("nearest working depth " + Number(nearest_depth_m) +
                      " m: must be finite and > 0");
  }
  auto pair = Parallel(P_left, P_right);
  if (!pair) return pair.error();
  return pair->f_baseline / nearest_depth_m;
}

Expected<DisparityBound> PlaneDisparity(const Matrix34d& P_left, const Matrix34d& P_right,
                                        double plane_z_m) {
  if (!std::isfinite(plane_z_m)) {
    return Unexpected("plane height " + Number(plane_z_m) + " m: must be finite");
  }
  auto pair = Parallel(P_left, P_right);
  if (!pair) return pair.error();
  const Eigen::Matrix3d M_inverse = pair->left.leftCols<3>().inverse();
  const Eigen::Vector3d centre = -M_inverse * pair->left.col(3);
  const double above = plane_z_m - centre.z();
  if (std::abs(above) < 1e-9) {
    return Unexpected("the left camera centre lies in the plane Z = " + Number(plane_z_m) +
                      " m: its disparity is undefined");
  }
  const Eigen::RowVector3d r = M_inverse.row(2) * (pair->f_baseline / above);
  return DisparityBound{r(2), r(0), r(1)};
}

Expected<DisparityWindow> WorkingVolumeDisparity(const Matrix34d& P_left, const Matrix34d& P_right,
                                                 double table_z_m, double max_height_m,
                                                 double margin_px) {
  if (!std::isfinite(table_z_m)) {
    return Unexpected("table height " + Number(table_z_m) + " m: must be finite");
  }
  if (!std::isfinite(max_height_m) || !(max_height_m > 0.0)) {
    return Unexpected("working volume height " + Number(max_height_m) +
                      " m: must be finite and > 0");
  }
  if (!std::isfinite(margin_px) || margin_px < 0.0) {
    return Unexpected("disparity margin " + Number(margin_px) + " px: must be finite and >= 0");
  }
  auto pair = Parallel(P_left, P_right);
  if (!pair) return pair.error();
  const Eigen::Vector3d centre = -pair->left.leftCols<3>().inverse() * pair->left.col(3);
  const double top = table_z_m + max_height_m;
  if (!(centre.z() > top)) {
    return Unexpected("the left camera (Z = " + Number(centre.z()) +
                      " m) must be above the working volume (top Z = " + Number(top) + " m)");
  }
  auto floor = PlaneDisparity(P_left, P_right, table_z_m);
  if (!floor) return floor.error();
  auto ceiling = PlaneDisparity(P_left, P_right, top);
  if (!ceiling) return ceiling.error();
  DisparityWindow window{*floor, *ceiling};
  window.min.constant_px -= margin_px;
  window.max.constant_px += margin_px;
  return window;
}

}  // namespace stereo

namespace stereo::match_internal {

RowLedger::RowLedger(std::size_t left_segments, std::size_t right_segments)
    : left_head_(left_segments, -1), right_head_(right_segments, -1) {}

bool RowLedger::Free(int head, int lo, int hi) const {
  const int allowed = std::min(kRowsSharedAtJoin, (hi - lo) / 4);
  for (int k = head; k >= 0; k = ranges_[k].next) {
    if (std::min(hi, ranges_[k].hi) - std::max(lo, ranges_[k].lo) + 1 > allowed) return false;
  }
  return true;
}

bool RowLedger::Take(int left, int right, int lo, int hi) {
  if (!Free(left_head_[left], lo, hi) || !Free(right_head_[right], lo, hi)) return false;
  ranges_.push_back({lo, hi, left_head_[left]});
  left_head_[left] = static_cast<int>(ranges_.size()) - 1;
  ranges_.push_back({lo, hi, right_head_[right]});
  right_head_[right] = static_cast<int>(ranges_.size()) - 1;
  return true;
}

std::vector<SegmentPair> SupportPlanePairs(std::span<const SegmentSummary> left,
                                           std::span<const SegmentSummary> right,
                                           std::span<const SegmentPair> candidates,
                                           const SupportPlane& support) {
  struct OnPlane {
    int candidate;
    int rows;  // shared rows within the tolerance
    int lo;
    int hi;
  };
  std::vector<OnPlane> found;
  const DisparityBound& plane = support.plane;
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    const SegmentSummary& s = left[candidates[k].left];
    const SegmentSummary& t = right[candidates[k].right];
    const int lo = std::max(s.y_first, t.y_first);
    const int hi = std::min(s.y_last, t.y_last);
    const int shared = hi - lo + 1;
    if (shared < support.min_rows) continue;
    const int needed = static_cast<int>(std::ceil(support.min_fraction * shared));
    int on = 0;
    for (int y = lo; y <= hi; ++y) {
      const double x = s.XAt(y);
      on += std::abs(x - t.XAt(y) - plane.At(x, y)) <= support.tolerance_px ? 1 : 0;
      if (on + (hi - y) < needed) break;  // cannot reach the fraction any more
    }
    if (on >= needed) found.push_back({k, on, lo, hi});
  }
  std::sort(found.begin(), found.end(), [&](const OnPlane& a, const OnPlane& b) {
    if (a.rows != b.rows) return a.rows > b.rows;
    if (candidates[a.candidate].penalty != candidates[b.candidate].penalty) {
      return candidates[a.candidate].penalty < candidates[b.candidate].penalty;
    }
    return a.candidate < b.candidate;
  });
  RowLedger ledger(left.size(), right.size());
  std::vector<SegmentPair> pairs;
  for (const OnPlane& o : found) {
    const SegmentPair& c = candidates[o.candidate];
    if (ledger.Take(c.left, c.right, o.lo, o.hi)) pairs.push_back(c);
  }
  return pairs;
}

}  // namespace stereo::match_internal
