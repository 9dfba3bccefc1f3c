// Triangulation: pixels in two cameras to a point in the world, and matched stripe segments to
// 3D polylines.
//
// Paper, "Vision system: coordinate transfer" and "Post-matching processing": each camera is one
// 3x4 matrix P; a pixel pair (u_l, v_l), (u_r, v_r) gives the linear system
//   (u p3^T - p1^T) X = 0,  (v p3^T - p2^T) X = 0   for both cameras (p_i^T: rows of P),
// solved in least squares for the inhomogeneous X (metres, world frame); an optional refinement
// (Gauss-Newton on the reprojection error) follows. A matched pair of segments L^l_i, L^r_i is
// truncated to the rows both cover (the paper's C_i = min(length l, length r) for segments that
// start on the same row; for a parallel or rectified rig rows are epipolar lines) and each such
// row is triangulated. Pixel (0, 0) is the centre of the top-left pixel (docs/conventions.md).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"
#include "stereo/stripe_segment.hpp"

namespace stereo {

struct TriangulatedPoint {
  Eigen::Vector3d point_in_world = Eigen::Vector3d::Zero();
  double reprojection_error_px = 0.0;  // root mean square over the two pixels
};

// Triangulates one pixel pair. Fails ("degenerate") when the rays are parallel or the point lies
// behind either camera. `refine` adds Gauss-Newton steps on the reprojection error.
Expected<TriangulatedPoint> TriangulatePoint(const Matrix34d& P_left,
                                             const Eigen::Vector2d& pixel_left,
                                             const Matrix34d& P_right,
                                             const Eigen::Vector2d& pixel_right,
                                             bool refine = false);

// A matched pair of segments as a 3D polyline: one point per common row.
struct StripePolyline {
  int left = 0;   // segment index in the left list
  int right = 0;  // segment index in the right list
  int y_first = 0;
  std::vector<Eigen::Vector3d> points;  // rows y_first, y_first + 1, ...
  double rms_reprojection_px = 0.0;
};

struct SegmentPairIndex {
  int left = 0;
  int right = 0;
};

// Triangulates every row two matched segments share (rows must be epipolar lines: a parallel
// or rectified rig). Pairs with no common row give no polyline.
std::vector<StripePolyline> TriangulatePairs(std::span<const StripeSegment> left,
                                             std::span<const StripeSegment> right,
                                             std::span<const SegmentPairIndex> pairs,
                                             const Matrix34d& P_left, const Matrix34d& P_right,
                                             bool refine = false);

}  // namespace stereo
