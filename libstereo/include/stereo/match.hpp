// Line-segment pair match: which stripe segment of the left image is the same stretch of stripe
// as which segment of the right image.
//
// Paper, "Line-segment pair match": the left and right segment sets L^l = {L^l_s} (s < S) and
// L^r = {L^r_t} (t < T) are compared pair by pair. A pair (s, t) is a candidate only if it meets
// the epipolar constraint (its end points lie on the same rows, |delta_y| = 0 within a tolerance)
// and the disparity constraint (0 < delta_x = x_left - x_right < d, d the disparity of the
// nearest working depth). Each candidate gets three penalties P_lambda(s, t) =
// |v^l_lambda(s) - v^r_lambda(t)| (x position, y position, length), each normalised by its
// maximum over all candidates, and the total penalty P(s, t) = sum_lambda alpha_lambda *
// normalised P_lambda. Three matchers turn the candidates into an at most one-to-one set of
// pairs: the paper's (minimum P over t for each s, then an adjustment of conflicts), the optimal
// assignment of the same cost, and an ordering-constrained dynamic programme along epipolar
// bands.
//
// What the paper leaves open, decided here:
//   * The x position of a segment is the x of the midpoint of its two end points,
//     (x(y_first) + x(y_last)) / 2; its y position is the midpoint's y, (y_first + y_last) / 2;
//     its length is its number of rows. The paper describes a segment by its end points (1v, 2v)
//     and states both constraints on them, so the midpoint of the end points is the position
//     that needs nothing else; for a straight segment it is also its mean x and mean y. Rows
//     rather than the chord's length because the segments are nearly vertical and the paper
//     measures segments in pixels (C_i). Consequence: under the end-point rule P_1 is the mean
//     end-point disparity, so the paper's x penalty favours the candidate of least disparity
//     (the farthest surface); this suits the paper's rig (baseline small against the depth,
//     disparity below the stripe spacing) and misleads on a rig whose disparity spans several
//     stripe spacings, such as the renderer's default (52 to 107 px against 16 px).
//   * The disparity window may depend on the pixel: each bound is an affine function of the left
//     pixel, exact for the disparity of a plane on a parallel rig. Constants (0, d) are the
//     paper's; WorkingVolumeDisparity() gives the window of a table-top working volume (no point
//     below the table, none higher than the tallest object), which prunes far more.
//   * The epipolar rule is the paper's (both end points on the same rows) or a row-overlap rule
//     for segments cut short in one image by occlusion (see EpipolarRule).
//   * The paper shows its adjustment only on a 2 x 2 example; AdjustToOneToOne states the
//     general rule (ConflictRule: by regret, which compares the example's two resolutions, by
//     default; or by the lower penalty, which the example agrees with too).
//
// Conventions (docs/conventions.md): pixel (0, 0) is the centre of the top-left pixel, x right,
// y down; rows are epipolar lines (a parallel or rectified rig); disparity_px = x_left - x_right
// > 0; pair indices are positions in the input spans, not StripeSegment::id.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "stereo/camera.hpp"
#include "stereo/expected.hpp"
#include "stereo/stripe_segment.hpp"

