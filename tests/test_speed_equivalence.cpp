// The matcher's fast row scans (eight rows at a time with AVX2 where the CPU has it, a finiteness
// check without bounds for the end-point rule) against the rules they stand for: a non-finite x
// anywhere in a segment of any length is the error naming it, and the row-overlap index, which
// prunes by each segment's x bounds, finds exactly the pairs a test of every pair finds.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "stereo/match.hpp"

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

}  // namespace
