// stereo/dlt.hpp: the paper's 3x4 matrices from a marker run, their decomposition, the
// triangulation they give, and the degenerate configurations that must be refused.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "dlt_fixtures.hpp"
#include "stereo/dlt.hpp"
#include "stereo/triangulate.hpp"

namespace {

using stereo::testing::MarkerRunRig;

// P / |P| with the sign of `reference`, for comparing matrices that are equal up to scale.
stereo::Matrix34d Normalised(const stereo::Matrix34d& P, const stereo::Matrix34d& reference) {
  const stereo::Matrix34d unit = P / P.norm();
  return (unit.cwiseProduct(reference).sum() < 0 ? -unit : unit);
}

TEST(Dlt, NoiseFreeMarkerRunRecoversBothMatrices) {
  // 48 noise-free positions: each matrix reprojects every point to < 0.05 px (the bound),
  // equals the true one up to scale, and decomposes into the true K, R, t.
  MarkerRunRig rig;
  rig.Run(0.0, 1);
  for (int side = 0; side < 2; ++side) {
    const auto& pixels = side ? rig.right : rig.left;
    const stereo::Matrix34d& truth = side ? rig.P_right : rig.P_left;
    const auto estimate = stereo::EstimateProjection(rig.points, pixels);
    ASSERT_TRUE(estimate.has_value()) << estimate.error().message;
    std::printf("noise-free DLT, %s: max reprojection %.2e px\n", side ? "right" : "left",
                estimate->max_px);
    EXPECT_LT(estimate->max_px, 0.05);
    EXPECT_LT((Normalised(estimate->P, truth) - truth / truth.norm()).norm(), 1e-9);
    const auto d = stereo::DecomposeProjection(estimate->P);
    ASSERT_TRUE(d.has_value());
    const auto true_d = stereo::DecomposeProjection(truth);
    ASSERT_TRUE(true_d.has_value());
    EXPECT_LT((d->K - (side ? rig.K_right : rig.K_left)).norm(), 1e-6);
    EXPECT_LT((d->R - true_d->R).norm(), 1e-9);
    EXPECT_NEAR(d->R.determinant(), 1.0, 1e-12);
    EXPECT_LT((d->t - true_d->t).norm(), 1e-9);
    EXPECT_LT((Normalised(stereo::ComposeProjection(d->K, d->R, d->t), estimate->P) -
               estimate->P / estimate->P.norm())
                  .norm(),
              1e-12);
  }
}

TEST(Dlt, NoisyMarkerRunTriangulatesNearlyAsWellAsTheTrueMatrices) {
  // 0.3 px noise (seed 17): the refinement lowers the reprojection RMS below the linear one and
  // to about the noise; triangulating the noisy pixels through the estimated matrices is within
  // 1.3 times the error through the true ones (the matrices add little to the pixel noise).
  MarkerRunRig rig;
  rig.Run(0.3, 17);
  const auto left = stereo::EstimateProjection(rig.points, rig.left);
  const auto right = stereo::EstimateProjection(rig.points, rig.right);
  const auto linear = stereo::EstimateProjection(rig.points, rig.left, {.refine = false});
  ASSERT_TRUE(left.has_value() && right.has_value() && linear.has_value());
  EXPECT_LE(left->rms_px, linear->rms_px);
  EXPECT_NEAR(left->rms_px, std::sqrt(2.0) * 0.3, 0.1);
  double estimated = 0.0, ideal = 0.0, worst = 0.0;
  for (std::size_t i = 0; i < rig.points.size(); ++i) {
    const auto a =
        stereo::TriangulatePoint(left->P, rig.left[i], right->P, rig.right[i], /*refine=*/true);
    const auto b =
        stereo::TriangulatePoint(rig.P_left, rig.left[i], rig.P_right, rig.right[i], true);
    ASSERT_TRUE(a.has_value() && b.has_value());
    const double e = (a->point_in_world - rig.points[i]).norm();
    estimated += e * e;
    ideal += (b->point_in_world - rig.points[i]).squaredNorm();
    worst = std::max(worst, e);
  }
  const double n = static_cast<double>(rig.points.size());
  const double rms_mm = 1000 * std::sqrt(estimated / n), ideal_mm = 1000 * std::sqrt(ideal / n);
  std::printf(
      "0.3 px DLT: reprojection RMS %.3f px (left, linear %.3f), %.3f px (right); "
      "triangulation RMS %.3f mm (max %.3f mm), through the true matrices %.3f mm\n",
      left->rms_px, linear->rms_px, right->rms_px, rms_mm, 1000 * worst, ideal_mm);
  EXPECT_LT(rms_mm, 1.3 * ideal_mm);
}

TEST(Dlt, DegenerateConfigurationsAreRefused) {
  // Too few, coplanar, coincident, non-finite and mismatched inputs: an Error saying
  // "degenerate configuration", never a matrix.
  MarkerRunRig rig;
  rig.Run(0.0, 1);
  const auto expect_degenerate = [](const std::vector<Eigen::Vector3d>& X,
                                    const std::vector<Eigen::Vector2d>& x, const char* what) {
    const auto estimate = stereo::EstimateProjection(X, x);
    ASSERT_FALSE(estimate.has_value()) << what;
    EXPECT_EQ(estimate.error().message.rfind("degenerate configuration", 0), 0u)
        << what << ": " << estimate.error().message;
  };
  expect_degenerate({rig.points.begin(), rig.points.begin() + 5},
                    {rig.left.begin(), rig.left.begin() + 5}, "five points");
  std::vector<Eigen::Vector3d> flat;
  std::vector<Eigen::Vector2d> flat_pixels;
  for (std::size_t i = 0; i < rig.points.size(); ++i) {
    if (rig.points[i].z() == 0.0) {
      flat.push_back(rig.points[i]);
      flat_pixels.push_back(rig.left[i]);
    }
  }
  ASSERT_EQ(flat.size(), 16u);
  expect_degenerate(flat, flat_pixels, "coplanar");
  auto twice = rig.points;
  twice[7] = twice[3];
  expect_degenerate(twice, rig.left, "duplicated point");
  auto nan = rig.left;
  nan[2].x() = std::numeric_limits<double>::quiet_NaN();
  expect_degenerate(rig.points, nan, "NaN pixel");
  expect_degenerate(rig.points, {rig.left.begin(), rig.left.end() - 1}, "count mismatch");
  EXPECT_FALSE(stereo::DecomposeProjection(stereo::Matrix34d::Zero()).has_value());
}

}  // namespace
