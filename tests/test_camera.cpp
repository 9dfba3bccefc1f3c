// Camera model identities (camera.hpp): P = K [R | t] projects like K (R X + t), the centre is
// P's null vector, and ValidateCamera refuses exactly the matrices that are not finite cameras.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <random>

#include "stereo/camera.hpp"
#include "temp_folder.hpp"

namespace stereo {
namespace {

using testing::Contains;

// A plausible camera a metre or so from the origin: focal lengths 300..900 px, principal point
// near the centre of a 640x486 image, a random rotation and translation.
struct RandomCamera {
  Eigen::Matrix3d K;
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
};

// Draws one after another (function arguments would be evaluated in an unspecified order).
Eigen::Vector3d RandomVector(std::mt19937& rng, std::uniform_real_distribution<double>& d) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = d(rng);
  return v;
}

RandomCamera MakeRandomCamera(std::mt19937& rng) {
  std::uniform_real_distribution<double> focal(300.0, 900.0), offset(-20.0, 20.0), unit(-1.0, 1.0);
  RandomCamera camera;
  camera.K << focal(rng), 0.01 * offset(rng), 320.0 + offset(rng),  //
      0.0, focal(rng), 243.0 + offset(rng),                         //
      0.0, 0.0, 1.0;
  Eigen::Vector4d xyzw;
  for (int i = 0; i < 4; ++i) xyzw(i) = unit(rng);
  camera.R = Eigen::Quaterniond(xyzw).normalized().toRotationMatrix();
  camera.t = RandomVector(rng, unit);
  camera.t.z() = 1.0 + 0.5 * camera.t.z();
  return camera;
}

constexpr int kTrials = 200;

// ProjectPoint(K [R | t], X) is the dehomogenised K (R X + t), to rounding.
TEST(Camera, ProjectPointMatchesComposedProjection) {
  std::mt19937 rng(1234);
  std::uniform_real_distribution<double> coordinate(-0.5, 0.5);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomCamera camera = MakeRandomCamera(rng);
    const Matrix34d P = ComposeProjection(camera.K, camera.R, camera.t);
    const Eigen::Vector3d X = RandomVector(rng, coordinate);
    const Eigen::Vector3d x = camera.K * (camera.R * X + camera.t);
    if (std::abs(x.z()) < 1e-3) continue;  // near the principal plane: pixels blow up
    const Eigen::Vector2d expected = x.hnormalized();
    const Eigen::Vector2d pixel = ProjectPoint(P, X);
    EXPECT_LT((pixel - expected).norm(), 1e-9 * (1.0 + expected.norm())) << "trial " << trial;
  }
}

// P (C, 1) = 0 for C = CameraCentre(P), and C = -R^T t for P = K [R | t].
TEST(Camera, CentreIsTheNullVectorOfP) {
  std::mt19937 rng(5678);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomCamera camera = MakeRandomCamera(rng);
    const Matrix34d P = ComposeProjection(camera.K, camera.R, camera.t);
    const Eigen::Vector3d centre = CameraCentre(P);
    const Eigen::Vector3d expected = -camera.R.transpose() * camera.t;
    EXPECT_LT((centre - expected).norm(), 1e-9) << "trial " << trial;
    EXPECT_LT((P * centre.homogeneous()).norm(), 1e-9 * P.norm()) << "trial " << trial;
  }
}

// P and s P are the same camera: same pixels, same centre, both valid, for any scale s.
TEST(Camera, ProjectionIsScaleInvariant) {
  std::mt19937 rng(91011);
  for (int trial = 0; trial < kTrials; ++trial) {
    const RandomCamera camera = MakeRandomCamera(rng);
    const Matrix34d P = ComposeProjection(camera.K, camera.R, camera.t);
    const Eigen::Vector3d X(0.1, -0.2, 0.05);
    for (double scale : {-1.0, 1e-6, 1e6}) {
      const Matrix34d scaled = scale * P;
      EXPECT_LT((ProjectPoint(scaled, X) - ProjectPoint(P, X)).norm(), 1e-6);
      EXPECT_LT((CameraCentre(scaled) - CameraCentre(P)).norm(), 1e-9);
      EXPECT_TRUE(ValidateCamera(CameraModel{scaled, {}, {}, {}, {}}, "cameras.left").has_value());
    }
  }
}

CameraModel ValidCamera() {
  std::mt19937 rng(42);
  const RandomCamera random = MakeRandomCamera(rng);
  CameraModel camera;
  camera.P = ComposeProjection(random.K, random.R, random.t);
  camera.K = random.K;
  camera.dist = Distortion{0.1, -0.05, 0.001, -0.002, 0.01};
  camera.R = random.R;
  camera.t = random.t;
  return camera;
}

// A calibrated camera with all its optional parts passes.
TEST(Camera, ValidateAcceptsAFiniteCamera) {
  EXPECT_TRUE(ValidateCamera(ValidCamera(), "cameras.left").has_value());
}

// Non-finite, rank-deficient and infinite cameras are refused with the camera's name and why.
TEST(Camera, ValidateRefusesWhatIsNotAFiniteCamera) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* why;
    CameraModel camera;
    const char* expected;
  };
  std::vector<Case> cases;
  {
    CameraModel camera = ValidCamera();
    camera.P(1, 2) = nan;
    cases.push_back({"NaN in P", camera, "cameras.left.P must be 12 finite numbers"});
  }
  {
    CameraModel camera = ValidCamera();
    camera.P.setZero();
    cases.push_back({"zero P", camera, "cameras.left.P is rank-deficient"});
  }
  {
    CameraModel camera = ValidCamera();
    camera.P.row(2) = 2.0 * camera.P.row(0);  // rank 2
    cases.push_back({"two proportional rows", camera, "cameras.left.P is rank-deficient"});
  }
  {
    CameraModel camera = ValidCamera();
    camera.P << 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1;  // affine camera: rank 3, M singular
    cases.push_back({"camera at infinity", camera, "cameras.left.P has a singular left 3x3 block"});
  }
  {
    CameraModel camera = ValidCamera();
    (*camera.K)(0, 0) = std::numeric_limits<double>::infinity();
    cases.push_back({"infinite K", camera, "cameras.left.K"});
  }
  {
    CameraModel camera = ValidCamera();
    (*camera.dist)[4] = nan;
    cases.push_back({"NaN distortion", camera, "cameras.left.dist"});
  }
  {
    CameraModel camera = ValidCamera();
    (*camera.R)(2, 2) = nan;
    cases.push_back({"NaN R", camera, "cameras.left.R"});
  }
  {
    CameraModel camera = ValidCamera();
    (*camera.t)(1) = nan;
    cases.push_back({"NaN t", camera, "cameras.left.t"});
  }
  for (const Case& c : cases) {
    SCOPED_TRACE(c.why);
    const Expected<void> valid = ValidateCamera(c.camera, "cameras.left");
    ASSERT_FALSE(valid.has_value());
    EXPECT_TRUE(Contains(valid.error().message, c.expected));
  }
}

}  // namespace
}  // namespace stereo
