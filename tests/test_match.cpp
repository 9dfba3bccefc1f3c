// The segment matcher (stereo/match.hpp): names and options, bad input, the paper's 2 x 2
// adjustment example and the conflict rules, the optimal assignment against brute force.
#include "match_fixtures.hpp"

using namespace match_fixtures;  // NOLINT: the matcher suites share one set of fixtures

// Names parse to their matcher and back; anything else is an Error naming the word.
TEST(MatcherName, RoundTripsAndRejectsUnknownWords) {
  for (const Matcher m : kMatchers) {
    const auto parsed = stereo::ParseMatcher(stereo::MatcherName(m));
    ASSERT_TRUE(parsed.has_value());
    EXPECT_EQ(*parsed, m);
  }
  const auto bad = stereo::ParseMatcher("hungarian");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("'hungarian'"), std::string::npos);
  EXPECT_FALSE(stereo::ParseMatcher("").has_value());
  EXPECT_FALSE(stereo::ParseMatcher("Paper").has_value());
}

// The defaults are valid; every bad option is an Error that names it.
TEST(MatchOptions, ValidateNamesTheBadOption) {
  EXPECT_TRUE(MatchOptions{}.Validate().has_value());
  auto message = [](const std::function<void(MatchOptions&)>& change) {
    MatchOptions options;
    change(options);
    const auto valid = options.Validate();
    return valid ? std::string() : valid.error().message;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message([&](MatchOptions& o) { o.alpha[1] = nan; }).find("alpha[1]"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.alpha[2] = -0.1; }).find("alpha[2]"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.alpha = {0, 0, 0}; }).find("alpha"), std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.disparity.max.constant_px = 0; }).find("d must be"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.disparity.max.constant_px = -5; }).find("> 0"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.disparity.min.constant_px = 200; }).find("exceed"),
            std::string::npos);
  EXPECT_NE(message([&](MatchOptions& o) { o.disparity.min.per_y = nan; }).find("min"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.epipolar_tolerance_px = -1; }).find("tolerance"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.min_row_overlap = 0; }).find("min_row_overlap"),
            std::string::npos);
  EXPECT_NE(message([&](MatchOptions& o) { o.min_row_overlap = nan; }).find("min_row_overlap"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.no_match_gate = 0; }).find("no_match_gate"),
            std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) { o.ordered_row_step = 0; }).find("ordered_row_step"),
            std::string::npos);
  EXPECT_NE(
      message([](MatchOptions& o) { o.epipolar = static_cast<EpipolarRule>(7); }).find("epipolar"),
      std::string::npos);
  EXPECT_NE(message([](MatchOptions& o) {
              o.conflict = static_cast<stereo::ConflictRule>(-1);
            }).find("conflict"),
            std::string::npos);
  // An affine bound is only checked for finiteness: it may be <= 0 somewhere in the image.
  EXPECT_TRUE(message([](MatchOptions& o) { o.disparity.max = {-10, 0, 0.5}; }).empty());
}

// Bad options and bad segments are Errors from MatchSegments, never a crash.
TEST(MatchSegments, BadOptionsAndSegmentsAreErrors) {
  const std::vector<StripeSegment> left = {Line(0, 10, 100)}, right = {Line(0, 10, 50)};
  MatchOptions options;
  options.alpha[0] = std::numeric_limits<double>::quiet_NaN();
  for (const Matcher m : kMatchers) EXPECT_FALSE(MatchSegments(left, right, options, m));
  options = MatchOptions{};
  options.disparity.max.constant_px = 0.0;
  EXPECT_FALSE(MatchSegments(left, right, options, Matcher::kPaper));

  const std::vector<StripeSegment> no_rows = {Segment(3, {})};
  const auto empty_segment = MatchSegments(no_rows, right, MatchOptions{}, Matcher::kPaper);
  ASSERT_FALSE(empty_segment);
  EXPECT_NE(empty_segment.error().message.find("left[0]"), std::string::npos);
  const std::vector<StripeSegment> nan_x = {Line(0, 10, 50),
                                            Segment(0, {1.0f, std::nanf(""), 2.0f})};
  const auto nan_segment = MatchSegments(left, nan_x, MatchOptions{}, Matcher::kOrdered);
  ASSERT_FALSE(nan_segment);
  EXPECT_NE(nan_segment.error().message.find("right[1]: x[1]"), std::string::npos);
  EXPECT_FALSE(MatchSegments(left, right, MatchOptions{}, static_cast<Matcher>(9)));
}

