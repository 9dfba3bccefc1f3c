// The paper's calibration: one 3x4 matrix per camera from known 3D points and their pixels.
//
// Paper, "Vision system: coordinate transfer": the arm moves a marker through known positions in
// the robot frame, each camera sees it, and the 3x4 matrix P of each camera is estimated from
// these correspondences with no prior knowledge of focal length or pose. Here: the normalised
// direct linear transform (Hartley & Zisserman, "Multiple View Geometry", 2nd ed., algorithm 4.2
// with the normalisation of section 4.4.4: points moved to their centroid and scaled to a mean
// distance of sqrt(3) in 3D and sqrt(2) in the image), then a Ceres refinement of the
// reprojection error (algorithm 7.1's "gold standard"); decomposition P = K [R | t] by RQ
// (section 6.2.4). Triangulation from two such matrices is stereo/triangulate.hpp's
// TriangulatePoint. Units: metres in the world (robot) frame, pixels with (0, 0) the centre of
// the top-left pixel. A configuration that does not determine P (fewer than 6 points, points on
// one plane or line, coincident points, non-finite numbers) is an Error that says "degenerate
// configuration", never a matrix.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"

namespace stereo {

struct ProjectionOptions {
  bool refine = true;  // the Ceres refinement after the linear solution
};

struct ProjectionEstimate {
  Matrix34d P =
      Matrix34d::Zero();  // scaled so that its left 3x3 block's third row is a unit vector
  std::vector<double> residual_px;  // per correspondence: |pixel - project(P, point)|
  double rms_px = 0.0;
  double max_px = 0.0;
};

// P from `points_in_world` (metres) and their `pixels`, one to one.
Expected<ProjectionEstimate> EstimateProjection(std::span<const Eigen::Vector3d> points_in_world,
                                                std::span<const Eigen::Vector2d> pixels,
                                                const ProjectionOptions& options = {});

// P = s K [R | t] with K upper triangular, K(2, 2) = 1 and a positive diagonal, R a rotation
// (camera_from_world) and t in metres. P must be a finite camera (an invertible left block).
struct ProjectionDecomposition {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
};
Expected<ProjectionDecomposition> DecomposeProjection(const Matrix34d& P);

}  // namespace stereo
