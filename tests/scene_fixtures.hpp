// Fixtures for the stripe-scene/1 suites: a small scene with every optional part, a truth file
// that goes with it, and bit-exact comparisons.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <bit>
#include <cfloat>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stereo/scene.hpp"
#include "stereo/truth.hpp"
#include "temp_folder.hpp"

namespace stereo::fixtures {

namespace fs = std::filesystem;
using stereo::testing::Contains;
using stereo::testing::TempFolder;

inline constexpr int kWidth = 64;
inline constexpr int kHeight = 48;

// ---------------------------------------------------------------------------------------------
// Fixtures: a small scene with every optional part, and a truth file that goes with it.

inline cv::Mat RandomImage(int type, std::uint64_t seed) {
  cv::Mat image(kHeight, kWidth, type);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  return image;
}

inline CameraModel MakeCamera(double x, bool calibrated) {
  Eigen::Matrix3d K;
  K << 80.25, 0.0, 31.5, 0.0, 80.125, 23.5, 0.0, 0.0, 1.0;
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.1 + x, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(x, 0.02, 0.7);
  CameraModel camera;
  camera.P = ComposeProjection(K, R, t);
  if (calibrated) {
    camera.K = K;
    camera.dist = Distortion{0.1, -0.05, 0.001, -0.002, 0.01};
    camera.R = R;
    camera.t = t;
  }
  return camera;
}

inline Scene MakeScene() {
  Scene scene;
  scene.width = kWidth;
  scene.height = kHeight;
  scene.left = MakeCamera(0.06, true);
  scene.right = MakeCamera(-0.06, false);
  scene.table_z = -0.0125;
  scene.stripes = {"", "", RandomImage(CV_8UC1, 1), RandomImage(CV_8UC1, 2)};
  // Own names, one in a subfolder, to show that names are kept and folders created.
  scene.ambient = StereoImages{"ambient/left.png", "ambient_r.png", RandomImage(CV_8UC3, 3),
                               RandomImage(CV_8UC3, 4)};
  for (int i = 0; i < 2; ++i) {
    LaserFrame frame;
    frame.t = i == 0 ? 0.4 : 1.0 / 3.0;
    frame.pointer_off = {"", "", RandomImage(CV_8UC3, 10 + i), RandomImage(CV_8UC1, 20 + i)};
    frame.pointer_on = {"", "", RandomImage(CV_8UC3, 30 + i), RandomImage(CV_8UC1, 40 + i)};
    scene.laser.push_back(frame);
  }
  return scene;
}

inline SceneTruth MakeTruth() {
  SceneTruth truth;
  truth.objects.push_back({1, "box", {0.52, 0.08, 0.03}, 0.31, {0.20, 0.13, 0.06}});
  truth.objects.push_back({2, "cup", {0.41, -0.1, 0.045}, -1.0 / 3.0, {0.08, 0.08, 0.09}});
  truth.laser.push_back({0.4, Eigen::Vector3d(0.5, 0.05, 0.06), Eigen::Vector2d(31.25, 24.1),
                         Eigen::Vector2d(28.0, 24.1), 1});
  truth.laser.push_back({1.0 / 3.0, std::nullopt, std::nullopt, std::nullopt, -1});
  for (int i = 0; i < 5; ++i) {
    truth.segments_left.push_back({3 + i, 12 + i, 1, 20, {10.25, 10.5 + i, 1.0 / 3.0}});
    truth.segments_right.push_back({10 + i, 12 + i, i == 4 ? 0 : 1, 21, {8.0, 8.125, -0.0}});
  }
  truth.pairs = {{3, 10}, {4, 11}, {7, 14}};
  return truth;
}

// ---------------------------------------------------------------------------------------------
// Bit-exact comparisons.

inline void ExpectSameBits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::bit_cast<std::uint64_t>(a), std::bit_cast<std::uint64_t>(b))
      << what << ": " << a << " vs " << b;
}

