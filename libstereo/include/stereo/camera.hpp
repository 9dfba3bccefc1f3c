// Camera models: the 3x4 projection matrix the whole 2D-to-3D transfer rests on.
//
// Paper, "Vision system: coordinate transfer": each camera is one 3x4 matrix P that maps
// homogeneous world points (metres, robot base frame) to homogeneous pixels; no intrinsics are
// needed. Where a calibration knows them, K, the distortion (k1 k2 p1 p2 k3, OpenCV's order) and
// the pose R, t (camera_from_world, P = K [R | t]) travel with P. Pixel (0, 0) is the centre of
// the top-left pixel, x right, y down. See docs/conventions.md.
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>

#include "stereo/expected.hpp"

namespace stereo {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

// k1 k2 p1 p2 k3, OpenCV's order and meaning (applied to normalised camera coordinates).
using Distortion = std::array<double, 5>;

struct CameraModel {
  Matrix34d P = Matrix34d::Zero();   // world -> homogeneous pixels
  std::optional<Eigen::Matrix3d> K;  // intrinsics, when known
  std::optional<Distortion> dist;    // lens distortion, when known
  std::optional<Eigen::Matrix3d> R;  // camera_from_world rotation, when known
  std::optional<Eigen::Vector3d> t;  // camera_from_world translation (metres), when known
};

// Checks that P is 12 finite numbers of rank 3 whose left 3x3 block is invertible (a finite
// camera), and that the optional parts are finite. `name` is used in the message
// ("cameras.left.P: ...").
Expected<void> ValidateCamera(const CameraModel& camera, const std::string& name);

// Pixel of a world point through P (no distortion). Points on the camera's principal plane
// (w == 0) give non-finite pixels.
Eigen::Vector2d ProjectPoint(const Matrix34d& P, const Eigen::Vector3d& point_in_world);

// P = K [R | t].
Matrix34d ComposeProjection(const Eigen::Matrix3d& K, const Eigen::Matrix3d& camera_from_world_R,
                            const Eigen::Vector3d& camera_from_world_t);

// The camera centre C (world frame, metres): the right null vector of P.
Eigen::Vector3d CameraCentre(const Matrix34d& P);

// True when the camera has a distortion coefficient other than zero.
bool HasDistortion(const CameraModel& camera);

// Two matrices scaled alike: each divided by the norm of its left 3x3 block's third row.
struct ScaledPair {
  Matrix34d left;
  Matrix34d right;
};

// The scaled pair when its rows are epipolar lines, i.e. the scaled matrices agree in their
// second and third rows to `tolerance` times the left one's norm; nothing otherwise (also for a
// matrix whose third row vanishes). Then x_left - x_right = (left(0, 3) - right(0, 3)) / depth
// plus terms of the first rows' difference.
std::optional<ScaledPair> RowAlignedPair(const Matrix34d& P_left, const Matrix34d& P_right,
                                         double tolerance);

}  // namespace stereo
