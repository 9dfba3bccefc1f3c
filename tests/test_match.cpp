// The segment matcher (stereo/match.hpp): the paper's 2 x 2 adjustment example, the optimal
// assignment against brute force, the candidate index against a scan of every pair, the
// disparity bounds against projection, bad options and inputs, and pair precision and recall
// of each matcher on the renderer's truth segments (seeds 500..519).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "stereo/match.hpp"
#include "synth/render.hpp"
#include "synth/scene_spec.hpp"

namespace {

using stereo::AdjustToOneToOne;
using stereo::EpipolarRule;
using stereo::Matcher;
using stereo::MatchOptions;
using stereo::MatchSegments;
using stereo::SegmentPair;
using stereo::StripeSegment;

constexpr Matcher kMatchers[] = {Matcher::kPaper, Matcher::kAssignment, Matcher::kOrdered};

StripeSegment Segment(int y_first, std::vector<float> x) {
  StripeSegment s;
  s.y_first = y_first;
  s.x = std::move(x);
  return s;
}

// A straight segment: rows y_first .. y_first + rows - 1, x = x0 + slope * (y - y_first).
StripeSegment Line(int y_first, int rows, double x0, double slope = 0.0) {
  std::vector<float> x(rows);
  for (int i = 0; i < rows; ++i) x[i] = static_cast<float>(x0 + slope * i);
  return Segment(y_first, std::move(x));
}

// A scene's truth segments as the matcher sees them, and its true pairs by position.
struct TruthScene {
  std::vector<StripeSegment> left, right;
  std::set<std::pair<int, int>> pairs;
  int achievable = 0;  // the largest one-to-one subset of `pairs`
  stereo::Matrix34d P_left, P_right;
  double table_z = 0.0;
};

std::vector<StripeSegment> Converted(const std::vector<stereo::TruthSegment>& truth,
                                     std::map<int, int>& index_of_id) {
  std::vector<StripeSegment> out;
  for (const stereo::TruthSegment& t : truth) {
    StripeSegment s;
    s.id = static_cast<int>(out.size());
    s.y_first = t.y_first;
    s.x.assign(t.x.begin(), t.x.end());
    index_of_id[t.id] = s.id;
    out.push_back(std::move(s));
  }
  return out;
}

// Size of a maximum matching of `pairs` (Kuhn's augmenting paths).
int MaximumMatching(const std::set<std::pair<int, int>>& pairs) {
  std::map<int, std::vector<int>> adjacent;
  for (const auto& [l, r] : pairs) adjacent[l].push_back(r);
  std::map<int, int> owner;
  std::function<bool(int, std::set<int>&)> augment = [&](int l, std::set<int>& seen) {
    for (const int r : adjacent[l]) {
      if (!seen.insert(r).second) continue;
      if (!owner.count(r) || augment(owner[r], seen)) {
        owner[r] = l;
        return true;
      }
    }
    return false;
  };
  int size = 0;
  for (const auto& [l, unused] : adjacent) {
    std::set<int> seen;
    size += augment(l, seen);
  }
  return size;
}

// One rendered scene's truth (supersample 1: only the truth is used).
TruthScene RenderTruth(int seed) {
  synth::RenderOptions options;
  options.imaging.supersample = 1;
  const synth::RenderedScene rendered = synth::RenderScene(synth::MakeRandomScene(seed), options);
  TruthScene scene;
  std::map<int, int> left_index, right_index;
  scene.left = Converted(rendered.truth.segments_left, left_index);
  scene.right = Converted(rendered.truth.segments_right, right_index);
  for (const stereo::TruthPair& p : rendered.truth.pairs) {
    scene.pairs.insert({left_index.at(p.left), right_index.at(p.right)});
  }
  scene.achievable = MaximumMatching(scene.pairs);
  scene.P_left = rendered.scene.left.P;
  scene.P_right = rendered.scene.right.P;
  scene.table_z = rendered.scene.table_z;
  return scene;
}

// Seeds 500..519, rendered once per test process.
const std::vector<TruthScene>& Scenes() {
  static const std::vector<TruthScene> scenes = [] {
    std::vector<TruthScene> out;
    for (int seed = 500; seed < 520; ++seed) out.push_back(RenderTruth(seed));
    return out;
  }();
  return scenes;
}

// The paper's options with d from the nearest working depth, 0.6 m.
MatchOptions PaperOptions(const TruthScene& scene) {
  MatchOptions options;
  options.disparity.max.constant_px =
      stereo::MaxDisparityPx(scene.P_left, scene.P_right, 0.6).value();
  return options;
}

// Row overlap and the table-top working volume: the table to 0.15 m above it (the tallest
// everyday object the renderer places is a 0.125 m can), 1 px margin.
MatchOptions VolumeOptions(const TruthScene& scene) {
  MatchOptions options;
  options.epipolar = EpipolarRule::kRowOverlap;
  options.disparity =
      stereo::WorkingVolumeDisparity(scene.P_left, scene.P_right, scene.table_z, 0.15, 1.0).value();
  return options;
}

struct Score {
  int predicted = 0, correct = 0, truth = 0, achievable = 0;
  double precision() const { return predicted ? static_cast<double>(correct) / predicted : 0.0; }
  double recall() const { return truth ? static_cast<double>(correct) / truth : 0.0; }
};

Score Evaluate(Matcher matcher, const std::function<MatchOptions(const TruthScene&)>& options) {
  Score score;
  for (const TruthScene& scene : Scenes()) {
    const auto result = MatchSegments(scene.left, scene.right, options(scene), matcher);
    EXPECT_TRUE(result.has_value());
    if (!result) continue;
    score.predicted += static_cast<int>(result->pairs.size());
    for (const SegmentPair& p : result->pairs)
      score.correct += scene.pairs.count({p.left, p.right});
    score.truth += static_cast<int>(scene.pairs.size());
    score.achievable += scene.achievable;
  }
  return score;
}

void Report(const char* config, const char* matcher, const Score& s) {
  std::printf(
      "[ accuracy ] %-14s %-11s precision %.4f recall %.4f (%d of %d true pairs, %d "
      "predicted; a one-to-one matcher can reach %d)\n",
      config, matcher, s.precision(), s.recall(), s.correct, s.truth, s.predicted, s.achievable);
}

}  // namespace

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

