// Segmentation mechanics on point sets made by hand: table points removed, separate objects
// apart (also two in a row along the stripes, closer than the cluster radius), a yawed box's
// footprint rectangle, small clusters dropped, bad options refused; thin objects below the table
// band found from a noisy table and not invented from noise alone; a ridge of the ambient images
// lying on the table made a thin object.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>

#include "segmentation_internal.hpp"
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
  for (double x = 0.2; x < 0.9; x += 0.002) table.points.emplace_back(x, 0.3, 0.0005);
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

TEST(Segmentation, ObjectsInARowAlongTheStripesStayApart) {
  // Two box tops 2 cm apart, closer than cluster_radius_m: one behind the other along the
  // stripes (which run along world Y here) they are two blobs, since no point of one lies side
  // by side with a point of the other; plain Euclidean clustering joins them. Side by side across
  // the stripes, 2 cm apart, they are one blob either way: the rule is about the stripes'
  // direction only.
  std::vector<stereo::StripePolyline> in_a_row;
  AddBoxTop(in_a_row, {0.40, 0.00}, 0.0, {0.08, 0.06}, 0.05);
  AddBoxTop(in_a_row, {0.40, 0.08}, 0.0, {0.08, 0.06}, 0.05);
  stereo::SegmentationOptions options;
  const auto apart = stereo::SegmentObjects(in_a_row, options);
  ASSERT_TRUE(apart.has_value());
  ASSERT_EQ(apart->blobs.size(), 2u);
  for (const stereo::Blob& b : apart->blobs) {
    EXPECT_NEAR(std::max(b.size.x(), b.size.y()), 0.08, 0.005);
    EXPECT_NEAR(std::min(b.size.x(), b.size.y()), 0.06, 0.005);
  }
  stereo::SegmentationOptions euclidean = options;
  euclidean.cluster_max_along_stripe_m = 0.0;
  const auto joined = stereo::SegmentObjects(in_a_row, euclidean);
  ASSERT_TRUE(joined.has_value());
  EXPECT_EQ(joined->blobs.size(), 1u);

  std::vector<stereo::StripePolyline> side_by_side;
  AddBoxTop(side_by_side, {0.40, 0.00}, 0.0, {0.06, 0.08}, 0.05);
  AddBoxTop(side_by_side, {0.48, 0.00}, 0.0, {0.06, 0.08}, 0.05);
  const auto across = stereo::SegmentObjects(side_by_side, options);
  ASSERT_TRUE(across.has_value());
  EXPECT_EQ(across->blobs.size(), 1u);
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
  EXPECT_EQ(s->jump_points, 10);  // centimetres apart row by row: no surface
  EXPECT_EQ(s->labels.size(), 11u);
}

TEST(Segmentation, PointsStrungAcrossADepthJumpDoNotJoinTwoObjects) {
  // Two box tops 6 cm apart; one stripe runs down the side of the first onto the table, then
  // (no break in the image) straight up to the top of the second: the rows in between
  // triangulate to points 1 cm apart across the gap. They are dropped, and the boxes stay two
  // blobs; keeping every point (max_row_step_m = 0) joins them into one.
  std::vector<stereo::StripePolyline> polylines;
  AddBoxTop(polylines, {0.40, 0.00}, 0.0, {0.08, 0.08}, 0.05);
  AddBoxTop(polylines, {0.54, 0.00}, 0.0, {0.08, 0.08}, 0.05);
  stereo::StripePolyline across;
  for (double z = 0.05; z > 0.0; z -= 0.002) across.points.emplace_back(0.44, 0.0, z);
  for (double x = 0.44; x < 0.50 - 1e-9; x += 0.01) {  // the strung rows
    across.points.emplace_back(x, 0.0, 0.05 * (x - 0.44) / 0.06);
  }
  for (double x = 0.50; x < 0.58; x += 0.002) across.points.emplace_back(x, 0.0, 0.05);
  polylines.push_back(across);
  stereo::SegmentationOptions options;
  const auto s = stereo::SegmentObjects(polylines, options);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->blobs.size(), 2u);
  EXPECT_GE(s->jump_points, 4);
  options.max_row_step_m = 0.0;
  const auto joined = stereo::SegmentObjects(polylines, options);
  ASSERT_TRUE(joined.has_value());
  EXPECT_EQ(joined->blobs.size(), 1u);
  EXPECT_EQ(joined->jump_points, 0);
}

