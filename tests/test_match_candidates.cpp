// The segment matcher's candidates and constraints: the candidate index against a scan of every
// pair, normalised penalties, the disparity bounds against projection, the ordered matcher's
// order, and random sets of every size.
#include "match_fixtures.hpp"

using namespace match_fixtures;  // NOLINT: the matcher suites share one set of fixtures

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
