// The calibration's figures of merit and derived matrices: the projection uncertainty (as in
// mrcal), the stereo_calib sample's epipolar error, the rectification and the world frame's
// placement of both cameras.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "calibrate_internal.hpp"

namespace stereo::internal {
namespace {

cv::Mat CvK(const CameraIntrinsics& c) {
  cv::Mat K;
  cv::eigen2cv(c.K, K);
  return K;
}
cv::Mat CvD(const CameraIntrinsics& c) { return cv::Mat(c.dist, true).reshape(1, 1); }

// Jacobians of the pixel of the camera-frame direction v: with respect to the intrinsics
// (2 x n) and to a small rotation w of the direction, R(w) v ~ v + w x v (2 x 3); central
// differences.
struct PixelJacobians {
  Eigen::MatrixXd intrinsics;
  Eigen::Matrix<double, 2, 3> rotation;
};

PixelJacobians Jacobians(const Intrinsics& x, int n, const Eigen::Vector3d& v) {
  PixelJacobians J{Eigen::MatrixXd(2, n), Eigen::Matrix<double, 2, 3>()};
  for (int j = 0; j < n; ++j) {
    const double step = 1e-6 * std::max(1.0, std::abs(x[j]));
    Intrinsics plus = x, minus = x;
    plus[j] += step;
    minus[j] -= step;
    Eigen::Vector2d a, b;
    internal::ProjectThroughLens(plus.data(), v.data(), a.data());
    internal::ProjectThroughLens(minus.data(), v.data(), b.data());
    J.intrinsics.col(j) = (a - b) / (2 * step);
  }
  constexpr double kAngle = 1e-7;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d turn = kAngle * Eigen::Vector3d::Unit(j).cross(v);
    const Eigen::Vector3d plus = v + turn, minus = v - turn;
    Eigen::Vector2d a, b;
    internal::ProjectThroughLens(x.data(), plus.data(), a.data());
    internal::ProjectThroughLens(x.data(), minus.data(), b.data());
    J.rotation.col(j) = (a - b) / (2 * kAngle);
  }
  return J;
}

// The directions of `pixels` in the camera frame (z = 1), undistorted to convergence.
std::vector<Eigen::Vector3d> Directions(const CameraIntrinsics& camera,
                                        const std::vector<cv::Point2d>& pixels) {
  std::vector<cv::Point2d> normalised;
  cv::undistortPoints(
      pixels, normalised, CvK(camera), CvD(camera), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 100, 1e-12));
  std::vector<Eigen::Vector3d> out;
  for (const cv::Point2d& m : normalised) out.emplace_back(m.x, m.y, 1.0);
  return out;
}

}  // namespace

CameraIntrinsics FromIntrinsics(const Intrinsics& x, LensModel lens) {
  CameraIntrinsics camera;
  camera.K << x[0], 0.0, x[2], 0.0, x[1], x[3], 0.0, 0.0, 1.0;
  camera.dist.assign(x.begin() + 4, x.begin() + IntrinsicsCount(lens));
  return camera;
}

bool IsOutlier(const std::vector<bool>& outlier, std::size_t i) {
  return !outlier.empty() && outlier[i];
}

// The worst-direction 1-sigma uncertainty of the projection at the image centre and corners.
// The intrinsics' covariance is propagated to the pixel of a fixed direction, after taking out
// the part of each intrinsics change that a rotation of the camera undoes (the extrinsics absorb
// it, as in mrcal): the rotation w = -H dtheta that best cancels dq = J_theta dtheta over a 16 x
// 12 grid of pixels covering the image, H = (sum J_w^T J_w)^-1 sum J_w^T J_theta, so that
// dq = (J_theta - J_w H) dtheta and Sigma_q = J' Sigma_theta J'^T.
std::vector<double> ProjectionSigma(const Intrinsics& x, const Eigen::MatrixXd& covariance,
                                    LensModel lens, cv::Size size) {
  if (covariance.size() == 0) return {};
  const int n = IntrinsicsCount(lens);
  const CameraIntrinsics camera = FromIntrinsics(x, lens);
  const double w = size.width - 1, h = size.height - 1;
  std::vector<cv::Point2d> grid;
  for (int i = 0; i < 16; ++i) {
    for (int j = 0; j < 12; ++j) grid.emplace_back(w * (i + 0.5) / 16, h * (j + 0.5) / 12);
  }
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::MatrixXd cross = Eigen::MatrixXd::Zero(3, n);
  for (const Eigen::Vector3d& v : Directions(camera, grid)) {
    const PixelJacobians J = Jacobians(x, n, v);
    normal += J.rotation.transpose() * J.rotation;
    cross += J.rotation.transpose() * J.intrinsics;
  }
  const Eigen::MatrixXd H = normal.ldlt().solve(cross);
  const std::vector<cv::Point2d> pixels = {{w / 2, h / 2}, {0, 0}, {w, 0}, {0, h}, {w, h}};
  std::vector<double> sigma;
  for (const Eigen::Vector3d& v : Directions(camera, pixels)) {
    const PixelJacobians J = Jacobians(x, n, v);
    const Eigen::MatrixXd compensated = J.intrinsics - J.rotation * H;
    const Eigen::Matrix2d S = compensated * covariance * compensated.transpose();
    sigma.push_back(std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff())));
  }
  return sigma;
}

