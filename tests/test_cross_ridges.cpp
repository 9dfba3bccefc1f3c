// Thin objects across the stripes: ExtractCrossRidges on images made by hand (a bright line
// running from column to column is a ridge, the edge of a bright face is not), and
// AddCrossRidgeObjects on stripes made by hand (the stripe points on a ridge, raised a few
// millimetres over several stripes, are a thin object; flat, too few stripes, or beside a blob,
// they are not). Also the ambient images' averaging over three rows, before the ridges along the
// stripes are found: exact, and a faint line in noise is one ridge after it, pieces before.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <opencv2/core.hpp>

#include "stereo/perception.hpp"
#include "stereo/segmentation.hpp"
#include "stereo/stripes.hpp"

namespace {

// A 200 x 200 grey image of 40 DN with noise of 2 DN (fixed seed).
cv::Mat NoisyImage() {
  cv::Mat image(200, 200, CV_8UC1);
  cv::RNG rng(7);
  cv::Mat noise(200, 200, CV_32FC1);
  rng.fill(noise, cv::RNG::NORMAL, 40.0, 2.0);
  noise.convertTo(image, CV_8UC1);
  return image;
}

TEST(CrossRidges, ALineAcrossTheColumnsIsARidgeAndAFacesEdgeIsNot) {
  cv::Mat image = NoisyImage();
  // A line 3 pixels wide along row 60 over columns 20..180 (+40, +25 DN), and a bright face
  // (rows 120..190) whose top edge, row 120, is a step.
  for (int column = 20; column <= 180; ++column) {
    image.at<std::uint8_t>(59, column) += 25;
    image.at<std::uint8_t>(60, column) += 40;
    image.at<std::uint8_t>(61, column) += 25;
  }
  image(cv::Rect(10, 120, 180, 71)) += cv::Scalar(50);
  const auto ridges = stereo::ExtractCrossRidges(image, stereo::RidgeExtractionOptions(), 4.0);
  ASSERT_TRUE(ridges.has_value()) << ridges.error().message;
  ASSERT_EQ(ridges->segments.size(), 1u);
  const stereo::StripeSegment& ridge = ridges->segments[0];
  EXPECT_LE(ridge.y_first, 25);  // its "rows" are the image's columns
  EXPECT_GE(ridge.y_last(), 175);
  for (const float row : ridge.x) EXPECT_NEAR(row, 60.0, 0.5);
  // Without the two-sided test the face's edge is a ridge too.
  const auto both = stereo::ExtractCrossRidges(image, stereo::RidgeExtractionOptions(), -1e9);
  ASSERT_TRUE(both.has_value());
  EXPECT_GT(both->segments.size(), 1u);
  // A uniform image: no ridge, with a reason; an empty one: an error.
  const auto none = stereo::ExtractCrossRidges(cv::Mat(200, 200, CV_8UC1, cv::Scalar(40)),
                                               stereo::RidgeExtractionOptions(), 4.0);
  ASSERT_TRUE(none.has_value());
  EXPECT_TRUE(none->segments.empty());
  EXPECT_FALSE(none->empty_reason.empty());
  EXPECT_FALSE(stereo::ExtractCrossRidges(cv::Mat(), stereo::RidgeExtractionOptions(), 4.0));
}

TEST(AmbientRidges, AveragingThreeRowsKeepsAFaintLineWhole) {
  // Exact: the rounded mean of a column's three rows, the edge rows repeated; not an 8-bit grey
  // image: returned as it is.
  cv::Mat1b small(4, 20);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 20; ++x) small(y, x) = static_cast<std::uint8_t>((37 * x + 101 * y) % 256);
  }
  const cv::Mat1b averaged = stereo::AverageThreeRows(small);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 20; ++x) {
      const int sum = small(std::max(y - 1, 0), x) + small(y, x) + small(std::min(y + 1, 3), x);
      EXPECT_EQ(averaged(y, x), (sum + 1) / 3) << "row " << y << " column " << x;
    }
  }
  const cv::Mat colour(4, 20, CV_8UC3, cv::Scalar(1, 2, 3));
  EXPECT_EQ(stereo::AverageThreeRows(colour).data, colour.data);
  // A line 2 pixels wide, 8 DN above a table of 40 DN with noise of 2 DN, leaning 0.4 pixels a
  // row from rows 20 to 180: averaged, at the lowered floor (9 DN / sqrt(3)), its longest ridge
  // covers 100 rows or more (111 when written); as it is, at 9 DN, the line falls into pieces
  // under half as long (39).
  cv::Mat image = NoisyImage();
  for (int row = 20; row <= 180; ++row) {
    const int x = 60 + static_cast<int>(std::lround(0.4 * (row - 20)));
    image.at<std::uint8_t>(row, x) += 8;
    image.at<std::uint8_t>(row, x + 1) += 8;
  }
  stereo::StripeExtractionOptions along = stereo::RidgeExtractionOptions();
  along.min_threshold_dn /= std::sqrt(3.0);
  const auto found = stereo::ExtractStripes(stereo::AverageThreeRows(image), cv::Mat(), along);
  ASSERT_TRUE(found.has_value()) << found.error().message;
  int longest = 0;
  for (const stereo::StripeSegment& s : found->segments) longest = std::max(longest, s.length());
  EXPECT_GE(longest, 100);
  const auto raw = stereo::ExtractStripes(image, cv::Mat(), stereo::RidgeExtractionOptions());
  ASSERT_TRUE(raw.has_value());
  int longest_raw = 0;
  for (const stereo::StripeSegment& s : raw->segments)
    longest_raw = std::max(longest_raw, s.length());
  EXPECT_GE(longest, 2 * longest_raw);
  std::printf("faint line over 161 rows: longest ridge %d rows averaged, %d as it is\n", longest,
              longest_raw);
}