TEST(Segmentation, ABlobNeedsTwoStripesAndASmallOneMustBeWide) {
  // 30 points on two stripes 2.5 cm apart (a small ball far away) make a blob; 30 points on one
  // stripe, a line on the table, do not; neither would at min_points alone (40).
  auto stripe = [](double y, int n) {
    stereo::StripePolyline p;
    for (int i = 0; i < n; ++i) p.points.emplace_back(0.5 + 0.002 * i, y, 0.03);
    return p;
  };
  const std::vector<stereo::StripePolyline> two = {stripe(0.0, 15), stripe(0.025, 15)};
  const std::vector<stereo::StripePolyline> one = {stripe(0.0, 30)};
  const auto wide = stereo::SegmentObjects(two, {});
  const auto line = stereo::SegmentObjects(one, {});
  ASSERT_TRUE(wide.has_value() && line.has_value());
  EXPECT_EQ(wide->blobs.size(), 1u);
  EXPECT_TRUE(line->blobs.empty());
  // 60 points of one stripe strung through the air (a wrong pair) are no blob either, unless one
  // polyline is allowed to make one.
  const std::vector<stereo::StripePolyline> strung = {stripe(0.0, 60)};
  stereo::SegmentationOptions one_polyline;
  one_polyline.min_polylines = 1;
  const auto air = stereo::SegmentObjects(strung, {});
  const auto allowed = stereo::SegmentObjects(strung, one_polyline);
  ASSERT_TRUE(air.has_value() && allowed.has_value());
  EXPECT_TRUE(air->blobs.empty());
  EXPECT_EQ(allowed->blobs.size(), 1u);
  stereo::SegmentationOptions strict;
  strict.min_points_wide = 40;
  const auto none = stereo::SegmentObjects(two, strict);
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->blobs.empty());
}

TEST(Segmentation, BadOptionsAreRefused) {
  // A zero radius, a NaN table height, a negative row step, a NaN width or a negative
  // along-stripe offset is an Error naming the option.
  stereo::SegmentationOptions bad;
  bad.cluster_radius_m = 0.0;
  const auto a = stereo::SegmentObjects({}, bad);
  ASSERT_FALSE(a.has_value());
  EXPECT_NE(a.error().message.find("cluster_radius_m"), std::string::npos);
  bad = {};
  bad.table_z = std::nan("");
  EXPECT_FALSE(stereo::SegmentObjects({}, bad).has_value());
  bad = {};
  bad.max_row_step_m = -0.001;
  const auto b = stereo::SegmentObjects({}, bad);
  ASSERT_FALSE(b.has_value());
  EXPECT_NE(b.error().message.find("max_row_step_m"), std::string::npos);
  bad = {};
  bad.min_width_m = std::nan("");
  EXPECT_FALSE(stereo::SegmentObjects({}, bad).has_value());
  bad = {};
  bad.cluster_max_along_stripe_m = -0.001;
  const auto c = stereo::SegmentObjects({}, bad);
  ASSERT_FALSE(c.has_value());
  EXPECT_NE(c.error().message.find("cluster_max_along_stripe_m"), std::string::npos);
  EXPECT_TRUE(stereo::SegmentObjects({}, {}).has_value());  // no points: no blobs, no error
}

