#include "stereo/rectify.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>

namespace stereo {
namespace {

struct Pinhole {
  Eigen::Matrix3d K;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  Distortion dist{};
};

// K, R, t (and dist) of a camera: as the scene gives them, else from P = K [R | t] by an RQ
// decomposition with a positive diagonal of K.
Expected<Pinhole> PinholeOf(const CameraModel& camera) {
  Pinhole out;
  if (camera.dist) out.dist = *camera.dist;
  if (camera.K && camera.R && camera.t) {
    out.K = *camera.K;
    out.R = *camera.R;
    out.t = *camera.t;
    return out;
  }
  cv::Mat P, K, R, C;
  cv::eigen2cv(Eigen::Matrix<double, 3, 4>(camera.P), P);
  cv::decomposeProjectionMatrix(P, K, R, C);
  Eigen::Matrix3d k, rotation;
  Eigen::Vector4d centre;
  cv::cv2eigen(K, k);
  cv::cv2eigen(R, rotation);
  cv::cv2eigen(C, centre);
  if (!(std::abs(centre.w()) > 0.0)) return Unexpected("a camera at infinity cannot be rectified");
  out.K = k / k(2, 2);
  out.R = rotation;
  out.t = -rotation * (centre.head<3>() / centre.w());
  return out;
}

cv::Point2d Lookup(const cv::Mat& map_x, const cv::Mat& map_y, double x, double y) {
  const double cx = std::clamp(x, 0.0, double(map_x.cols - 1));
  const double cy = std::clamp(y, 0.0, double(map_x.rows - 1));
  const int x0 = std::min(static_cast<int>(cx), map_x.cols - 2);
  const int y0 = std::min(static_cast<int>(cy), map_x.rows - 2);
  const double fx = cx - x0, fy = cy - y0;
  auto bilinear = [&](const cv::Mat& m) {
    const float* a = m.ptr<float>(y0);
    const float* b = m.ptr<float>(y0 + 1);
    return (1 - fy) * ((1 - fx) * a[x0] + fx * a[x0 + 1]) +
           fy * ((1 - fx) * b[x0] + fx * b[x0 + 1]);
  };
  return {bilinear(map_x), bilinear(map_y)};
}

}  // namespace

bool IsRectified(const Scene& scene) {
  if (HasDistortion(scene.left) || HasDistortion(scene.right)) return false;
  const auto pair = RowAlignedPair(scene.left.P, scene.right.P, 1e-6);
  // The right camera along +x: a nearer point has the larger disparity x_left - x_right > 0.
  return pair && pair->left(0, 3) - pair->right(0, 3) > 0.0;
}

cv::Point2d Rectification::LeftOriginal(double x, double y) const {
  return Lookup(left_x, left_y, x, y);
}
cv::Point2d Rectification::RightOriginal(double x, double y) const {
  return Lookup(right_x, right_y, x, y);
}

Expected<Rectification> ComputeRectification(const Scene& scene) {
  const auto left = PinholeOf(scene.left);
  if (!left) return Error{"cameras.left: " + left.error().message};
  const auto right = PinholeOf(scene.right);
  if (!right) return Error{"cameras.right: " + right.error().message};
  // The right camera relative to the left: x_r = R_rl x_l + T_rl.
  const Eigen::Matrix3d R_rl = right->R * left->R.transpose();
  const Eigen::Vector3d T_rl = right->t - R_rl * left->t;
  if (!(T_rl.norm() > 1e-9)) return Unexpected("the two camera centres coincide: no baseline");
  if (!R_rl.allFinite() || !T_rl.allFinite()) return Unexpected("non-finite camera pose");
  cv::Mat K1, K2, R, T, D1(1, 5, CV_64F), D2(1, 5, CV_64F);
  cv::eigen2cv(left->K, K1);
  cv::eigen2cv(right->K, K2);
  cv::eigen2cv(R_rl, R);
  cv::eigen2cv(T_rl, T);
  for (int i = 0; i < 5; ++i) {
    D1.at<double>(i) = left->dist[i];
    D2.at<double>(i) = right->dist[i];
  }
  const cv::Size size(scene.width, scene.height);
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(K1, D1, K2, D2, size, R, T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.0,
                    size);
  Rectification out;
  cv::initUndistortRectifyMap(K1, D1, R1, P1, size, CV_32FC1, out.left_x, out.left_y);
  cv::initUndistortRectifyMap(K2, D2, R2, P2, size, CV_32FC1, out.right_x, out.right_y);
  // World -> rectified left camera frame: R1 (R_l X + t_l); P1, P2 project from that frame.
  Eigen::Matrix3d r1;
  Eigen::Matrix<double, 3, 4> p1, p2;
  cv::cv2eigen(R1, r1);
  cv::cv2eigen(P1, p1);
  cv::cv2eigen(P2, p2);
  Eigen::Matrix4d world_to_rectified = Eigen::Matrix4d::Identity();
  world_to_rectified.topLeftCorner<3, 3>() = r1 * left->R;
  world_to_rectified.topRightCorner<3, 1>() = r1 * left->t;
  out.P_left = p1 * world_to_rectified;
  out.P_right = p2 * world_to_rectified;
  if (!out.P_left.allFinite() || !out.P_right.allFinite()) {
    return Unexpected("the rig cannot be rectified (degenerate camera geometry)");
  }
  if (!(out.P_left(0, 3) / out.P_left.block<1, 3>(2, 0).norm() -
            out.P_right(0, 3) / out.P_right.block<1, 3>(2, 0).norm() >
        0.0)) {
    return Unexpected("the right camera lies to the left of the left one: swapped cameras?");
  }
  return out;
}

cv::Mat RectifyImage(const Rectification& r, const cv::Mat& image, bool left) {
  cv::Mat out;
  if (image.empty()) return out;
  cv::remap(image, out, left ? r.left_x : r.right_x, left ? r.left_y : r.right_y, cv::INTER_LINEAR,
            cv::BORDER_CONSTANT, cv::Scalar::all(0));
  return out;
}

}  // namespace stereo