// Ten stripes in the left image at columns 100, 110, ..., 190, rows 50..150, each its own
// polyline; pixel (column, row) lies at world (0.5 + 0.002 (row - 100), 0.002 (column - 150)) on
// the table (z = 0), raised by `bump` at rows 99..101 (a straw along row 100, world X = 0.5).
struct CrossedStripes {
  std::vector<stereo::StripeSegment> left;
  std::vector<stereo::StripePolyline> polylines;
};

// With `stray`, the highest point of stripe s lies 2 rows off the ridge, above it for even s and
// below for odd s (6 mm against the centre row's `bump`), and rows are `pitch` apart in world X.
CrossedStripes Stripes(double bump, double pitch = 0.002, bool stray = false) {
  CrossedStripes out;
  for (int s = 0; s < 10; ++s) {
    const int column = 100 + 10 * s;
    stereo::StripeSegment segment;
    segment.id = s;
    segment.y_first = 50;
    stereo::StripePolyline line;
    line.left = s, line.right = s, line.y_first = 50;
    for (int row = 50; row <= 150; ++row) {
      segment.x.push_back(static_cast<float>(column));
      segment.peak.push_back(100.0f);
      double z = row >= 99 && row <= 101 ? (row == 100 ? bump : 0.8 * bump) : 0.0;
      if (stray && row == (s % 2 == 0 ? 98 : 102)) z = 0.006;
      line.points.emplace_back(0.5 + pitch * (row - 100), 0.002 * (column - 150), z);
    }
    out.left.push_back(segment);
    out.polylines.push_back(line);
  }
  return out;
}

// A ridge along row 100 of the left image over columns first..last.
stereo::StripeSegment RidgeAlongRow100(int first, int last) {
  stereo::StripeSegment ridge;
  ridge.y_first = first;
  for (int column = first; column <= last; ++column) {
    ridge.x.push_back(100.0f);
    ridge.peak.push_back(30.0f);
  }
  return ridge;
}

stereo::Segmentation Segment(const CrossedStripes& stripes) {
  stereo::SegmentationOptions options;
  options.find_thin_objects = false;  // the other pass alone would find this noiseless straw
  auto out = stereo::SegmentObjects(stripes.polylines, options);
  EXPECT_TRUE(out.has_value());
  return out ? *out : stereo::Segmentation{};
}