namespace stereo {

enum class Matcher {
  kPaper,       // minimum total penalty per left segment, then the paper's conflict adjustment
  kAssignment,  // minimum-cost one-to-one assignment with a "no match" gate (Hungarian)
  kOrdered,     // left-to-right order kept along each epipolar band (dynamic programming)
};

// "paper", "assignment", "ordered"; anything else is an Error naming the word and the choices.
Expected<Matcher> ParseMatcher(std::string_view name);
const char* MatcherName(Matcher matcher);

// Which pairs meet the epipolar constraint.
enum class EpipolarRule {
  // The paper's: |y_first(s) - y_first(t)| <= tolerance and |y_last(s) - y_last(t)| <= tolerance;
  // the disparity constraint is tested at the two pairs of end points.
  kEndPoints,
  // The rows of s and t overlap by at least min_row_overlap of the shorter segment; the disparity
  // constraint is tested at the first and the last shared row. Keeps the true pairs whose ends
  // differ because an object hides part of the stripe from one camera only (about a quarter of
  // the renderer's true pairs).
  kRowOverlap,
};

// kPaper: who keeps a right segment that several left segments choose (see AdjustToOneToOne).
enum class ConflictRule {
  // The paper's 2 x 2 example generalised: the resolution of lower total penalty wins, i.e. the
  // left segment that would lose more by moving to its next best (the larger regret) keeps it.
  kRegret,
  // The left segment of lower P(s, t) keeps it; the example's outcome too (1.622 < 4.954).
  // On the renderer's truth segments, row overlap inside the working volume, it scores pair
  // precision / recall 0.998 / 0.960 against kRegret's 0.93 / 0.90, which lets a segment with a
  // single, wrong candidate evict the right one (tests/test_match.cpp, MatchAccuracy).
  kLowerPenalty,
};

// How the three penalties of a candidate (s, t) are measured.
enum class PenaltyRule {
  // The paper's: P_1 = |x position(s) - x position(t)| (the disparity of the end points'
  // midpoints), P_2 = |y position(s) - y position(t)|, P_3 = |rows(s) - rows(t)|.
  kPaper,
  // For stripes broken into pieces (a stripe's segment in one image may be several in the
  // other): P_1 = the disparity above the window's lower bound on the middle shared row,
  // x_left - x_right - min.At(x_left, y) (with the paper's constant window, min = 0, this is
  // the disparity itself; with the working volume, the height above the table in disparity);
  // P_2 = rows of the shorter segment that the other does not cover (0 when one holds the
  // other); P_3 = |rows(s) - rows(t)| as the paper's. A piece of a long stripe then costs no more
  // than a segment of its own length.
  kSharedRows,
};

// Which segments a pair uses up.
enum class Uniqueness {
  kSegment,  // at most one partner per segment: the paper's one-to-one
  kRow,      // at most one partner per segment on each row: the pieces of a broken stripe in
             // one image may all pair with its one segment in the other, on disjoint rows
};

// An affine bound on the disparity at the left pixel (x, y):
//   disparity_px(x, y) = constant_px + per_x * x + per_y * y.
// A constant (per_x = per_y = 0) is the paper's d; the disparity of a plane on a parallel rig is
// exactly affine in the pixel (see PlaneDisparity).
struct DisparityBound {
  double constant_px = 0.0;  // px
  double per_x = 0.0;        // px of disparity per px of x
  double per_y = 0.0;        // px of disparity per px of y
  double At(double x, double y) const { return constant_px + per_x * x + per_y * y; }
};

// A candidate needs min.At(p) < x_left - x_right < max.At(p), p the left pixel, at both test
// points of the epipolar rule. The default, (0, 140) px, is the paper's window for the
// renderer's default rig (f = 700 px, B = 0.12 m) with its nearest point 0.6 m away.
struct DisparityWindow {
  DisparityBound min{0.0, 0.0, 0.0};
  DisparityBound max{140.0, 0.0, 0.0};
};

// A known surface that most stripes fall on (the table): pairs whose disparity follows it are
// matched before any matcher runs. A candidate follows the plane when its disparity lies within
// tolerance_px of plane.At(x_left, y) on at least min_fraction of its shared rows, and it shares
// at least min_rows rows. Such pairs are taken by most rows on the plane (then least penalty),
// at most one partner per segment on each row, so that the pieces of a stripe broken in one
// image all pair with its whole segment in the other; the segments they use are then left out of
// the chosen matcher. A wrong pair that follows the plane over many rows needs a neighbouring
// stripe exactly where the plane puts the right one, which the disparity window (spanning
// several stripe periods where the table is far) cannot rule out but the plane can.
struct SupportPlane {
  bool enabled = false;
  DisparityBound plane;  // the table's disparity (PlaneDisparity)
  double tolerance_px = 0.75;
  double min_fraction = 0.9;
  int min_rows = 5;
};

// Every option of the three matchers; the defaults are the paper's where it gives one.
struct MatchOptions {
  // alpha_1..3: weights of the normalised x position, y position and length penalties. The paper
  // uses (0.3, 0.3, 0.4). Finite, >= 0, not all zero.
  std::array<double, 3> alpha = {0.3, 0.3, 0.4};
  EpipolarRule epipolar = EpipolarRule::kEndPoints;
  PenaltyRule penalties = PenaltyRule::kPaper;
  // kOrdered only (the paper's matcher and the assignment are one-to-one by construction).
  Uniqueness uniqueness = Uniqueness::kSegment;
  // kEndPoints: the largest |delta_y| of an end point, px; finite, >= 0.
  double epipolar_tolerance_px = 2.0;
  // kRowOverlap: the least shared rows as a fraction of the shorter segment's rows, in (0, 1].
  double min_row_overlap = 0.3;
  DisparityWindow disparity;
  ConflictRule conflict = ConflictRule::kRegret;  // kPaper only
  SupportPlane support;                           // off: the paper has no such stage
  // kAssignment and kOrdered: leaving a segment unmatched costs no_match_gate / 2, so a pair is
  // matched only where its total penalty is below the gate (the assignment's dummy cost; the
  // dynamic programme's skip cost per segment). Total penalties lie in [0, sum(alpha)], so the
  // default, sum of the paper's alpha, refuses no candidate outright and leaves the matchers to
  // maximise sum (gate - P); on the renderer's truth segments lower gates lose more true pairs
  // (whose ends differ by occlusion, so P_2 and P_3 are large) than they save false ones.
  // Finite, > 0. The paper's matcher has no gate.
  double no_match_gate = 1.0;
  // kOrdered: the least height of an epipolar band, rows. Bands start where a candidate's shared
  // rows begin or end, but at most one every ordered_row_step rows (plus the first shared row of
  // a candidate that would hold none), so the programme runs on about height / step rows of each
  // component; 1 solves every elementary band exactly. >= 1.
  int ordered_row_step = 8;