// Empty inputs and fully pruned sets give an empty result that says why.
TEST(MatchSegments, EmptyResultsCarryAReason) {
  const std::vector<StripeSegment> none, some = {Line(0, 10, 100), Line(20, 5, 300)};
  for (const Matcher m : kMatchers) {
    auto both = MatchSegments(none, none, MatchOptions{}, m);
    ASSERT_TRUE(both);
    EXPECT_TRUE(both->pairs.empty());
    EXPECT_EQ(both->empty_reason, "no segments in either image");
    auto no_left = MatchSegments(none, some, MatchOptions{}, m);
    ASSERT_TRUE(no_left);
    EXPECT_EQ(no_left->empty_reason, "no left segments");
    auto no_right = MatchSegments(some, none, MatchOptions{}, m);
    ASSERT_TRUE(no_right);
    EXPECT_EQ(no_right->empty_reason, "no right segments");
    // The right segments lie to the right of the left ones: negative disparity, all pruned.
    const std::vector<StripeSegment> shifted = {Line(0, 10, 120), Line(20, 5, 320)};
    auto pruned = MatchSegments(some, shifted, MatchOptions{}, m);
    ASSERT_TRUE(pruned);
    EXPECT_TRUE(pruned->pairs.empty());
    EXPECT_EQ(pruned->counts.pairs, 4);
    EXPECT_EQ(pruned->counts.candidates, 0);
    EXPECT_EQ(pruned->counts.pruned(), 4);
    EXPECT_NE(pruned->empty_reason.find("epipolar and disparity"), std::string::npos);
  }
}

// The paper's 2 x 2 example: 5 and 6 both want 5; P(5, 6) = 14.45 is the highest, so 5 keeps 5
// and 6 moves to 6.
TEST(AdjustToOneToOne, ReproducesThePapersExample) {
  const std::vector<SegmentPair> candidates = {
      {5, 5, 1.622}, {6, 5, 4.954}, {5, 6, 14.45}, {6, 6, 8.007}};
  const auto pairs = AdjustToOneToOne(candidates);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].left, 5);
  EXPECT_EQ(pairs[0].right, 5);
  EXPECT_DOUBLE_EQ(pairs[0].penalty, 1.622);
  EXPECT_EQ(pairs[1].left, 6);
  EXPECT_EQ(pairs[1].right, 6);
  EXPECT_DOUBLE_EQ(pairs[1].penalty, 8.007);
}

// A conflict goes to the larger regret, not the lower penalty: 0 (1 -> 1.5) yields t = 0 to
// 1 (2 -> 9), total 3.5 against 10; a segment with no next best keeps its only candidate.
TEST(AdjustToOneToOne, ConflictsGoToTheLargerRegret) {
  const auto pairs = AdjustToOneToOne(
      std::vector<SegmentPair>{{0, 0, 1.0}, {0, 1, 1.5}, {1, 0, 2.0}, {1, 1, 9.0}});
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].right, 1);
  EXPECT_EQ(pairs[1].right, 0);
  const auto lonely =
      AdjustToOneToOne(std::vector<SegmentPair>{{0, 0, 0.1}, {0, 1, 0.2}, {1, 0, 0.9}});
  ASSERT_EQ(lonely.size(), 2u);
  EXPECT_EQ(lonely[0].right, 1);
  EXPECT_EQ(lonely[1].right, 0);
}

