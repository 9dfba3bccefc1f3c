// A rendered marker run for the DLT suites: two cameras above the table looking at the work
// area, and a grid of marker positions in the robot frame (metres) with their pixels.
#pragma once

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "stereo/camera.hpp"

namespace stereo::testing {

// camera_from_world of a camera at `centre` looking at `target`, image y roughly along -Z.
inline Matrix34d LookAt(const Eigen::Matrix3d& K, const Eigen::Vector3d& centre,
                        const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - centre).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d R;
  R.row(0) = x.transpose();
  R.row(1) = y.transpose();
  R.row(2) = z.transpose();
  return ComposeProjection(K, R, -R * centre);
}

struct MarkerRunRig {
  Eigen::Matrix3d K_left = (Eigen::Matrix3d() << 620, 0.4, 321, 0, 618, 243, 0, 0, 1).finished();
  Eigen::Matrix3d K_right = (Eigen::Matrix3d() << 605, 0, 330, 0, 607, 238, 0, 0, 1).finished();
  Matrix34d P_left = LookAt(K_left, {-0.1, 0.08, 0.9}, {0.5, 0.0, 0.05});
  Matrix34d P_right = LookAt(K_right, {-0.1, -0.08, 0.9}, {0.5, 0.0, 0.05});
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Vector2d> left, right;

  // The arm's grid: x 0.35..0.65, y -0.15..0.15 (0.1 apart), z 0, 0.1, 0.2 (48 positions);
  // pixels with Gaussian noise of `noise_px` in x and y (fixed seed).
  void Run(double noise_px, unsigned seed) {
    std::mt19937 random(seed);
    std::normal_distribution<double> noise(0.0, noise_px);
    for (double x = 0.35; x < 0.66; x += 0.1) {
      for (double y = -0.15; y < 0.16; y += 0.1) {
        for (double z = 0.0; z < 0.21; z += 0.1) {
          const Eigen::Vector3d X(x, y, z);
          points.push_back(X);
          left.push_back(ProjectPoint(P_left, X) + Eigen::Vector2d(noise(random), noise(random)));
          right.push_back(ProjectPoint(P_right, X) + Eigen::Vector2d(noise(random), noise(random)));
        }
      }
    }
  }
};

}  // namespace stereo::testing