// Stripes on a noisy table (Gaussian heights, sigma in metres), parallel to world X, 2 cm apart
// from y0 on, a point every 2 mm from x = 0.30 to 0.70; where a straw (diameter d, along world Y
// at x = straw_x, from y = -0.1 to 0.1) lies, the stripe runs over its upper half.
std::vector<stereo::StripePolyline> NoisyTable(double sigma, std::uint32_t seed,
                                               std::optional<double> straw_x, double d = 0.006) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> noise(0.0, sigma);
  std::vector<stereo::StripePolyline> polylines;
  for (double y = -0.15; y <= 0.15 + 1e-9; y += 0.02) {
    stereo::StripePolyline p;
    for (double x = 0.30; x <= 0.70 + 1e-9; x += 0.002) {
      double z = noise(engine);
      if (straw_x && std::abs(x - *straw_x) < d / 2 && std::abs(y) < 0.1) {
        const double dx = x - *straw_x;
        z += d / 2 + std::sqrt(d * d / 4 - dx * dx);
      }
      p.points.emplace_back(x, y, z);
    }
    polylines.push_back(p);
  }
  return polylines;
}

TEST(Segmentation, FindsAStrawBelowTheTableBand) {
  // A 6 mm straw across ten stripes of a table with 0.8 mm noise: below above_table_m (6 mm),
  // so the first pass leaves it; the thin-object pass makes it one blob along world Y, its
  // centroid within 2 mm of the axis and 1 cm of the middle, its yaw within 3 degrees.
  const auto polylines = NoisyTable(0.0008, 11, 0.50);
  const auto s = stereo::SegmentObjects(polylines, {});
  ASSERT_TRUE(s.has_value());
  ASSERT_EQ(s->blobs.size(), 1u);
  EXPECT_EQ(s->thin_objects, 1);
  const stereo::Blob& straw = s->blobs[0];
  EXPECT_NEAR(straw.centroid.x(), 0.50, 0.002);
  EXPECT_NEAR(straw.centroid.y(), 0.0, 0.01);
  EXPECT_LT(std::abs(std::abs(straw.yaw) - std::numbers::pi / 2), 3.0 * std::numbers::pi / 180);
  EXPECT_NEAR(straw.size.x(), 0.18, 0.03);  // the stripes from y = -0.09 to 0.09 cross it
  EXPECT_NEAR(straw.height, 0.006, 0.003);
  // Without the pass, nothing.
  stereo::SegmentationOptions off;
  off.find_thin_objects = false;
  EXPECT_TRUE(stereo::SegmentObjects(polylines, off)->blobs.empty());
  // A thin object is no higher than it is thick: with 80 % of its points required below 4 mm,
  // this 6 mm straw's (most stand 5 to 6 mm) are too high.
  stereo::SegmentationOptions flat;
  flat.thin_max_typical_height_m = 0.004;
  EXPECT_TRUE(stereo::SegmentObjects(polylines, flat)->blobs.empty());
}

TEST(Segmentation, InventsNoThinObjectFromTableNoise) {
  // The same noisy table without a straw, over ten seeds: no blob at all.
  for (std::uint32_t seed = 20; seed < 30; ++seed) {
    const auto s = stereo::SegmentObjects(NoisyTable(0.0008, seed, std::nullopt), {});
    ASSERT_TRUE(s.has_value());
    EXPECT_TRUE(s->blobs.empty()) << "seed " << seed;
  }
}

TEST(Segmentation, AStrawInTheNoiseIsNotFound) {
  // A 2 mm "straw" on a table with 1.5 mm noise is within the noise: not a thin object (the
  // pass measures the noise rather than trusting a fixed height).
  const auto s = stereo::SegmentObjects(NoisyTable(0.0015, 12, 0.50, 0.002), {});
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->thin_objects, 0);
}

