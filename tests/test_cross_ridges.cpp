// Thin objects across the stripes: ExtractCrossRidges on images made by hand (a bright line
// running from column to column is a ridge, the edge of a bright face is not), and
// AddCrossRidgeObjects on stripes made by hand (the stripe points on a ridge, raised a few
// millimetres over several stripes, are a thin object; flat, too few stripes, or beside a blob,
// they are not).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

#include "stereo/perception.hpp"
#include "stereo/segmentation.hpp"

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

// Ten stripes in the left image at columns 100, 110, ..., 190, rows 50..150, each its own
// polyline; pixel (column, row) lies at world (0.5 + 0.002 (row - 100), 0.002 (column - 150)) on
// the table (z = 0), raised by `bump` at rows 99..101 (a straw along row 100, world X = 0.5).
struct CrossedStripes {
  std::vector<stereo::StripeSegment> left;
  std::vector<stereo::StripePolyline> polylines;
};

CrossedStripes Stripes(double bump) {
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
      const double z = row >= 99 && row <= 101 ? (row == 100 ? bump : 0.8 * bump) : 0.0;
      line.points.emplace_back(0.5 + 0.002 * (row - 100), 0.002 * (column - 150), z);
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
  // A blob whose footprint comes within 2 cm of it (a straw the other passes found, or an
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