template <typename A, typename B>
inline void ExpectSameNumbers(const A& a, const B& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (std::size_t i = 0; i < static_cast<std::size_t>(a.size()); ++i) {
    ExpectSameBits(a.data()[i], b.data()[i], what + "[" + std::to_string(i) + "]");
  }
}

template <typename T>
inline void ExpectSameOptional(const std::optional<T>& a, const std::optional<T>& b,
                               const std::string& what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) ExpectSameNumbers(*a, *b, what);
}

inline void ExpectSameCamera(const CameraModel& a, const CameraModel& b, const std::string& what) {
  ExpectSameNumbers(a.P, b.P, what + ".P");
  ExpectSameOptional(a.K, b.K, what + ".K");
  ExpectSameOptional(a.dist, b.dist, what + ".dist");
  ExpectSameOptional(a.R, b.R, what + ".R");
  ExpectSameOptional(a.t, b.t, what + ".t");
}

inline void ExpectSameImage(const cv::Mat& a, const cv::Mat& b, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  ASSERT_EQ(a.type(), b.type()) << what;
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0) << what;
}

inline void ExpectSameImages(const StereoImages& a, const StereoImages& b,
                             const std::string& what) {
  EXPECT_EQ(a.left_file, b.left_file) << what;
  EXPECT_EQ(a.right_file, b.right_file) << what;
  ExpectSameImage(a.left, b.left, what + ".left");
  ExpectSameImage(a.right, b.right, what + ".right");
}

inline void ExpectSameTruth(const SceneTruth& a, const SceneTruth& b) {
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (std::size_t i = 0; i < a.objects.size(); ++i) {
    EXPECT_EQ(a.objects[i].id, b.objects[i].id);
    EXPECT_EQ(a.objects[i].class_name, b.objects[i].class_name);
    ExpectSameNumbers(a.objects[i].center, b.objects[i].center, "center");
    ExpectSameBits(a.objects[i].yaw, b.objects[i].yaw, "yaw");
    ExpectSameNumbers(a.objects[i].size, b.objects[i].size, "size");
  }
  ASSERT_EQ(a.laser.size(), b.laser.size());
  for (std::size_t i = 0; i < a.laser.size(); ++i) {
    ExpectSameBits(a.laser[i].t, b.laser[i].t, "laser t");
    ExpectSameOptional(a.laser[i].point, b.laser[i].point, "laser point");
    ExpectSameOptional(a.laser[i].left, b.laser[i].left, "laser left");
    ExpectSameOptional(a.laser[i].right, b.laser[i].right, "laser right");
    EXPECT_EQ(a.laser[i].object, b.laser[i].object);
  }
  for (const auto& [sa, sb] : {std::pair(&a.segments_left, &b.segments_left),
                               std::pair(&a.segments_right, &b.segments_right)}) {
    ASSERT_EQ(sa->size(), sb->size());
    for (std::size_t i = 0; i < sa->size(); ++i) {
      EXPECT_EQ((*sa)[i].id, (*sb)[i].id);
      EXPECT_EQ((*sa)[i].stripe, (*sb)[i].stripe);
      EXPECT_EQ((*sa)[i].object, (*sb)[i].object);
      EXPECT_EQ((*sa)[i].y_first, (*sb)[i].y_first);
      ExpectSameNumbers((*sa)[i].x, (*sb)[i].x, "segment x");
    }
  }
  ASSERT_EQ(a.pairs.size(), b.pairs.size());
  for (std::size_t i = 0; i < a.pairs.size(); ++i) {
    EXPECT_EQ(a.pairs[i].left, b.pairs[i].left);
    EXPECT_EQ(a.pairs[i].right, b.pairs[i].right);
  }
}

// Staging folders and temporary files are hidden siblings ".NAME.tmp-XXXXXX".
inline bool HasHiddenSibling(const fs::path& parent) {
  for (const auto& entry : fs::directory_iterator(parent)) {
    if (entry.path().filename().string().front() == '.') return true;
  }
  return false;
}

}  // namespace stereo::fixtures
