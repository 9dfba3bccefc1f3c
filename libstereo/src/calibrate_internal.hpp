// The calibration's private pieces: OpenCV's lens model written once for doubles and for Ceres'
// jets, and the plain interface to the Ceres refinement (calibrate_ceres.cpp, the only file that
// includes Ceres).
#pragma once

#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "stereo/calibrate.hpp"
#include "stereo/expected.hpp"

namespace stereo::internal {

// fx fy cx cy k1 k2 p1 p2 k3 k4 k5 k6: the rational model's 12 numbers; the five-parameter
// model uses the first 9 (k4 k5 k6 stay 0).
inline constexpr int kIntrinsicsSize = 12;
using Intrinsics = std::array<double, kIntrinsicsSize>;

// The number of intrinsics a lens model refines: 4 + its distortion coefficients.
inline int IntrinsicsCount(LensModel lens) { return lens == LensModel::kRational ? 12 : 9; }

// OpenCV's projection of a point in the camera frame (x, y, z) to a pixel:
//   x' = x / z, y' = y / z, r2 = x'^2 + y'^2
//   radial = (1 + k1 r2 + k2 r2^2 + k3 r2^3) / (1 + k4 r2 + k5 r2^2 + k6 r2^3)
//   x'' = x' radial + 2 p1 x' y' + p2 (r2 + 2 x'^2)
//   y'' = y' radial + p1 (r2 + 2 y'^2) + 2 p2 x' y'
//   u = fx x'' + cx, v = fy y'' + cy
template <typename T>
void ProjectThroughLens(const T* intrinsics, const T* point_in_camera, T* pixel) {
  const T& fx = intrinsics[0];
  const T& fy = intrinsics[1];
  const T& cx = intrinsics[2];
  const T& cy = intrinsics[3];
  const T& k1 = intrinsics[4];
  const T& k2 = intrinsics[5];
  const T& p1 = intrinsics[6];
  const T& p2 = intrinsics[7];
  const T& k3 = intrinsics[8];
  const T& k4 = intrinsics[9];
  const T& k5 = intrinsics[10];
  const T& k6 = intrinsics[11];
  const T x = point_in_camera[0] / point_in_camera[2];
  const T y = point_in_camera[1] / point_in_camera[2];
  const T r2 = x * x + y * y;
  const T radial =
      (T(1) + r2 * (k1 + r2 * (k2 + r2 * k3))) / (T(1) + r2 * (k4 + r2 * (k5 + r2 * k6)));
  const T xd = x * radial + T(2) * p1 * x * y + p2 * (r2 + T(2) * x * x);
  const T yd = y * radial + p1 * (r2 + T(2) * y * y) + T(2) * p2 * x * y;
  pixel[0] = fx * xd + cx;
  pixel[1] = fy * yd + cy;
}

// Everything the joint refinement changes, and the data it fits. Poses are angle-axis rotation
// then translation (metres): left_camera_from_board per view, right_from_left for the pair.
struct RefineProblem {
  LensModel lens = LensModel::kFiveParameter;
  bool stereo = false;
  std::vector<Eigen::Vector3d> board;                     // board points (metres)
  std::vector<std::vector<Eigen::Vector2d>> left, right;  // observations per view (pixels)
  // Per view, per corner: true to leave the observation out (corner rejection); an empty
  // vector for a view (or no vectors at all) leaves none out.
  std::vector<std::vector<bool>> left_outlier, right_outlier;
  Intrinsics left_intrinsics{};
  Intrinsics right_intrinsics{};
  std::vector<std::array<double, 6>> camera_from_board;
  std::array<double, 6> right_from_left{};
  RobustLoss loss = RobustLoss::kNone;
  double loss_scale_px = 1.0;
  int max_iterations = 200;
};

struct RefineResult {
  int iterations = 0;
  // 1-sigma standard deviations (the covariance scaled by the residual variance
  // sum(r^2) / (residuals - parameters)), in IntrinsicsCount order, and the covariance of the
  // right_from_left translation (3x3, row-major); empty when the covariance is rank-deficient.
  std::vector<double> left_sigma;
  std::vector<double> right_sigma;
  Eigen::Matrix3d translation_covariance = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd left_covariance;  // intrinsics, IntrinsicsCount square
  Eigen::MatrixXd right_covariance;
  std::string covariance_problem;  // empty when the covariance was computed
};

// The Hampel identifier over residual vectors (pixels), grouped in sets (one per view and
// camera): sigma = 1.4826 x the median of every |r_x| and |r_y| of every set, and per set and
// residual, whether |r_x| or |r_y| exceeds k x sigma. Empty input: sigma 0, no outliers.
struct CornerOutliers {
  double sigma_px = 0.0;
  double threshold_px = 0.0;
  std::vector<std::vector<bool>> outlier;  // parallel to the sets
};
CornerOutliers FindCornerOutliers(const std::vector<const std::vector<Eigen::Vector2d>*>& sets,
                                  double k);

// Minimises the reprojection error of every corner over every parameter in `problem`, in place.
// An Error when the solver fails or leaves non-finite values.
Expected<RefineResult> Refine(RefineProblem& problem);

// Minimises the reprojection error sum |pixel_i - project(P, X_i)|^2 over P (row-major, kept on
// the unit sphere of 12 numbers: P's scale is not determined), in place. An Error when the
// solver fails.
Expected<void> RefineProjectionMatrix(std::array<double, 12>& P_row_major,
                                      const std::vector<Eigen::Vector3d>& points,
                                      const std::vector<Eigen::Vector2d>& pixels);

// calibrate_merit.cpp: the figures of merit and the derived matrices.

// The camera of the first IntrinsicsCount(lens) numbers of x.
CameraIntrinsics FromIntrinsics(const Intrinsics& x, LensModel lens);

// Whether corner i is flagged in OUTLIER (a view's flags; empty: none is).
bool IsOutlier(const std::vector<bool>& outlier, std::size_t i);

// The worst-direction 1-sigma uncertainty (pixels) of the projection at the image centre and the
// four corners, from the intrinsics' COVARIANCE (IntrinsicsCount square; empty: no result), with
// the part a rotation of the camera undoes taken out, as in mrcal.
std::vector<double> ProjectionSigma(const Intrinsics& x, const Eigen::MatrixXd& covariance,
                                    LensModel lens, cv::Size size);

// The stereo_calib sample's epipolar error (pixels) over the views c did not reject: every
// corner pair, or (`inliers_only`) those corner rejection kept in both cameras.
double EpipolarError(const Calibration& c, const std::vector<BoardView>& views, bool inliers_only);

// c's rectification (R1, R2, P1, P2, Q) by cv::stereoRectify.
void Rectify(Calibration& c);

// c's cameras placed in the world frame WORLD: "camera", a view's name, or empty for the first
// view kept. An Error names a missing or rejected view.
Expected<void> PlaceInWorld(Calibration& c, const std::string& world);

}  // namespace stereo::internal
