// Stripe extraction against the renderer's geometric truth: stripe rows found, few false ones,
// sub-pixel centres, segments that do not cross objects; and images with no stripes, bad sizes
// and random bytes handled without a crash.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>

#include "stereo/stripes.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

using stereo::ExtractStripes;
using stereo::StripeSegment;

struct RowScore {
  int truth_rows = 0;          // truth crossings on rows away from segment ends
  int found = 0;               // of those, with an extracted x within 1 px
  int extracted_rows = 0;      // extracted segment rows
  int true_extracted = 0;      // of those, within 1 px of a truth crossing
  std::vector<double> errors;  // |x - truth| of found rows
  int impure = 0;              // extracted segments spanning two objects
  int segments = 0;
};

// Scores one image: truth crossings by row, extracted rows by row, nearest within 1 px.
void Score(const std::vector<stereo::TruthSegment>& truth, const std::vector<StripeSegment>& found,
           int height, RowScore& score) {
  std::vector<std::vector<std::pair<double, int>>> truth_rows(height), found_rows(height);
  for (const auto& t : truth) {
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      truth_rows[t.y_first + i].push_back({t.x[i], t.object});
    }
  }
  for (const auto& s : found) {
    for (int i = 0; i < s.length(); ++i) found_rows[s.y_first + i].push_back({s.x[i], s.id});
  }
  auto nearest = [](const std::vector<std::pair<double, int>>& row, double x) {
    double best = 1e9;
    int label = -1;
    for (const auto& [v, l] : row) {
      if (std::abs(v - x) < best) best = std::abs(v - x), label = l;
    }
    return std::pair{best, label};
  };
  for (const auto& t : truth) {
    for (std::size_t i = 2; i + 2 < t.x.size(); ++i) {
      const int y = t.y_first + static_cast<int>(i);
      ++score.truth_rows;
      const auto [distance, id] = nearest(found_rows[y], t.x[i]);
      if (distance <= 1.0) {
        ++score.found;
        score.errors.push_back(distance);
      }
    }
  }
  for (const auto& s : found) {
    ++score.segments;
    std::map<int, int> objects;
    for (int i = 0; i < s.length(); ++i) {
      ++score.extracted_rows;
      const auto [distance, object] = nearest(truth_rows[s.y_first + i], s.x[i]);
      if (distance <= 1.0) {
        ++score.true_extracted;
        ++objects[object];
      }
    }
    // Impure: rows on two different objects (the table aside: where an object stands on the
    // table its stripe runs on without a break, and only 3D can tell the two apart).
    int big = 0;
    for (const auto& [object, rows] : objects) big += (object != 0 && rows > 3) ? 1 : 0;
    score.impure += big > 1 ? 1 : 0;
  }
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

TEST(StripeExtraction, FindsTheRenderedStripesWithSubPixelCentres) {
  // At the renderer's default noise and blur, over scenes of seeds 600..609: >= 97 % of truth
  // stripe rows found within 1 px, >= 98 % of extracted rows true, median error <= 0.08 px, and
  // at most 2 % of segments run across two objects.
  RowScore score;
  synth::RenderOptions options;
  const stereo::StripeExtractionOptions extract;
  for (std::uint64_t seed = 600; seed < 610; ++seed) {
    const auto r = synth::RenderScene(synth::MakeRandomScene(seed), options);
    for (int side = 0; side < 2; ++side) {
      const auto extraction =
          ExtractStripes(side == 0 ? r.scene.stripes.left : r.scene.stripes.right,
                         side == 0 ? r.scene.ambient->left : r.scene.ambient->right, extract);
      ASSERT_TRUE(extraction.has_value()) << extraction.error().message;
      Score(side == 0 ? r.truth.segments_left : r.truth.segments_right, extraction->segments,
            r.scene.height, score);
    }
  }
  const double recall = double(score.found) / score.truth_rows;
  const double precision = double(score.true_extracted) / score.extracted_rows;
  const double median = Median(score.errors);
  std::printf("stripe rows: recall %.4f, precision %.4f, median error %.3f px, %d/%d impure\n",
              recall, precision, median, score.impure, score.segments);
  EXPECT_GE(recall, 0.97);
  EXPECT_GE(precision, 0.98);
  EXPECT_LE(median, 0.08);
  EXPECT_LE(score.impure, score.segments / 50);
}

cv::Mat1b Uniform(int width, int height, int value) {
  return cv::Mat1b(height, width, static_cast<uchar>(value));
}