namespace {

// The constraints and penalties of the header, written out pair by pair over all S x T pairs.
std::vector<SegmentPair> ScanEveryPair(const std::vector<StripeSegment>& left,
                                       const std::vector<StripeSegment>& right,
                                       const MatchOptions& o) {
  auto in_window = [&](double x, double y, double disparity) {
    return disparity > o.disparity.min.At(x, y) && disparity < o.disparity.max.At(x, y);
  };
  struct Raw {
    int s, t;
    double p[3];
  };
  std::vector<Raw> raw;
  double max_p[3] = {0, 0, 0};
  for (int s = 0; s < static_cast<int>(left.size()); ++s) {
    for (int t = 0; t < static_cast<int>(right.size()); ++t) {
      const StripeSegment& a = left[s];
      const StripeSegment& b = right[t];
      int y0, y1;
      if (o.epipolar == EpipolarRule::kEndPoints) {
        if (std::abs(a.y_first - b.y_first) > o.epipolar_tolerance_px) continue;
        if (std::abs(a.y_last() - b.y_last()) > o.epipolar_tolerance_px) continue;
        if (!in_window(a.x.front(), a.y_first, a.x.front() - b.x.front())) continue;
        if (!in_window(a.x.back(), a.y_last(), a.x.back() - b.x.back())) continue;
      } else {
        y0 = std::max(a.y_first, b.y_first);
        y1 = std::min(a.y_last(), b.y_last());
        if (y1 < y0 || y1 - y0 + 1 < o.min_row_overlap * std::min(a.length(), b.length())) {
          continue;
        }
        if (!in_window(a.x_at(y0), y0, a.x_at(y0) - b.x_at(y0))) continue;
        if (!in_window(a.x_at(y1), y1, a.x_at(y1) - b.x_at(y1))) continue;
      }
      Raw r{s, t, {}};
      r.p[0] =
          std::abs((double(a.x.front()) + a.x.back()) / 2 - (double(b.x.front()) + b.x.back()) / 2);
      r.p[1] = std::abs((a.y_first + a.y_last()) / 2.0 - (b.y_first + b.y_last()) / 2.0);
      r.p[2] = std::abs(a.length() - b.length());
      for (int l = 0; l < 3; ++l) max_p[l] = std::max(max_p[l], r.p[l]);
      raw.push_back(r);
    }
  }
  std::vector<SegmentPair> out;
  for (const Raw& r : raw) {
    double total = 0;
    for (int l = 0; l < 3; ++l) total += max_p[l] > 0 ? o.alpha[l] * r.p[l] / max_p[l] : 0.0;
    out.push_back({r.s, r.t, total});
  }
  return out;
}

void ExpectSameCandidates(const std::vector<SegmentPair>& found,
                          const std::vector<SegmentPair>& expected) {
  ASSERT_EQ(found.size(), expected.size());
  for (std::size_t k = 0; k < found.size(); ++k) {
    EXPECT_EQ(found[k].left, expected[k].left);
    EXPECT_EQ(found[k].right, expected[k].right);
    EXPECT_NEAR(found[k].penalty, expected[k].penalty, 1e-12);
  }
}

// Random segment sets: nearly vertical stripes across a wide image, true partners shifted by
// 40..100 px with ends moved by a row or two (some cut short), and spurious segments both sides.
struct RandomSets {
  std::vector<StripeSegment> left, right;
};

RandomSets MakeRandomSets(int n, std::uint32_t seed, double width = 3.2) {
  std::mt19937 rng(seed);
  auto uniform = [&](double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(rng);
  };
  auto integer = [&](int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); };
  RandomSets sets;
  for (int k = 0; k < n; ++k) {
    const int y_first = integer(0, 440);
    const int rows = integer(2, 486 - y_first);
    const double x0 = uniform(0.0, width * n), slope = uniform(-0.05, 0.05);
    sets.left.push_back(Line(y_first, rows, x0, slope));
    if (integer(0, 9) == 0) {  // spurious on the right
      sets.right.push_back(Line(integer(0, 440), integer(2, 40), uniform(0.0, width * n)));
      continue;
    }
    const double disparity = uniform(40.0, 100.0);
    int first = y_first + integer(-1, 1), last = y_first + rows - 1 + integer(-1, 1);
    if (integer(0, 4) == 0) last = first + (last - first) / 2;  // cut short in the right image
    first = std::max(first, 0);
    if (last < first) last = first;
    std::vector<float> x;
    for (int y = first; y <= last; ++y) {
      x.push_back(static_cast<float>(x0 + slope * (y - y_first) - disparity + uniform(-0.2, 0.2)));
    }
    sets.right.push_back(Segment(first, std::move(x)));
  }
  return sets;
}

}  // namespace

