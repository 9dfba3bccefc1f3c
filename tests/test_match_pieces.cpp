// A stripe broken into pieces in one image: the shared-row penalties, per-row uniqueness, the
// table-plane stage, and the row-by-row scoring of pairs and points.
#include <gtest/gtest.h>

#include "match_fixtures.hpp"
#include "stereo/match_score.hpp"

namespace {

using match_fixtures::Line;
using stereo::DisparityBound;
using stereo::PenaltyRule;
using stereo::StripeSegment;
using stereo::Uniqueness;

// Left: one stripe (rows 0..99, x = 300) and its neighbour (x = 316). Right: the first stripe in
// two pieces (rows 0..39 and 45..99) at disparity 50, the neighbour whole at disparity 50.
struct BrokenStripe {
  std::vector<StripeSegment> left{Line(0, 100, 300.0), Line(0, 100, 316.0)};
  std::vector<StripeSegment> right{Line(0, 40, 250.0), Line(45, 55, 250.0), Line(0, 100, 266.0)};
};

stereo::MatchOptions Options() {
  stereo::MatchOptions o;
  o.epipolar = stereo::EpipolarRule::kRowOverlap;
  o.disparity.min = DisparityBound{40.0, 0.0, 0.0};
  o.disparity.max = DisparityBound{75.0, 0.0, 0.0};
  return o;
}

std::set<std::pair<int, int>> Pairs(const stereo::MatchResult& r) {
  std::set<std::pair<int, int>> out;
  for (const auto& p : r.pairs) out.insert({p.left, p.right});
  return out;
}

TEST(SharedRowPenalties, APieceInsideItsStripeCostsNoRowsOrPosition) {
  // Candidates of left[0]: both right pieces (disparity 50) and the neighbour (disparity 34:
  // outside the window). Under the shared-row rule a piece lying inside left[0]'s rows has
  // P_2 = 0; under the paper's, its y position is off by the piece's offset from the middle.
  const BrokenStripe s;
  auto o = Options();
  o.alpha = {0.0, 1.0, 0.0};
  o.penalties = PenaltyRule::kSharedRows;
  const auto shared = stereo::FindCandidates(s.left, s.right, o);
  ASSERT_TRUE(shared.has_value());
  for (const auto& c : shared->pairs) {
    if (c.left == 0 && c.right <= 1) {
      EXPECT_EQ(c.penalty, 0.0) << c.right;
    }
  }
  o.penalties = PenaltyRule::kPaper;
  const auto paper = stereo::FindCandidates(s.left, s.right, o);
  ASSERT_TRUE(paper.has_value());
  int positive = 0;
  for (const auto& c : paper->pairs) positive += (c.left == 0 && c.penalty > 0.0) ? 1 : 0;
  EXPECT_EQ(positive, 2);
}

TEST(SharedRowPenalties, XPenaltyIsTheDisparityAboveTheWindowFloor) {
  // Two candidates for one left segment at disparities 45 and 60 with the floor at 40: P_1 is
  // 5 and 20 before normalisation, so 0.25 and 1 after.
  const std::vector<StripeSegment> left{Line(0, 50, 300.0)};
  const std::vector<StripeSegment> right{Line(0, 50, 255.0), Line(0, 50, 240.0)};
  auto o = Options();
  o.alpha = {1.0, 0.0, 0.0};
  o.penalties = PenaltyRule::kSharedRows;
  const auto c = stereo::FindCandidates(left, right, o);
  ASSERT_TRUE(c.has_value());
  ASSERT_EQ(c->pairs.size(), 2u);
  EXPECT_NEAR(c->pairs[0].penalty, 0.25, 1e-9);
  EXPECT_NEAR(c->pairs[1].penalty, 1.0, 1e-9);
}

TEST(RowUniqueness, BothPiecesOfABrokenStripePairWithItsWholeSegment) {
  const BrokenStripe s;
  auto o = Options();
  o.penalties = PenaltyRule::kSharedRows;
  o.uniqueness = Uniqueness::kSegment;
  const auto one_to_one = stereo::MatchSegments(s.left, s.right, o, stereo::Matcher::kOrdered);
  ASSERT_TRUE(one_to_one.has_value());
  const auto segment_pairs = Pairs(*one_to_one);
  EXPECT_EQ(segment_pairs.count({0, 0}) + segment_pairs.count({0, 1}), 1u);

  o.uniqueness = Uniqueness::kRow;
  const auto by_row = stereo::MatchSegments(s.left, s.right, o, stereo::Matcher::kOrdered);
  ASSERT_TRUE(by_row.has_value());
  const auto row_pairs = Pairs(*by_row);
  EXPECT_TRUE(row_pairs.count({0, 0}) && row_pairs.count({0, 1}));
  EXPECT_TRUE(row_pairs.count({1, 2}));
  EXPECT_EQ(row_pairs.size(), 3u);
}

TEST(RowUniqueness, APieceEndingJustInsideABandDoesNotHideTheNextPiece) {
  // Left: one stripe, rows 0..99. Right: it in two pieces, rows 0..52 at disparity 50 and
  // 51..99 at disparity 52 (the stripe on a small object), sharing rows 51 and 52. With a band
  // every 8 rows, the band starting at row 51 runs its programme there, where the first piece
  // (the lower penalty) still stands, so the second earns no vote; solving every band pairs
  // both pieces.
  const std::vector<StripeSegment> left{Line(0, 100, 300.0)};
  const std::vector<StripeSegment> right{Line(0, 53, 250.0), Line(51, 49, 248.0)};
  auto o = Options();
  o.penalties = PenaltyRule::kSharedRows;
  o.uniqueness = Uniqueness::kRow;
  o.ordered_row_step = 8;
  const auto coarse = stereo::MatchSegments(left, right, o, stereo::Matcher::kOrdered);
  ASSERT_TRUE(coarse.has_value());
  EXPECT_EQ(Pairs(*coarse), (std::set<std::pair<int, int>>{{0, 0}}));
  o.ordered_row_step = 1;
  const auto exact = stereo::MatchSegments(left, right, o, stereo::Matcher::kOrdered);
  ASSERT_TRUE(exact.has_value());
  EXPECT_EQ(Pairs(*exact), (std::set<std::pair<int, int>>{{0, 0}, {0, 1}}));
}

TEST(RowUniqueness, TwoPartnersOnTheSameRowsAreNeverBothTaken) {
  // Right: two overlapping candidates for one left segment on the same rows: one is taken.
  const std::vector<StripeSegment> left{Line(0, 60, 300.0)};
  const std::vector<StripeSegment> right{Line(0, 60, 250.0), Line(5, 50, 245.0)};
  auto o = Options();
  o.uniqueness = Uniqueness::kRow;
  const auto r = stereo::MatchSegments(left, right, o, stereo::Matcher::kOrdered);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->pairs.size(), 1u);
}

