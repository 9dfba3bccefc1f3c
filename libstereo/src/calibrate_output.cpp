// A calibration written out: OpenCV's FileStorage YAML and a stripe-scene/1 cameras block.
#include <Eigen/LU>
#include <opencv2/core/eigen.hpp>
#include <opencv2/core/persistence.hpp>

#include "stereo/calibrate.hpp"  // Eigen before OpenCV's Eigen bridge
#include "stereo/scene.hpp"

namespace stereo {
namespace {

template <typename Matrix>
cv::Mat Cv(const Matrix& m) {
  cv::Mat out;
  cv::eigen2cv(Eigen::MatrixXd(m), out);
  return out;
}

cv::Mat Row(const std::vector<double>& values) { return cv::Mat(values, true).reshape(1, 1); }

}  // namespace

std::string OpenCvYaml(const Calibration& c) {
  cv::FileStorage fs(".yml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  fs << "image_width" << c.image_size.width << "image_height" << c.image_size.height;
  fs << "board_width" << c.board.columns << "board_height" << c.board.rows << "square_size"
     << c.board.square_m;
  fs << "rms" << c.rms_px;
  if (!c.stereo) {
    fs << "K" << Cv(c.left.K) << "D" << Row(c.left.dist) << "P" << Cv(c.left_camera.P);
    return fs.releaseAndGetString();
  }
  Eigen::Matrix3d Tx;
  Tx << 0, -c.T.z(), c.T.y(), c.T.z(), 0, -c.T.x(), -c.T.y(), c.T.x(), 0;
  const Eigen::Matrix3d E = Tx * c.R;
  const Eigen::Matrix3d F = c.right.K.inverse().transpose() * E * c.left.K.inverse();
  fs << "epipolar_error" << c.epipolar_error_px;
  fs << "K1" << Cv(c.left.K) << "D1" << Row(c.left.dist);
  fs << "K2" << Cv(c.right.K) << "D2" << Row(c.right.dist);
  fs << "R" << Cv(c.R) << "T" << Cv(c.T) << "E" << Cv(E) << "F" << Cv(F / F(2, 2));
  fs << "R1" << Cv(c.R1) << "R2" << Cv(c.R2) << "P1" << Cv(c.P1) << "P2" << Cv(c.P2) << "Q"
     << Cv(c.Q);
  fs << "P_left" << Cv(c.left_camera.P) << "P_right" << Cv(c.right_camera.P);
  return fs.releaseAndGetString();
}

Expected<std::string> SceneCamerasYaml(const Calibration& c) {
  if (!c.stereo) return Unexpected("a scene's cameras block needs a stereo calibration");
  if (c.lens != LensModel::kFiveParameter) {
    return Unexpected(
        "a stripe-scene/1 camera holds five distortion coefficients: calibrate with the "
        "five-parameter lens model");
  }
  return SceneCamerasYaml(c.left_camera, c.right_camera, c.image_size,
                          "world frame: " + c.world_frame);
}

std::string SceneCamerasYaml(const CameraModel& left, const CameraModel& right, cv::Size image_size,
                             const std::string& comment) {
  // SceneYaml writes the format exactly; the block is its image_size and cameras lines.
  Scene scene;
  scene.width = image_size.width;
  scene.height = image_size.height;
  scene.left = left;
  scene.right = right;
  const std::string text = SceneYaml(scene);
  const std::size_t begin = text.find("image_size:");
  const std::size_t end = text.find("\ntable:");
  HMI_CHECK(begin != std::string::npos && end != std::string::npos && begin < end);
  return "# " + comment + "\n" + text.substr(begin, end - begin + 1);
}

}  // namespace stereo