TEST(Segmentation, BadThinObjectOptionsAreRefused) {
  // Each thin-object option out of range is an Error naming it.
  auto refused = [](auto change, const char* name) {
    stereo::SegmentationOptions o;
    change(o);
    const auto s = stereo::SegmentObjects({}, o);
    ASSERT_FALSE(s.has_value()) << name;
    EXPECT_NE(s.error().message.find(name), std::string::npos) << s.error().message;
  };
  refused([](auto& o) { o.thin_noise_k = -1; }, "thin_noise_k");
  refused([](auto& o) { o.thin_max_height_m = 0.001; }, "thin_max_height_m");
  refused([](auto& o) { o.thin_cluster_radius_m = 0; }, "thin_cluster_radius_m");
  refused([](auto& o) { o.thin_line_band_m = 0; }, "thin_line_band_m");
  refused([](auto& o) { o.thin_max_typical_height_m = 0; }, "thin_max_typical_height_m");
  refused([](auto& o) { o.thin_max_polyline_share = 0; }, "thin_max_polyline_share");
  refused([](auto& o) { o.viewpoint = Eigen::Vector3d(0, std::nan(""), 0); }, "viewpoint");
}

}  // namespace

// A ridge of the ambient images triangulated: points every 2 mm along world Y at x, from y0 to
// y1, at height z.
stereo::StripePolyline Ridge(double x, double y0, double y1, double z) {
  stereo::StripePolyline p;
  for (double y = y0; y <= y1 + 1e-9; y += 0.002) p.points.emplace_back(x, y, z);
  return p;
}

TEST(Segmentation, ARidgeLyingOnTheTableIsAThinObject) {
  // A straw's ridge 4 mm above the table, in two pieces 2 cm apart end to end: one thin object
  // along world Y, 20 cm long. A ridge 5 cm up (a highlight on a can) and one beside a blob (a
  // straw already found there) are not.
  std::vector<stereo::StripePolyline> stripes;
  AddBoxTop(stripes, {0.70, 0.0}, 0.0, {0.06, 0.06}, 0.10);
  const auto first = stereo::SegmentObjects(stripes, {});
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->blobs.size(), 1u);
  const std::vector<stereo::StripePolyline> ridges = {
      Ridge(0.50, -0.10, 0.0, 0.004), Ridge(0.50, 0.02, 0.10, 0.004),
      Ridge(0.60, -0.05, 0.05, 0.05), Ridge(0.715, -0.10, 0.10, 0.004)};
  stereo::Segmentation out = *first;
  stereo::AddRidgeObjects(ridges, {}, out);
  ASSERT_EQ(out.blobs.size(), 2u);
  EXPECT_EQ(out.ridge_objects, 1);
  EXPECT_EQ(out.thin_objects, 1);
  const stereo::Blob& straw = out.blobs[1];
  EXPECT_EQ(straw.id, 1);
  EXPECT_NEAR(straw.centroid.x(), 0.50, 1e-6);
  EXPECT_NEAR(straw.centroid.y(), 0.0, 1e-6);
  EXPECT_NEAR(std::abs(straw.yaw), std::numbers::pi / 2, 1e-6);
  EXPECT_NEAR(straw.size.x(), 0.20, 1e-6);
  EXPECT_NEAR(straw.height, 0.004, 1e-9);
  // A 3 cm ridge is shorter than ridge_min_length_m: nothing.
  stereo::Segmentation none = *first;
  stereo::AddRidgeObjects(std::vector{Ridge(0.50, 0.0, 0.03, 0.004)}, {}, none);
  EXPECT_EQ(none.blobs.size(), 1u);
  // Two pieces 5 cm apart end to end are one straw (ridge_join_gap_m, 7 cm; with 3 cm they were
  // two objects); 9 cm apart, two.
  stereo::Segmentation gap5 = *first, gap9 = *first;
  stereo::AddRidgeObjects(
      std::vector{Ridge(0.50, -0.10, -0.03, 0.004), Ridge(0.50, 0.02, 0.10, 0.004)}, {}, gap5);
  ASSERT_EQ(gap5.blobs.size(), 2u);
  EXPECT_NEAR(gap5.blobs[1].size.x(), 0.20, 1e-6);
  stereo::AddRidgeObjects(
      std::vector{Ridge(0.50, -0.12, -0.05, 0.004), Ridge(0.50, 0.04, 0.12, 0.004)}, {}, gap9);
  EXPECT_EQ(gap9.blobs.size(), 3u);
  // Two pieces 14 cm apart end to end, and a short one between them, within 7 cm of each: one
  // straw from -20 to 12 cm. (Joined longest first, the short piece had joined the first piece
  // only, and the straw was two objects.)
  stereo::Segmentation bridged = *first;
  stereo::AddRidgeObjects(
      std::vector{Ridge(0.50, -0.20, -0.10, 0.004), Ridge(0.50, 0.04, 0.12, 0.004),
                  Ridge(0.50, -0.04, -0.01, 0.004)},
      {}, bridged);
  ASSERT_EQ(bridged.blobs.size(), 2u);
  EXPECT_NEAR(bridged.blobs[1].size.x(), 0.32, 1e-6);
  EXPECT_NEAR(bridged.blobs[1].centroid.y(), -0.04, 1e-6);
}