// The stereo_calib sample's epipolar error: undistorted corners, F from the calibration, and
// per corner pair |x_l . l_l| + |x_r . l_r| (both lines normalised), averaged over the pairs of
// the views used: all of them, or (`inliers_only`) those that corner rejection kept in both
// cameras.
double EpipolarError(const Calibration& c, const std::vector<BoardView>& views, bool inliers_only) {
  Eigen::Matrix3d Tx;
  Tx << 0, -c.T.z(), c.T.y(), c.T.z(), 0, -c.T.x(), -c.T.y(), c.T.x(), 0;
  const Eigen::Matrix3d F_eigen = c.right.K.inverse().transpose() * Tx * c.R * c.left.K.inverse();
  cv::Mat F;
  cv::eigen2cv(F_eigen, F);
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t v = 0; v < views.size(); ++v) {
    if (c.views[v].rejected) continue;
    std::vector<cv::Point2f> left, right;
    cv::undistortPoints(views[v].left, left, CvK(c.left), CvD(c.left), cv::noArray(), CvK(c.left));
    cv::undistortPoints(views[v].right, right, CvK(c.right), CvD(c.right), cv::noArray(),
                        CvK(c.right));
    std::vector<cv::Vec3f> lines_in_right, lines_in_left;
    cv::computeCorrespondEpilines(left, 1, F, lines_in_right);
    cv::computeCorrespondEpilines(right, 2, F, lines_in_left);
    for (std::size_t i = 0; i < left.size(); ++i) {
      if (inliers_only &&
          (IsOutlier(c.views[v].outlier_left, i) || IsOutlier(c.views[v].outlier_right, i))) {
        continue;
      }
      const cv::Vec3f& a = lines_in_left[i];
      const cv::Vec3f& b = lines_in_right[i];
      sum += std::abs(left[i].x * a[0] + left[i].y * a[1] + a[2]) +
             std::abs(right[i].x * b[0] + right[i].y * b[1] + b[2]);
      ++count;
    }
  }
  return count ? sum / static_cast<double>(count) : 0.0;
}

void Rectify(Calibration& c) {
  cv::Mat R, T, R1, R2, P1, P2, Q;
  cv::eigen2cv(c.R, R);
  cv::eigen2cv(c.T, T);
  cv::stereoRectify(CvK(c.left), CvD(c.left), CvK(c.right), CvD(c.right), c.image_size, R, T, R1,
                    R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0);
  cv::cv2eigen(R1, c.R1);
  cv::cv2eigen(R2, c.R2);
  cv::cv2eigen(P1, c.P1);
  cv::cv2eigen(P2, c.P2);
  cv::cv2eigen(Q, c.Q);
}

// The world frame named by options.world: its camera_from_world pose for the left camera.
Expected<void> PlaceInWorld(Calibration& c, const std::string& world) {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  if (world == "camera") {
    c.world_frame = "camera";
  } else {
    const auto named = std::find_if(c.views.begin(), c.views.end(), [&](const ViewFit& v) {
      return !v.rejected && (world.empty() || v.name == world);
    });
    if (named == c.views.end()) {
      const bool exists = std::any_of(c.views.begin(), c.views.end(),
                                      [&](const ViewFit& v) { return v.name == world; });
      return Unexpected("world frame '" + world + "': " +
                        (exists ? "that view was rejected as an outlier"
                                : "no view of that name (give 'camera' or a view's file name)"));
    }
    c.world_frame = "board:" + named->name;
    R = named->camera_from_board_R;
    t = named->camera_from_board_t;
  }
  auto camera = [&](const CameraIntrinsics& intrinsics, const Eigen::Matrix3d& camera_R,
                    const Eigen::Vector3d& camera_t) {
    CameraModel model;
    model.K = intrinsics.K;
    model.R = camera_R;
    model.t = camera_t;
    model.P = ComposeProjection(intrinsics.K, camera_R, camera_t);
    if (c.lens == LensModel::kFiveParameter) {
      Distortion d{};
      std::copy(intrinsics.dist.begin(), intrinsics.dist.end(), d.begin());
      model.dist = d;
    }
    return model;
  };
  c.left_camera = camera(c.left, R, t);
  if (c.stereo) c.right_camera = camera(c.right, c.R * R, c.R * t + c.T);
  return {};
}

}  // namespace stereo::internal