TEST(StripeExtraction, ImagesWithoutStripesGiveNoSegmentsAndAReason) {
  // Uniform, black, saturated and pure-noise images: no segments (or only a few from noise),
  // with a reason when empty; never an error.
  for (const int value : {0, 77, 255}) {
    const auto e = ExtractStripes(Uniform(640, 486, value), cv::Mat());
    ASSERT_TRUE(e.has_value()) << e.error().message;
    EXPECT_TRUE(e->segments.empty()) << value;
    EXPECT_FALSE(e->empty_reason.empty()) << value;
  }
  cv::Mat1b noise(486, 640);
  cv::RNG rng(3);
  rng.fill(noise, cv::RNG::NORMAL, 40, 3);
  const auto e = ExtractStripes(noise, Uniform(640, 486, 40));
  ASSERT_TRUE(e.has_value());
  EXPECT_LE(e->segments.size(), 3u);
  // The ambient image alone: the stripes are gone.
  const auto r = synth::RenderScene(*synth::MakePresetScene("put-that-there", 1), {});
  const auto ambient_only = ExtractStripes(r.scene.ambient->left, r.scene.ambient->left);
  ASSERT_TRUE(ambient_only.has_value());
  EXPECT_TRUE(ambient_only->segments.empty());
}

TEST(StripeExtraction, BadImagesAreErrorsNamingTheProblem) {
  // Empty, 16-bit and mismatched images are refused; tiny ones give no segments.
  EXPECT_FALSE(ExtractStripes(cv::Mat(), cv::Mat()).has_value());
  EXPECT_FALSE(ExtractStripes(cv::Mat(10, 10, CV_16UC1, cv::Scalar(5)), cv::Mat()).has_value());
  const auto mismatch = ExtractStripes(Uniform(64, 48, 1), Uniform(48, 64, 1));
  ASSERT_FALSE(mismatch.has_value());
  EXPECT_NE(mismatch.error().message.find("64x48"), std::string::npos);
  const auto tiny = ExtractStripes(Uniform(3, 3, 200), cv::Mat());
  ASSERT_TRUE(tiny.has_value());
  EXPECT_TRUE(tiny->segments.empty());
  stereo::StripeExtractionOptions bad;
  bad.max_step_px = std::nan("");
  EXPECT_FALSE(ExtractStripes(Uniform(64, 48, 1), cv::Mat(), bad).has_value());
}

TEST(StripeExtraction, ColourImagesGiveTheGreySegments) {
  // A BGR copy of a grey stripe image gives the same segments.
  const auto r = synth::RenderScene(*synth::MakePresetScene("put-that-there", 1), {});
  cv::Mat colour, colour_ambient;
  cv::cvtColor(r.scene.stripes.left, colour, cv::COLOR_GRAY2BGR);
  cv::cvtColor(r.scene.ambient->left, colour_ambient, cv::COLOR_GRAY2BGR);
  const auto grey = ExtractStripes(r.scene.stripes.left, r.scene.ambient->left);
  const auto bgr = ExtractStripes(colour, colour_ambient);
  ASSERT_TRUE(grey && bgr);
  ASSERT_EQ(grey->segments.size(), bgr->segments.size());
  EXPECT_GT(grey->segments.size(), 40u);
}

TEST(StripeExtraction, SaturatedAndTouchingStripesStayOnTheStripe) {
  // Overexposed stripes (projector 4x brighter: peaks clip at 255) and stripes tilted until
  // neighbours nearly touch: the rows found are still within 1 px of the truth, and precision
  // stays high (touching stripes end their segments rather than wander).
  for (const bool saturate : {true, false}) {
    synth::RenderOptions options;
    if (saturate)
      options.imaging.projector *= 4.0;
    else
      options.projector.tilt = 0.03;
    const auto r = synth::RenderScene(synth::MakeRandomScene(611), options);
    const auto e = ExtractStripes(r.scene.stripes.left, r.scene.ambient->left);
    ASSERT_TRUE(e.has_value());
    RowScore score;
    Score(r.truth.segments_left, e->segments, r.scene.height, score);
    const double precision = double(score.true_extracted) / score.extracted_rows;
    const double recall = double(score.found) / score.truth_rows;
    std::printf("%s: recall %.3f precision %.3f median %.3f px\n",
                saturate ? "saturated" : "touching", recall, precision, Median(score.errors));
    EXPECT_GE(precision, 0.97);
    EXPECT_GE(recall, saturate ? 0.95 : 0.85);
  }
}

TEST(StripeExtraction, RandomBytesNeverCrash) {
  // Random images and ambient images of many sizes (run under the sanitizer build too).
  std::mt19937 engine(17);
  for (int trial = 0; trial < 200; ++trial) {
    const int w = 1 + static_cast<int>(engine() % 300), h = 1 + static_cast<int>(engine() % 200);
    cv::Mat1b image(h, w), ambient(h, w);
    cv::randu(image, 0, 256);
    cv::randu(ambient, 0, 256);
    const auto e = ExtractStripes(image, trial % 2 == 0 ? ambient : cv::Mat1b());
    ASSERT_TRUE(e.has_value());
    for (const auto& s : e->segments) {
      ASSERT_GE(s.y_first, 0);
      ASSERT_LE(s.y_last(), h - 1);
      for (const float x : s.x) ASSERT_TRUE(x >= -0.5f && x <= w - 0.5f);
    }
  }
}

}  // namespace