// The index finds exactly the pairs a scan of all S x T pairs finds, with the same penalties,
// under both epipolar rules, constant and affine windows, on random sets and rendered scenes.
TEST(FindCandidates, IndexAgreesWithAScanOfEveryPair) {
  for (int trial = 0; trial < 6; ++trial) {
    const RandomSets sets = MakeRandomSets(120, 77 + trial);
    for (const EpipolarRule rule : {EpipolarRule::kEndPoints, EpipolarRule::kRowOverlap}) {
      MatchOptions options;
      options.epipolar = rule;
      if (trial % 2) options.disparity = {{30, 0.01, 0.02}, {90, -0.02, 0.05}};
      const auto found = stereo::FindCandidates(sets.left, sets.right, options);
      ASSERT_TRUE(found);
      ExpectSameCandidates(found->pairs, ScanEveryPair(sets.left, sets.right, options));
      EXPECT_EQ(found->counts.pairs, 120 * 120);
      EXPECT_LT(found->counts.examined, found->counts.pairs / 2);  // the index prunes
    }
  }
  const TruthScene scene = RenderTruth(503);
  for (const MatchOptions& options : {PaperOptions(scene), VolumeOptions(scene)}) {
    const auto found = stereo::FindCandidates(scene.left, scene.right, options);
    ASSERT_TRUE(found);
    ExpectSameCandidates(found->pairs, ScanEveryPair(scene.left, scene.right, options));
  }
}

// Each normalised penalty reaches 1 at its maximum: one candidate pair carrying the largest of
// all three raw penalties totals sum(alpha), and identical segments total 0.
TEST(FindCandidates, PenaltiesAreNormalisedToTheirMaximum) {
  const std::vector<StripeSegment> left = {Line(0, 20, 100), Line(40, 30, 200)};
  const std::vector<StripeSegment> right = {Line(0, 20, 60), Line(41, 27, 150)};
  const auto found = stereo::FindCandidates(left, right, MatchOptions{});
  ASSERT_TRUE(found);
  ASSERT_EQ(found->pairs.size(), 2u);
  EXPECT_NEAR(found->pairs[0].penalty, 0.3 * 40.0 / 50.0, 1e-12);  // only x differs
  EXPECT_NEAR(found->pairs[1].penalty, 1.0, 1e-12);                // the largest of all three
}

