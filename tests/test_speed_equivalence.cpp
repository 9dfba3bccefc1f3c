// Fast paths against the rules they stand for: the stripe extractor's noise estimate (counted for
// the small differences alone with AVX2) is the median rule; of the matcher's row scans (eight
// rows at a time with AVX2 where the CPU has it, a finiteness check without bounds for the
// end-point rule), a non-finite x anywhere in a segment of any length is the error naming it,
// and the row-overlap index, which prunes by each segment's x bounds, finds exactly the pairs a
// test of every pair finds.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <opencv2/core.hpp>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "stereo/match.hpp"
#include "stereo/stripes.hpp"

namespace {

using stereo::EpipolarRule;
using stereo::StripeSegment;

StripeSegment Segment(int y_first, std::vector<float> x) {
  StripeSegment s;
  s.y_first = y_first;
  s.x = std::move(x);
  return s;
}

TEST(SpeedEquivalence, NonFiniteXAnywhereIsTheErrorNamingIt) {
  const float bad_values[] = {std::numeric_limits<float>::quiet_NaN(),
                              std::numeric_limits<float>::infinity(),
                              -std::numeric_limits<float>::infinity()};
  for (const EpipolarRule rule : {EpipolarRule::kEndPoints, EpipolarRule::kRowOverlap}) {
    stereo::MatchOptions options;
    options.epipolar = rule;
    for (int rows = 1; rows <= 70; ++rows) {
      const std::vector<float> good(rows, 100.0f);
      for (int at = 0; at < rows; ++at) {
        for (const float bad : bad_values) {
          std::vector<float> x = good;
          x[at] = bad;
          const std::vector<StripeSegment> fine = {Segment(0, good)};
          const std::vector<StripeSegment> broken = {Segment(0, good), Segment(3, x)};
          const std::string expected = "[1]: x[" + std::to_string(at) + "] is not a finite number";
          const auto right = stereo::FindCandidates(fine, broken, options);
          ASSERT_FALSE(right.has_value()) << rows << " rows, x[" << at << "]";
          EXPECT_EQ(right.error().message, "right" + expected);
          const auto left = stereo::FindCandidates(broken, fine, options);
          ASSERT_FALSE(left.has_value());
          EXPECT_EQ(left.error().message, "left" + expected);
        }
      }
      // All finite: no error.
      const std::vector<StripeSegment> fine = {Segment(0, good)};
      EXPECT_TRUE(stereo::FindCandidates(fine, fine, options).has_value());
    }
  }
}

// The row-overlap rule for one pair, as stereo/match.hpp states it.
bool MeetsRowOverlap(const StripeSegment& s, const StripeSegment& t,
                     const stereo::MatchOptions& options) {
  const int lo = std::max(s.y_first, t.y_first), hi = std::min(s.y_last(), t.y_last());
  const int shared = hi - lo + 1;
  if (shared < 1 || shared < options.min_row_overlap * std::min(s.length(), t.length())) {
    return false;
  }
  auto in_window = [&](int y) {
    const double x = s.x_at(y), d = x - t.x_at(y);
    return d > options.disparity.min.At(x, y) && d < options.disparity.max.At(x, y);
  };
  return in_window(lo) && in_window(hi);
}

TEST(SpeedEquivalence, RowOverlapIndexFindsEveryPairATestOfAllFinds) {
  std::mt19937 rng(77);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  for (int trial = 0; trial < 40; ++trial) {
    // Segments of every length up to 80 rows, curving and noisy, so that a segment's least and
    // greatest x can be anywhere along it.
    auto make = [&](double shift) {
      std::vector<StripeSegment> out;
      for (int k = 0; k < 60; ++k) {
        const int rows = integer(1, 80), y_first = integer(0, 120);
        const double x0 = uniform(0.0, 400.0) - shift, slope = uniform(-0.6, 0.6);
        const double bend = uniform(-0.02, 0.02);
        std::vector<float> x(rows);
        for (int i = 0; i < rows; ++i) {
          x[i] = static_cast<float>(x0 + slope * i + bend * i * i + uniform(-1.0, 1.0));
        }
        out.push_back(Segment(y_first, std::move(x)));
      }
      return out;
    };
    const std::vector<StripeSegment> left = make(0.0), right = make(40.0);
    stereo::MatchOptions options;
    options.epipolar = EpipolarRule::kRowOverlap;
    options.min_row_overlap = 0.3;
    options.disparity = {{20.0, 0.01, -0.02}, {70.0, 0.02, 0.03}};
    const auto found = stereo::FindCandidates(left, right, options);
    ASSERT_TRUE(found.has_value());
    std::set<std::pair<int, int>> by_index, by_test;
    for (const stereo::SegmentPair& p : found->pairs) by_index.insert({p.left, p.right});
    for (int i = 0; i < static_cast<int>(left.size()); ++i) {
      for (int j = 0; j < static_cast<int>(right.size()); ++j) {
        if (MeetsRowOverlap(left[i], right[j], options)) by_test.insert({i, j});
      }
    }
    EXPECT_EQ(by_index, by_test) << "trial " << trial;
    EXPECT_GT(by_test.size(), 0u);
  }
}

// The noise estimate as stereo/stripes.hpp states it, one difference at a time: the median of
// |e[x + 1] - e[x]| over every 8th row of e = stripes - ambient (signed), (v + 0.5) / (0.954
// sqrt 2) for the first v that half the differences do not exceed.
double NoiseSigmaByRule(const cv::Mat1b& stripes, const cv::Mat1b* ambient) {
  std::vector<long> histogram(511, 0);
  long count = 0;
  for (int y = 0; y < stripes.rows; y += 8) {
    for (int x = 0; x + 1 < stripes.cols; ++x) {
      const int e0 = stripes(y, x) - (ambient ? (*ambient)(y, x) : 0);
      const int e1 = stripes(y, x + 1) - (ambient ? (*ambient)(y, x + 1) : 0);
      ++histogram[std::abs(e1 - e0)];
      ++count;
    }
  }
  long seen = 0;
  for (int v = 0; v < 511; ++v) {
    seen += histogram[v];
    if (2 * seen >= count) return (v + 0.5) / (0.954 * std::sqrt(2.0));
  }
  return 0.0;
}

TEST(SpeedEquivalence, NoiseEstimateIsTheMedianRuleOnEveryWidthAndNoiseLevel) {
  // Widths around the vector blocks (32 differences need 33 pixels), noise whose median step is
  // small (counted for the small values alone) and large (the full histogram), with an ambient
  // image and without.
  std::mt19937 rng(1212);
  int large = 0;
  for (int width : {7, 32, 33, 34, 64, 65, 97, 640}) {
    for (int sigma : {0, 1, 3, 8, 40}) {
      cv::Mat1b stripes(41, width), ambient(41, width);
      std::normal_distribution<double> noise(0.0, sigma);
      std::uniform_int_distribution<int> base(60, 190);
      const int level = base(rng);
      for (int y = 0; y < stripes.rows; ++y) {
        for (int x = 0; x < width; ++x) {
          stripes(y, x) = cv::saturate_cast<std::uint8_t>(level + noise(rng) + (x % 16 == 0) * 80);
          ambient(y, x) = cv::saturate_cast<std::uint8_t>(level / 2 + noise(rng));
        }
      }
      for (const bool with_ambient : {true, false}) {
        const double want = NoiseSigmaByRule(stripes, with_ambient ? &ambient : nullptr);
        const auto got =
            stereo::ExtractStripes(stripes, with_ambient ? cv::Mat(ambient) : cv::Mat());
        ASSERT_TRUE(got.has_value());
        EXPECT_EQ(got->noise_sigma_dn, want) << "width " << width << " sigma " << sigma;
        large += want * 0.954 * std::sqrt(2.0) > 8.0;
      }
    }
  }
  EXPECT_GT(large, 0);  // the full histogram was needed somewhere
}

}  // namespace
