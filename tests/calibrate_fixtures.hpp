// Test data for the calibration suites: OpenCV's own stereo chessboard sample (opencv-doc,
// installed by scripts/setup.sh) and chessboard views rendered through known cameras.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <opencv2/calib3d.hpp>
#include <random>
#include <string>
#include <vector>

#include "stereo/calibrate.hpp"

namespace stereo::testing {

// OpenCV's sample: left01..left14.jpg and right01..right14.jpg, no 10; 9x6 inner corners.
inline const std::vector<std::string>& OpenCvSampleNumbers() {
  static const std::vector<std::string> numbers = {"01", "02", "03", "04", "05", "06", "07",
                                                   "08", "09", "11", "12", "13", "14"};
  return numbers;
}

// The folder holding the sample's JPEGs. Debian may ship them gzipped (NAME.jpg.gz): those are
// unpacked once into a folder under the temp folder. An empty path and a test failure naming
// the missing file when opencv-doc is not installed: the suites never skip silently.
inline std::filesystem::path OpenCvSampleFolder() {
  namespace fs = std::filesystem;
  const fs::path installed = OPENCV_SAMPLE_DIR;
  const fs::path unpacked =
      fs::temp_directory_path() / ("hmi_opencv_sample_" + std::to_string(::getpid()));
  bool all_plain = true;
  for (const std::string& n : OpenCvSampleNumbers()) {
    for (const char* side : {"left", "right"}) {
      const std::string name = side + n + ".jpg";
      if (fs::exists(installed / name)) continue;
      all_plain = false;
      if (fs::exists(unpacked / name)) continue;
      const fs::path packed = installed / (name + ".gz");
      gzFile in = gzopen(packed.c_str(), "rb");
      if (in == nullptr) {
        ADD_FAILURE() << (installed / name) << " is missing (nor is there " << packed
                      << "): install opencv-doc (sudo bash scripts/setup.sh)";
        return {};
      }
      fs::create_directories(unpacked);
      std::ofstream out(unpacked / name, std::ios::binary);
      char buffer[1 << 14];
      for (int got; (got = gzread(in, buffer, sizeof buffer)) > 0;) out.write(buffer, got);
      gzclose(in);
    }
  }
  if (all_plain) return installed;
  // A gzipped installation: every image is copied beside the unpacked ones so that one folder
  // holds the whole sample.
  for (const std::string& n : OpenCvSampleNumbers()) {
    for (const char* side : {"left", "right"}) {
      const std::string name = side + n + ".jpg";
      if (fs::exists(installed / name) && !fs::exists(unpacked / name)) {
        fs::copy_file(installed / name, unpacked / name);
      }
    }
  }
  return unpacked;
}

// A synthetic rig: two cameras with known intrinsics and lens distortion, right_from_left
// (R, T), and chessboard views rendered through them with cv::projectPoints.
struct SyntheticRig {
  cv::Size size{800, 600};
  Chessboard board{9, 6, 0.03};
  cv::Matx33d K_left{610.0, 0.0, 395.0, 0.0, 605.0, 305.0, 0.0, 0.0, 1.0};
  cv::Matx33d K_right{590.0, 0.0, 410.0, 0.0, 592.0, 296.0, 0.0, 0.0, 1.0};
  std::vector<double> dist_left{-0.21, 0.09, 0.0012, -0.0008, -0.015};
  std::vector<double> dist_right{-0.18, 0.05, -0.0006, 0.0010, 0.010};
  cv::Vec3d rvec_right{0.01, -0.06, 0.004};  // right_from_left rotation (angle-axis)
  cv::Vec3d T{-0.12, 0.003, 0.002};          // right_from_left translation (metres)
  std::vector<cv::Vec3d> rvecs, tvecs;       // left_camera_from_board per view