// d = f B / Z_min on the renderer's rig (f = 700 px, B = 0.12 m); a general, swapped or
// non-finite rig, or a depth <= 0, is an Error.
TEST(MaxDisparityPx, IsFocalTimesBaselineOverDepth) {
  synth::RigOptions rig_options;
  const synth::Rig rig = synth::MakeRig(rig_options, 0.0);
  const stereo::Matrix34d P_left = rig.left.Model().P, P_right = rig.right.Model().P;
  const auto d = stereo::MaxDisparityPx(P_left, P_right, 0.6);
  ASSERT_TRUE(d);
  EXPECT_NEAR(*d, 700.0 * 0.12 / 0.6, 1e-6);
  EXPECT_NEAR(stereo::MaxDisparityPx(3.0 * P_left, -2.0 * P_right, 0.6).value(), *d, 1e-6);
  EXPECT_FALSE(stereo::MaxDisparityPx(P_left, P_right, 0.0));
  EXPECT_FALSE(stereo::MaxDisparityPx(P_left, P_right, std::nan("")));
  const auto swapped = stereo::MaxDisparityPx(P_right, P_left, 0.6);
  ASSERT_FALSE(swapped);
  EXPECT_NE(swapped.error().message.find("swapped"), std::string::npos);
  rig_options.general = true;
  const synth::Rig general = synth::MakeRig(rig_options, 0.0);
  const auto verged = stereo::MaxDisparityPx(general.left.Model().P, general.right.Model().P, 0.6);
  ASSERT_FALSE(verged);
  EXPECT_NE(verged.error().message.find("rectify"), std::string::npos);
  stereo::Matrix34d bad = P_left;
  bad(1, 2) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(stereo::MaxDisparityPx(bad, P_right, 0.6));
  EXPECT_FALSE(stereo::MaxDisparityPx(stereo::Matrix34d::Zero(), P_right, 0.6));
}

// The plane's affine disparity equals x_left - x_right of the plane point each left pixel sees,
// found by intersecting the pixel's ray with the plane and projecting it into the right camera.
TEST(PlaneDisparity, AgreesWithProjectingThePlanePoint) {
  const synth::Rig rig = synth::MakeRig(synth::RigOptions{}, 0.0);
  const stereo::Matrix34d P_left = rig.left.Model().P, P_right = rig.right.Model().P;
  for (const double z : {0.0, 0.15, -0.3}) {
    const auto plane = stereo::PlaneDisparity(P_left, P_right, z);
    ASSERT_TRUE(plane);
    for (const auto& [x, y] : {std::pair{0.0, 485.0}, {320.0, 243.0}, {639.0, 300.0}}) {
      const synth::Ray ray = rig.left.PixelRay(x, y);
      const double t = (z - ray.origin.z()) / ray.direction.z();
      ASSERT_GT(t, 0.0);
      const Eigen::Vector3d point = ray.origin + t * ray.direction;
      const Eigen::Vector2d right = stereo::ProjectPoint(P_right, point);
      EXPECT_NEAR(plane->At(x, y), x - right.x(), 1e-6) << z << " " << x << " " << y;
    }
  }
  const Eigen::Vector3d centre = stereo::CameraCentre(P_left);
  EXPECT_FALSE(stereo::PlaneDisparity(P_left, P_right, centre.z()));
  EXPECT_FALSE(stereo::WorkingVolumeDisparity(P_left, P_right, 0.0, centre.z() + 0.1, 1.0));
  EXPECT_FALSE(stereo::WorkingVolumeDisparity(P_left, P_right, 0.0, 0.0, 1.0));
  EXPECT_FALSE(stereo::WorkingVolumeDisparity(P_left, P_right, 0.0, 0.15, -1.0));
}

// Every true pair's disparity, at every row both segments cover, lies inside the working-volume
// window: the window prunes only wrong pairs.
TEST(WorkingVolumeDisparity, HoldsEveryTruePair) {
  int rows = 0;
  for (const TruthScene& scene : Scenes()) {
    const MatchOptions options = VolumeOptions(scene);
    for (const auto& [s, t] : scene.pairs) {
      const StripeSegment& a = scene.left[s];
      const StripeSegment& b = scene.right[t];
      for (int y = std::max(a.y_first, b.y_first); y <= std::min(a.y_last(), b.y_last()); ++y) {
        const double disparity = a.x_at(y) - b.x_at(y);
        EXPECT_GT(disparity, options.disparity.min.At(a.x_at(y), y));
        EXPECT_LT(disparity, options.disparity.max.At(a.x_at(y), y));
        ++rows;
      }
    }
  }
  EXPECT_GT(rows, 100000);
}