TEST(CrossRidges, StripePointsRaisedOnARidgeAreAThinObject) {
  const CrossedStripes stripes = Stripes(0.005);
  stereo::Segmentation out = Segment(stripes);
  ASSERT_TRUE(out.blobs.empty());
  const std::vector<stereo::StripeSegment> ridges = {RidgeAlongRow100(95, 195)};
  stereo::AddCrossRidgeObjects(ridges, stripes.left, stripes.polylines, {}, {}, out);
  ASSERT_EQ(out.blobs.size(), 1u);
  EXPECT_EQ(out.cross_ridge_objects, 1);
  EXPECT_EQ(out.thin_objects, 1);
  const stereo::Blob& straw = out.blobs[0];
  EXPECT_NEAR(straw.centroid.x(), 0.5, 1e-9);
  EXPECT_NEAR(straw.centroid.y(), 0.0 - 0.01, 1e-9);  // stripes at Y = -0.10 .. 0.08
  EXPECT_NEAR(std::abs(straw.yaw), std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(straw.size.x(), 0.18, 1e-9);
  EXPECT_NEAR(straw.height, 0.005, 1e-12);
  // Every stripe point within 2.5 rows of the ridge (rows 98..102) is the straw's.
  EXPECT_EQ(straw.points, 50);
  for (std::size_t s = 0; s < stripes.polylines.size(); ++s) {
    for (int row = 50; row <= 150; ++row) {
      const int label = out.labels[s * 101 + static_cast<std::size_t>(row - 50)];
      EXPECT_EQ(label, row >= 98 && row <= 102 ? 0 : -1) << "stripe " << s << " row " << row;
    }
  }
}

TEST(CrossRidges, ACrossingsPointIsTheOneOnTheRidgesCentreRow) {
  // Far from the cameras a row spans 3.5 mm, and each crossing's highest point strays 2 rows to
  // either side of the ridge: 7 mm off the straw's axis, zigzag, beyond the 5 mm line test. The
  // points on the ridge's centre row lie on the axis: one straw along world Y at X = 0.5.
  const CrossedStripes stripes = Stripes(0.004, 0.0035, true);
  stereo::Segmentation out = Segment(stripes);
  ASSERT_TRUE(out.blobs.empty());
  stereo::AddCrossRidgeObjects(std::vector{RidgeAlongRow100(95, 195)}, stripes.left,
                               stripes.polylines, {}, {}, out);
  ASSERT_EQ(out.cross_ridge_objects, 1);
  EXPECT_NEAR(out.blobs[0].centroid.x(), 0.5, 1e-9);
  EXPECT_NEAR(out.blobs[0].size.x(), 0.18, 1e-9);
}

TEST(CrossRidges, FlatFewOrBesideABlobIsNoThinObject) {
  const std::vector<stereo::StripeSegment> ridges = {RidgeAlongRow100(95, 195)};
  // The table is flat under the ridge (a line drawn on it): nothing.
  {
    const CrossedStripes flat = Stripes(0.0);
    stereo::Segmentation out = Segment(flat);
    stereo::AddCrossRidgeObjects(ridges, flat.left, flat.polylines, {}, {}, out);
    EXPECT_TRUE(out.blobs.empty());
  }
  const CrossedStripes stripes = Stripes(0.005);
  // Two stripes cross it (fewer than min_crossings): nothing.
  {
    stereo::Segmentation out = Segment(stripes);
    stereo::AddCrossRidgeObjects(std::vector{RidgeAlongRow100(95, 115)}, stripes.left,
                                 stripes.polylines, {}, {}, out);
    EXPECT_TRUE(out.blobs.empty());
  }
  // A blob whose footprint comes within 2.5 cm of it (a straw the other passes found, or an
  // object's foot): nothing added.
  {
    stereo::Segmentation out = Segment(stripes);
    stereo::Blob near;
    near.footprint_hull = {{0.48, 0.09}, {0.52, 0.09}, {0.52, 0.12}, {0.48, 0.12}};
    out.blobs.push_back(near);
    stereo::AddCrossRidgeObjects(ridges, stripes.left, stripes.polylines, {}, {}, out);
    EXPECT_EQ(out.blobs.size(), 1u);
    EXPECT_EQ(out.cross_ridge_objects, 0);
  }
  // Bad options are refused, naming the value.
  stereo::CrossRidgeOptions bad;
  bad.min_crossings = 1;
  ASSERT_FALSE(bad.Validate());
  EXPECT_NE(bad.Validate().error().message.find("min_crossings"), std::string::npos);
  bad = {};
  bad.max_rows = 0.0;
  EXPECT_FALSE(bad.Validate());
  stereo::PerceptionOptions options;
  options.cross_ridges.min_contrast_dn = std::nan("");
  EXPECT_FALSE(options.Validate());
}

}  // namespace