TEST(SupportPlane, PairsOnThePlaneAreTakenFirst) {
  // The left stripe has two candidates: right[0] at disparity 50 (on the plane d = 50) and
  // right[1] at 60. With alpha on the length only, the matchers alone prefer right[1] (same
  // length); the plane stage takes right[0].
  const std::vector<StripeSegment> left{Line(0, 80, 300.0)};
  const std::vector<StripeSegment> right{Line(0, 40, 250.0), Line(0, 80, 240.0)};
  auto o = Options();
  o.alpha = {0.0, 0.0, 1.0};
  for (const auto m : match_fixtures::kMatchers) {
    o.support.enabled = false;
    const auto plain = stereo::MatchSegments(left, right, o, m);
    ASSERT_TRUE(plain.has_value());
    EXPECT_EQ(Pairs(*plain), (std::set<std::pair<int, int>>{{0, 1}})) << stereo::MatcherName(m);
    o.support.enabled = true;
    o.support.plane = DisparityBound{50.0, 0.0, 0.0};
    const auto first = stereo::MatchSegments(left, right, o, m);
    ASSERT_TRUE(first.has_value());
    EXPECT_EQ(Pairs(*first), (std::set<std::pair<int, int>>{{0, 0}})) << stereo::MatcherName(m);
    EXPECT_EQ(first->counts.on_support, 1);
  }
  o.support.tolerance_px = 0.0;
  EXPECT_FALSE(o.Validate().has_value());
}

// Truth for BrokenStripe: left stripe 0 is truth 1 (rows 0..99), right truth 10 (rows 0..39) and
// 11 (45..99) are its pieces; left 2 / right 12 the neighbour.
stereo::SceneTruth BrokenTruth() {
  auto truth_segment = [](int id, int stripe, int y_first, int rows, double x) {
    stereo::TruthSegment t;
    t.id = id;
    t.stripe = stripe;
    t.y_first = y_first;
    t.x.assign(rows, x);
    return t;
  };
  stereo::SceneTruth truth;
  truth.segments_left = {truth_segment(1, 0, 0, 100, 300.0), truth_segment(2, 1, 0, 100, 316.0)};
  truth.segments_right = {truth_segment(10, 0, 0, 40, 250.0), truth_segment(11, 0, 45, 55, 250.0),
                          truth_segment(12, 1, 0, 100, 266.0)};
  truth.pairs = {{1, 10}, {1, 11}, {2, 12}};
  return truth;
}

TEST(ScoreRows, JudgesPairsAndPointsRowByRow) {
  const BrokenStripe s;
  const auto truth = BrokenTruth();
  // All three right pairs: every row right.
  std::vector<stereo::PredictedPair> right_pairs{{0, 0}, {0, 1}, {1, 2}};
  auto score = stereo::ScoreRows(s.left, s.right, right_pairs, truth);
  EXPECT_EQ(score.pairs.predicted, 3);
  EXPECT_EQ(score.pairs.correct, 3);
  EXPECT_EQ(score.pairs.truth_pairs, 3);
  EXPECT_EQ(score.pairs.found, 3);
  EXPECT_EQ(score.points.predicted, 195);
  EXPECT_EQ(score.points.correct, 195);
  EXPECT_EQ(score.points.findable, 195);
  EXPECT_EQ(score.points.found, 195);

  // One piece and a swapped pair (left stripe 1 with the first piece, rows 0..39): the swap is
  // wrong on all its rows; the neighbour's true pair is then not found.
  std::vector<stereo::PredictedPair> some{{0, 1}, {1, 0}};
  score = stereo::ScoreRows(s.left, s.right, some, truth);
  EXPECT_EQ(score.pairs.predicted, 2);
  EXPECT_EQ(score.pairs.correct, 1);
  EXPECT_EQ(score.pairs.found, 1);
  EXPECT_EQ(score.points.predicted, 95);
  EXPECT_EQ(score.points.correct, 55);
  EXPECT_NEAR(score.points.recall(), 55.0 / 195.0, 1e-12);

  // A left segment that a second truth stripe's x crosses only outside the tolerance: noise.
  const std::vector<StripeSegment> noisy_left{Line(0, 100, 305.0), s.left[1]};
  score = stereo::ScoreRows(noisy_left, s.right, right_pairs, truth);
  EXPECT_EQ(score.pairs.correct, 1);
  EXPECT_EQ(score.points.correct, 100);
}

}  // namespace