  // `count` views of the board filling much of both images at 0.55 to 0.9 m, tilted up to 35
  // degrees (poses from `seed`); corners rendered with Gaussian noise of `noise_px` in x and in
  // y (from `noise_seed`, by default the same seed).
  std::vector<BoardView> Render(int count, double noise_px, unsigned seed,
                                unsigned noise_seed = 0) {
    std::mt19937 random(seed);
    std::mt19937 noise_random(noise_seed ? noise_seed : seed);
    std::uniform_real_distribution<double> tilt(-0.6, 0.6), spin(-0.3, 0.3), depth(0.55, 0.9),
        shift(-0.12, 0.12);
    std::normal_distribution<double> noise(0.0, noise_px);
    const std::vector<cv::Point3f> points = ChessboardPoints(board);
    const double half_w = 0.5 * (board.columns - 1) * board.square_m;
    const double half_h = 0.5 * (board.rows - 1) * board.square_m;
    std::vector<BoardView> views;
    while (static_cast<int>(views.size()) < count) {
      const cv::Vec3d rvec(tilt(random), tilt(random), spin(random));
      cv::Matx33d R;
      cv::Rodrigues(rvec, R);
      // Place the board's centre at (shift, shift, depth) in the left camera.
      const cv::Vec3d centre(shift(random), shift(random), depth(random));
      const cv::Vec3d tvec = centre - R * cv::Vec3d(half_w, half_h, 0.0);
      BoardView view;
      view.name = "view" + std::to_string(views.size()) + ".png";
      cv::projectPoints(points, rvec, tvec, K_left, dist_left, view.left);
      cv::Matx33d R_rl;
      cv::Rodrigues(rvec_right, R_rl);
      cv::Vec3d rvec_r;
      cv::Rodrigues(R_rl * R, rvec_r);
      cv::projectPoints(points, rvec_r, R_rl * tvec + T, K_right, dist_right, view.right);
      bool inside = true;
      for (auto* side : {&view.left, &view.right}) {
        for (const cv::Point2f& p : *side) {
          inside = inside && p.x > 5 && p.y > 5 && p.x < size.width - 5 && p.y < size.height - 5;
        }
      }
      if (!inside) continue;
      for (auto* side : {&view.left, &view.right}) {
        for (cv::Point2f& p : *side) {
          p.x += static_cast<float>(noise(noise_random));
          p.y += static_cast<float>(noise(noise_random));
        }
      }
      rvecs.push_back(rvec);
      tvecs.push_back(tvec);
      views.push_back(std::move(view));
    }
    return views;
  }
};

// Whether a corner's residual (x or y) exceeds the threshold: the Hampel rule, restated here.
inline bool BeyondThreshold(const Eigen::Vector2d& residual, double threshold_px) {
  return std::max(std::abs(residual.x()), std::abs(residual.y())) > threshold_px;
}

// At a settled corner rejection, the corners left out are exactly those whose residual at the
// final solution exceeds the reported threshold, and the counts add up.
inline void ExpectRejectionSettledAndConsistent(const stereo::Calibration& c) {
  EXPECT_TRUE(c.rejection_settled);
  EXPECT_GT(c.corner_threshold_px, 0.0);
  int rejected = 0;
  for (const stereo::ViewFit& f : c.views) {
    if (f.rejected) continue;
    for (int side = 0; side < (c.stereo ? 2 : 1); ++side) {
      const auto& residuals = side ? f.residual_right : f.residual_left;
      const auto& outlier = side ? f.outlier_right : f.outlier_left;
      int count = 0;
      for (std::size_t i = 0; i < residuals.size(); ++i) {
        const bool out = !outlier.empty() && outlier[i];
        EXPECT_EQ(out, BeyondThreshold(residuals[i], c.corner_threshold_px))
            << f.name << " side " << side << " corner " << i;
        count += out;
      }
      EXPECT_EQ(count, side ? f.corners_rejected_right : f.corners_rejected_left) << f.name;
      rejected += count;
    }
  }
  EXPECT_EQ(rejected, c.corners_rejected);
}

}  // namespace stereo::testing