// Along one epipolar band the ordered matcher keeps left-to-right order: of two crossing
// candidates of equal penalty it keeps the chain that does not cross, and a pair whose penalty
// is not below the gate stays unmatched.
TEST(OrderedMatcher, KeepsLeftToRightOrder) {
  // Three stripes; right copies shifted by 50 px; left 1 could also pair with right 0.
  const std::vector<StripeSegment> left = {Line(0, 100, 100), Line(0, 100, 115), Line(0, 100, 130)};
  const std::vector<StripeSegment> right = {Line(0, 100, 50), Line(0, 100, 65), Line(0, 100, 80)};
  MatchOptions options;
  options.disparity = {{40, 0, 0}, {70, 0, 0}};
  options.no_match_gate = 2.0;
  const auto result = MatchSegments(left, right, options, Matcher::kOrdered);
  ASSERT_TRUE(result);
  ASSERT_EQ(result->pairs.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(result->pairs[k].left, k);
    EXPECT_EQ(result->pairs[k].right, k);
  }
  EXPECT_EQ(result->counts.components, 1);
  options.no_match_gate = 1e-3;  // below every penalty but the 0 of identical rows and x
  const auto gated = MatchSegments(left, right, options, Matcher::kOrdered);
  ASSERT_TRUE(gated);
  EXPECT_TRUE(gated->pairs.empty());
  EXPECT_NE(gated->empty_reason.find("no_match_gate"), std::string::npos);
}

// Two cheap pairs that cross (left 0 -> right 1 and left 1 -> right 0 on the same rows) are
// what the assignment takes; the ordered matcher keeps only the better of them, in both its
// exact (step 1) and its sampled form.
TEST(OrderedMatcher, NeverMatchesCrossingPairs) {
  const std::vector<StripeSegment> left = {Line(0, 100, 100), Line(0, 60, 115)};
  const std::vector<StripeSegment> right = {Line(0, 60, 50), Line(0, 100, 65)};
  MatchOptions options;
  options.epipolar = EpipolarRule::kRowOverlap;
  options.disparity = {{30, 0, 0}, {70, 0, 0}};
  const auto assigned = MatchSegments(left, right, options, Matcher::kAssignment);
  ASSERT_TRUE(assigned);
  ASSERT_EQ(assigned->pairs.size(), 2u);
  EXPECT_EQ(assigned->pairs[0].right, 1);
  EXPECT_EQ(assigned->pairs[1].right, 0);
  for (const int step : {1, 8}) {
    options.ordered_row_step = step;
    const auto ordered = MatchSegments(left, right, options, Matcher::kOrdered);
    ASSERT_TRUE(ordered);
    ASSERT_EQ(ordered->pairs.size(), 1u) << step;
    EXPECT_EQ(ordered->pairs[0].left, 0);
    EXPECT_EQ(ordered->pairs[0].right, 1);
  }
}