// ConflictRule::kLowerPenalty: the lower P(s, t) keeps t whatever the next bests cost; the
// paper's example comes out the same.
TEST(AdjustToOneToOne, LowerPenaltyRuleKeepsTheBetterFit) {
  const auto pairs =
      AdjustToOneToOne(std::vector<SegmentPair>{{0, 0, 1.0}, {0, 1, 1.5}, {1, 0, 2.0}, {1, 1, 9.0}},
                       stereo::ConflictRule::kLowerPenalty);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].right, 0);
  EXPECT_EQ(pairs[1].right, 1);
  const auto example = AdjustToOneToOne(
      std::vector<SegmentPair>{{5, 5, 1.622}, {6, 5, 4.954}, {5, 6, 14.45}, {6, 6, 8.007}},
      stereo::ConflictRule::kLowerPenalty);
  ASSERT_EQ(example.size(), 2u);
  EXPECT_EQ(example[0].right, 5);
  EXPECT_EQ(example[1].right, 6);
}

// A loser that finds its next best held by a stronger claim moves on again, and is left
// unmatched when its list runs out; the result never reuses a segment.
TEST(AdjustToOneToOne, LosersMoveDownUntilNoConflictRemains) {
  // Three left segments want right 0; only two right segments exist.
  const auto pairs = AdjustToOneToOne(std::vector<SegmentPair>{
      {0, 0, 0.1}, {0, 1, 0.9}, {1, 0, 0.2}, {1, 1, 0.3}, {2, 0, 0.3}, {2, 1, 0.35}});
  std::set<int> rights;
  for (const SegmentPair& p : pairs) EXPECT_TRUE(rights.insert(p.right).second);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].left, 0);  // regret 0.8: keeps 0
  EXPECT_EQ(pairs[0].right, 0);
  EXPECT_EQ(pairs[1].right, 1);  // 1 and 2 meet again at 1; 1 has the lower penalty there
  EXPECT_EQ(pairs[1].left, 1);
  EXPECT_TRUE(AdjustToOneToOne({}).empty());
}

// The assignment's total cost equals the least over every at most one-to-one subset, found by
// exhaustive search, on 300 random candidate sets of up to 5 x 5.
TEST(OptimalAssignment, MatchesBruteForceOnSmallSets) {
  std::mt19937 rng(20240601);
  for (int trial = 0; trial < 300; ++trial) {
    const int S = 1 + static_cast<int>(rng() % 5), T = 1 + static_cast<int>(rng() % 5);
    const double gate = std::uniform_real_distribution<double>(0.1, 1.2)(rng);
    std::vector<SegmentPair> candidates;
    std::map<std::pair<int, int>, double> cost;
    for (int s = 0; s < S; ++s) {
      for (int t = 0; t < T; ++t) {
        if (rng() % 3 == 0) continue;
        const double p = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
        candidates.push_back({s, t, p});
        cost[{s, t}] = p;
      }
    }
    auto total = [&](const std::vector<SegmentPair>& pairs) {
      double sum = gate / 2 * (S + T);
      for (const SegmentPair& p : pairs) sum += p.penalty - gate;
      return sum;
    };
    double best = std::numeric_limits<double>::infinity();
    std::vector<char> used(T, 0);
    std::function<void(int, double)> search = [&](int s, double sum) {
      if (s == S) {
        best = std::min(best, sum);
        return;
      }
      search(s + 1, sum);
      for (int t = 0; t < T; ++t) {
        if (used[t] || !cost.count({s, t})) continue;
        used[t] = 1;
        search(s + 1, sum + cost[{s, t}] - gate);
        used[t] = 0;
      }
    };
    search(0, gate / 2 * (S + T));
    const auto pairs = stereo::OptimalAssignment(candidates, gate);
    std::set<int> lefts, rights;
    for (const SegmentPair& p : pairs) {
      EXPECT_TRUE(lefts.insert(p.left).second);
      EXPECT_TRUE(rights.insert(p.right).second);
      EXPECT_LT(p.penalty, gate);
    }
    EXPECT_NEAR(total(pairs), best, 1e-9) << "trial " << trial;
  }
}
