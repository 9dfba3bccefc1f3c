// Segmentation mechanics on point sets made by hand: table points removed, separate objects
// apart, a yawed box's footprint rectangle, small clusters dropped, bad options refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>
#include <random>

#include "stereo/segmentation.hpp"

namespace {

// Stripe-like polylines over the top of a box (centre xy, yaw, size, height), 1 cm apart.
void AddBoxTop(std::vector<stereo::StripePolyline>& out, const Eigen::Vector2d& xy, double yaw,
               const Eigen::Vector2d& size, double height) {
  const Eigen::Rotation2Dd rot(yaw);
  for (double u = -size.x() / 2; u <= size.x() / 2 + 1e-9; u += 0.01) {
    stereo::StripePolyline p;
    for (double v = -size.y() / 2; v <= size.y() / 2 + 1e-9; v += 0.002) {
      const Eigen::Vector2d w = xy + rot * Eigen::Vector2d(u, v);
      p.points.emplace_back(w.x(), w.y(), height);
    }
    out.push_back(p);
  }
}

TEST(Segmentation, SeparatesObjectsAndFitsTheirFootprints) {
  // Two box tops 10 cm apart on a table of points: two blobs, centres, sizes, heights and the
  // yaw (modulo pi) of the yawed one within a few millimetres and a degree; the table is removed.
  std::vector<stereo::StripePolyline> polylines;
  AddBoxTop(polylines, {0.40, 0.10}, 0.0, {0.10, 0.06}, 0.05);
  AddBoxTop(polylines, {0.60, -0.05}, 0.5, {0.16, 0.10}, 0.03);
  stereo::StripePolyline table;
  for (double x = 0.2; x < 0.9; x += 0.004) table.points.emplace_back(x, 0.3, 0.0005);
  polylines.push_back(table);
  stereo::SegmentationOptions options;
  const auto s = stereo::SegmentObjects(polylines, options);
  ASSERT_TRUE(s.has_value());
  ASSERT_EQ(s->blobs.size(), 2u);
  EXPECT_EQ(s->table_points, static_cast<int>(table.points.size()));
  const auto& big = s->blobs[0];  // the larger box has more points
  EXPECT_NEAR(big.centroid.x(), 0.60, 0.003);
  EXPECT_NEAR(big.centroid.y(), -0.05, 0.003);
  EXPECT_NEAR(big.height, 0.03, 1e-9);
  EXPECT_NEAR(std::max(big.size.x(), big.size.y()), 0.16, 0.005);
  EXPECT_NEAR(std::min(big.size.x(), big.size.y()), 0.10, 0.005);
  const double yaw_error =
      std::fmod(std::abs(big.yaw - 0.5) + std::numbers::pi / 4, std::numbers::pi / 2) -
      std::numbers::pi / 4;
  EXPECT_LT(std::abs(yaw_error), 1.0 * std::numbers::pi / 180);
  EXPECT_NEAR(s->blobs[1].height, 0.05, 1e-9);
  EXPECT_GE(s->blobs[1].footprint_hull.size(), 4u);
}

TEST(Segmentation, DropsSmallClustersAndOutliers) {
  // A handful of floating points is noise, a point 10 m away an outlier; nothing survives.
  std::vector<stereo::StripePolyline> polylines(1);
  std::mt19937 engine(4);
  std::uniform_real_distribution<double> u(0.3, 0.8);
  for (int i = 0; i < 10; ++i) polylines[0].points.emplace_back(u(engine), u(engine) - 0.5, 0.1);
  polylines[0].points.emplace_back(10.0, 0.0, 0.5);
  const auto s = stereo::SegmentObjects(polylines, {});
  ASSERT_TRUE(s.has_value());
  EXPECT_TRUE(s->blobs.empty());
  EXPECT_EQ(s->outliers, 1);
  EXPECT_EQ(s->labels.size(), 11u);
}

TEST(Segmentation, BadOptionsAreRefused) {
  // A zero radius or a NaN table height is an Error naming the option.
  stereo::SegmentationOptions bad;
  bad.cluster_radius_m = 0.0;
  const auto a = stereo::SegmentObjects({}, bad);
  ASSERT_FALSE(a.has_value());
  EXPECT_NE(a.error().message.find("cluster_radius_m"), std::string::npos);
  bad = {};
  bad.table_z = std::nan("");
  EXPECT_FALSE(stereo::SegmentObjects({}, bad).has_value());
  EXPECT_TRUE(stereo::SegmentObjects({}, {}).has_value());  // no points: no blobs, no error
}

}  // namespace