  // An Error naming the first bad option and its value.
  Expected<void> Validate() const;
};

// One matched (or candidate) pair: positions in the left and right input spans and its total
// penalty P(s, t).
struct SegmentPair {
  int left = 0;
  int right = 0;
  double penalty = 0.0;
};

// How much work the constraints saved, for reports.
struct MatchCounts {
  std::int64_t pairs = 0;       // S x T, the pairs the paper compares
  int on_support = 0;           // pairs taken by the support-plane stage
  std::int64_t examined = 0;    // pairs the candidate index tested against the constraints
  std::int64_t candidates = 0;  // pairs that met both constraints and got penalties
  std::int64_t pruned() const { return pairs - candidates; }
  int components = 0;  // kAssignment: connected components solved; kOrdered: epipolar bands
};

struct MatchResult {
  std::vector<SegmentPair> pairs;  // at most one-to-one, sorted by left index
  MatchCounts counts;
  std::string empty_reason;  // why `pairs` is empty ("no left segments", ...); else empty
};

// The candidates of one left/right segment set: every pair meeting the epipolar and disparity
// constraints with its total penalty. Sorted by left index, then right index.
struct CandidateSet {
  std::vector<SegmentPair> pairs;
  MatchCounts counts;  // components stays 0
};

// Candidates and their penalties. An Error for bad options (Validate) or a bad segment (no rows,
// a non-finite x), naming it ("right[4]: x[2] is not finite"). Empty sets give no candidates.
Expected<CandidateSet> FindCandidates(std::span<const StripeSegment> left,
                                      std::span<const StripeSegment> right,
                                      const MatchOptions& options);

// The one entry point: candidates, then the chosen matcher. Errors as FindCandidates; no
// candidate at all is not an error but an empty result whose empty_reason says why.
Expected<MatchResult> MatchSegments(std::span<const StripeSegment> left,
                                    std::span<const StripeSegment> right,
                                    const MatchOptions& options, Matcher matcher);

// The paper's adjustment to at most one-to-one, on any candidate list (left, right, penalty with
// penalty finite; non-negative indices; each pair once). Initial set: for each left segment its
// candidate of least penalty. A conflict (several left segments on one right segment t) is
// settled by `rule`. kRegret, the way the paper settles its 2 x 2 example: of the two
// resolutions [s1 keeps t, s2 takes its next best] and [s2 keeps t, s1 takes its next best] the
// one of lower total penalty wins, i.e. the left segment that would lose more by moving (the
// larger regret, P(next best) - P(t)) keeps t; with several contenders the largest regret keeps
// it; a segment with no next best has an infinite regret. kLowerPenalty: the lower P(s, t) keeps
// t. Ties: lower penalty, then lower left index. The loser moves to its next best, where it wins
// only if it beats that segment's holder by the same rule ("not worse for someone else"); this
// repeats until no conflict remains (each step moves a loser down its list, so it ends within as
// many steps as there are candidates). Result sorted by left index.
std::vector<SegmentPair> AdjustToOneToOne(std::span<const SegmentPair> candidates,
                                          ConflictRule rule = ConflictRule::kRegret);

// The at most one-to-one subset of `candidates` of least total cost, where an unmatched segment
// costs no_match_gate / 2 (so only pairs with penalty < no_match_gate are ever matched). Solved
// exactly (shortest augmenting paths, Jonker-Volgenant style potentials) on each connected
// component of the candidate graph separately. Result sorted by left index.
std::vector<SegmentPair> OptimalAssignment(std::span<const SegmentPair> candidates,
                                           double no_match_gate);

// Disparity bounds from the two 3x4 matrices. They need a parallel (or rectified) pair: the same
// left 3x3 block up to scale and centres apart along the camera x axis only, the right camera
// at larger x. For any other rig rows are not epipolar lines and the disparity of a depth is not
// one number, so these return an Error saying so: rectify the images (and the matrices) first.
// Also an Error for a swapped pair (the right camera to the left) or non-finite input.

// d = f B / Z_min: the disparity of the nearest working depth (metres along the optical axis,
// > 0), px. f B is read off the matrices: with P scaled so that its third row's left block is a
// unit vector, f B = P_left(0, 3) - P_right(0, 3).
Expected<double> MaxDisparityPx(const Matrix34d& P_left, const Matrix34d& P_right,
                                double nearest_depth_m);

// The disparity of the world plane Z = plane_z (metres) seen at left pixel (x, y), as the affine
// function f B / depth(x, y). Where the left ray does not meet the plane in front of the camera
// the function is <= 0. An Error also when the left camera centre lies in the plane.
Expected<DisparityBound> PlaneDisparity(const Matrix34d& P_left, const Matrix34d& P_right,
                                        double plane_z_m);

// The window of a table-top working volume: every visible point lies between the table
// (Z = table_z_m) and max_height_m above it, so its disparity lies between those two planes'
// (each widened by margin_px for the segments' sub-pixel error). Needs the left camera above
// the volume; max_height_m > 0 and margin_px >= 0, finite.
Expected<DisparityWindow> WorkingVolumeDisparity(const Matrix34d& P_left, const Matrix34d& P_right,
                                                 double table_z_m, double max_height_m,
                                                 double margin_px);

}  // namespace stereo