TEST(Segmentation, ARidgeThatRunsOnBeyondItsObjectKeepsTheRowsAlongIt) {
  // A straw's ridge, 20 cm at 4 mm (101 points), that climbs a neighbour's edge from 2 to 8 cm
  // for 30 more: 77 % of its points lie between the heights, under ridge_min_share (80 %), but
  // all of those from the first to the last. One thin object, the straw's 20 cm.
  std::vector<stereo::StripePolyline> stripes;
  AddBoxTop(stripes, {0.70, 0.0}, 0.0, {0.06, 0.06}, 0.10);
  const auto first = stereo::SegmentObjects(stripes, {});
  ASSERT_TRUE(first.has_value());
  stereo::StripePolyline climbing = Ridge(0.50, -0.10, 0.10, 0.004);
  for (int k = 1; k <= 30; ++k) {
    climbing.points.emplace_back(0.50, 0.10 + 0.002 * k, 0.02 + 0.002 * k);
  }
  stereo::Segmentation out = *first;
  stereo::AddRidgeObjects(std::vector{climbing}, {}, out);
  ASSERT_EQ(out.blobs.size(), 2u);
  EXPECT_EQ(out.ridge_objects, 1);
  EXPECT_NEAR(out.blobs[1].size.x(), 0.20, 1e-6);
  EXPECT_NEAR(out.blobs[1].centroid.y(), 0.0, 1e-6);
  // Run on in the middle instead (30 of its points 5 cm up between two 10 cm halves), the share
  // counts every row: not a thin object.
  stereo::StripePolyline bumped = Ridge(0.50, -0.16, -0.06, 0.004);
  for (const auto& p : Ridge(0.50, -0.058, 0.0, 0.05).points) bumped.points.push_back(p);
  for (const auto& p : Ridge(0.50, 0.002, 0.10, 0.004).points) bumped.points.push_back(p);
  stereo::Segmentation none = *first;
  stereo::AddRidgeObjects(std::vector{bumped}, {}, none);
  EXPECT_EQ(none.blobs.size(), 1u);
}