// Random sets of every size, degenerate ones included (one-row segments, equal x, overlapping
// copies): every matcher returns an at most one-to-one subset of the candidates, and the
// assignment's total cost is never above the other two matchers'. Runs under ASan and UBSan.
TEST(MatchSegments, RandomSetsGiveOneToOneSubsetsOfTheCandidates) {
  for (int trial = 0; trial < 40; ++trial) {
    RandomSets sets = MakeRandomSets(1 + trial * 3, 900 + trial, trial % 3 == 0 ? 0.3 : 3.2);
    if (trial % 5 == 0) {  // degenerate additions
      sets.left.push_back(Line(10, 1, 200));
      sets.right.push_back(Line(10, 1, 150));
      sets.right.push_back(Line(10, 1, 150));
      sets.left.push_back(sets.left.front());
    }
    for (const EpipolarRule rule : {EpipolarRule::kEndPoints, EpipolarRule::kRowOverlap}) {
      MatchOptions options;
      options.epipolar = rule;
      options.no_match_gate = 0.2 + 0.05 * (trial % 20);
      const auto candidates = stereo::FindCandidates(sets.left, sets.right, options);
      ASSERT_TRUE(candidates);
      std::map<std::pair<int, int>, double> penalty;
      for (const SegmentPair& c : candidates->pairs) penalty[{c.left, c.right}] = c.penalty;
      double cost[3] = {0, 0, 0};
      for (int m = 0; m < 3; ++m) {
        const auto result = MatchSegments(sets.left, sets.right, options, kMatchers[m]);
        ASSERT_TRUE(result);
        std::set<int> lefts, rights;
        cost[m] = options.no_match_gate / 2 * (sets.left.size() + sets.right.size());
        for (const SegmentPair& p : result->pairs) {
          EXPECT_TRUE(lefts.insert(p.left).second);
          EXPECT_TRUE(rights.insert(p.right).second);
          ASSERT_TRUE(penalty.count({p.left, p.right}));
          EXPECT_EQ(p.penalty, (penalty[{p.left, p.right}]));
          cost[m] += p.penalty - options.no_match_gate;
        }
        EXPECT_EQ(result->pairs.empty(), !result->empty_reason.empty());
      }
      EXPECT_LE(cost[1], cost[0] + 1e-9);
      EXPECT_LE(cost[1], cost[2] + 1e-9);
    }
  }
}

// Pair precision and recall of each matcher on the truth segments of seeds 500..519 (about 77
// segments an image), with the paper's constraints (end points, 0 < disparity < d) and with row
// overlap inside the table-top working volume. Recall counts every true pair; a one-to-one
// matcher can reach 1471 of the 1533 (0.96), as a segment cut in two in one image has two true
// partners. Each threshold sits a margin below what the matcher scores.
namespace {

struct Expectation {
  const char* name;
  Matcher matcher;
  stereo::ConflictRule conflict;
  double precision, recall;
};

void ExpectAccuracy(const char* config,
                    const std::function<MatchOptions(const TruthScene&)>& make_options,
                    std::initializer_list<Expectation> expectations) {
  for (const Expectation& e : expectations) {
    const Score score = Evaluate(e.matcher, [&](const TruthScene& scene) {
      MatchOptions options = make_options(scene);
      options.conflict = e.conflict;
      return options;
    });
    Report(config, e.name, score);
    EXPECT_GE(score.precision(), e.precision) << e.name;
    EXPECT_GE(score.recall(), e.recall) << e.name;
  }
}

}  // namespace

// The paper's window is too wide for this rig: disparities span 52..107 px against a 16 px
// stripe spacing, every full-height table stripe has 5 to 8 candidates alike in y and length,
// and the x penalty picks the least disparity. A quarter of the true pairs also fail the
// end-point rule. Scores: about 0.60 / 0.47 (paper), 0.59 / 0.46 (paper, lower penalty, and
// assignment), 0.63 / 0.49 (ordered); a broken matcher falls far below even these.
TEST(MatchAccuracy, PaperConstraints) {
  using stereo::ConflictRule;
  ExpectAccuracy("paper window", PaperOptions,
                 {{"paper", Matcher::kPaper, ConflictRule::kRegret, 0.55, 0.42},
                  {"paper-lower", Matcher::kPaper, ConflictRule::kLowerPenalty, 0.54, 0.41},
                  {"assignment", Matcher::kAssignment, ConflictRule::kRegret, 0.54, 0.41},
                  {"ordered", Matcher::kOrdered, ConflictRule::kRegret, 0.59, 0.44}});
}

// Inside the working volume a left segment keeps one or two candidates and the best matchers
// reach (nearly) every true pair a one-to-one matcher can: precision 0.998, recall 0.960 (the
// paper's matcher with the lower-penalty rule), 0.997 / 0.959 (ordered), 0.986 / 0.951
// (assignment). The regret rule lets a segment with a single (wrong) candidate evict the right
// one: 0.93 / 0.90.
TEST(MatchAccuracy, WorkingVolume) {
  using stereo::ConflictRule;
  ExpectAccuracy("working volume", VolumeOptions,
                 {{"paper", Matcher::kPaper, ConflictRule::kRegret, 0.90, 0.87},
                  {"paper-lower", Matcher::kPaper, ConflictRule::kLowerPenalty, 0.99, 0.955},
                  {"assignment", Matcher::kAssignment, ConflictRule::kRegret, 0.98, 0.945},
                  {"ordered", Matcher::kOrdered, ConflictRule::kRegret, 0.99, 0.955}});
}