TEST(Segmentation, AThinBlobAcrossARidgeGivesWayOneAlongItIsTheSameObject) {
  // The stripes' thin pass found a 6 cm thin object; a ridge along world Y at x = 0.50 comes
  // within thin_clearance_m of it. A stripe on the table gives points in no blob.
  std::vector<stereo::StripePolyline> stripes;
  AddBoxTop(stripes, {0.70, 0.0}, 0.0, {0.06, 0.06}, 0.10);
  stripes.push_back(Ridge(0.30, -0.10, 0.10, 0.0));
  const auto first = stereo::SegmentObjects(stripes, {});
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->blobs.size(), 1u);
  auto with_thin = [&](const Eigen::Vector2d& centre, double yaw) {
    stereo::Segmentation out = *first;
    stereo::Blob thin;
    thin.id = 1;
    thin.centroid = Eigen::Vector3d(centre.x(), centre.y(), 0.0025);
    thin.yaw = yaw;
    thin.size = Eigen::Vector3d(0.06, 0.005, 0.005);
    thin.height = 0.005;
    const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), across(-along.y(), along.x());
    for (const auto& [a, b] : {std::pair{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}) {
      thin.footprint_hull.push_back(centre + a * 0.03 * along + b * 0.0025 * across);
    }
    thin.points = 2;
    out.blobs.push_back(thin);
    out.thin_objects = 1;
    // Two of the table's points stand for its members.
    int marked = 0;
    for (int& label : out.labels) {
      if (label < 0 && marked < 2) label = 1, ++marked;
    }
    EXPECT_EQ(marked, 2);
    return out;
  };
  const std::vector<stereo::StripePolyline> ridge = {Ridge(0.50, -0.10, 0.10, 0.004)};
  // At right angles, from x = 0.51 to 0.57 at y = 0: it gives way to the ridge, and its points
  // are no blob's.
  stereo::Segmentation across = with_thin({0.54, 0.0}, 0.0);
  stereo::AddRidgeObjects(ridge, {}, across);
  ASSERT_EQ(across.blobs.size(), 2u);
  EXPECT_EQ(across.ridge_objects, 1);
  EXPECT_EQ(across.thin_objects, 1);
  EXPECT_EQ(across.blobs[1].id, 1);
  EXPECT_NEAR(across.blobs[1].size.x(), 0.20, 1e-6);
  EXPECT_EQ(std::count(across.labels.begin(), across.labels.end(), 1), 0);
  // Along the ridge's line, beyond its end (y 0.12 to 0.18): the same straw, found already.
  stereo::Segmentation along = with_thin({0.50, 0.15}, std::numbers::pi / 2);
  stereo::AddRidgeObjects(ridge, {}, along);
  ASSERT_EQ(along.blobs.size(), 2u);
  EXPECT_EQ(along.ridge_objects, 0);
  EXPECT_EQ(along.thin_objects, 1);
  EXPECT_NEAR(along.blobs[1].centroid.y(), 0.15, 1e-9);
  EXPECT_EQ(std::count(along.labels.begin(), along.labels.end(), 1), 2);
}

TEST(Segmentation, EveryBandCountVersionCountsWhatTheFormulaDoes) {
  // The thin pass's line count: random points and lines, every length near the vector size (the
  // tail is scalar), and points exactly on the band's edges, against |n . (p - c)| <= band.
  using stereo::segmentation_internal::CountInBandFunction;
  std::vector<CountInBandFunction> versions{&stereo::segmentation_internal::CountInBandPortable};
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) {
    versions.push_back(&stereo::segmentation_internal::CountInBandAvx2);
  }
#endif
  std::mt19937 rng(3907);
  std::uniform_real_distribution<double> coordinate(-0.2, 0.2), angle(0.0, std::numbers::pi);
  const double band = 0.005;
  for (int n : {0, 1, 3, 4, 5, 7, 8, 9, 63, 64, 65, 700}) {
    for (int trial = 0; trial < 6; ++trial) {
      const Eigen::Vector2d point(coordinate(rng), coordinate(rng));
      const double a = trial == 0 ? 0.0 : angle(rng);
      const Eigen::Vector2d normal(-std::sin(a), std::cos(a));
      std::vector<double> x(n), y(n);
      int want = 0;
      for (int k = 0; k < n; ++k) {
        // Trial 0: a horizontal line and points at distances 0, +-band and just beyond it.
        const double edge[] = {0.0, band, -band, std::nextafter(band, 1.0), -0.5 * band};
        x[k] = trial == 0 ? point.x() + coordinate(rng) : coordinate(rng);
        y[k] = trial == 0 ? point.y() + edge[k % 5] : coordinate(rng);
        const double v = normal.x() * (x[k] - point.x()) + normal.y() * (y[k] - point.y());
        want += std::abs(v) <= band ? 1 : 0;
      }
      for (const CountInBandFunction count : versions) {
        EXPECT_EQ(count(x.data(), y.data(), n, point, normal, band), want)
            << "n " << n << " trial " << trial;
      }
    }
  }
  EXPECT_NE(stereo::segmentation_internal::SelectCountInBand(), nullptr);
}
