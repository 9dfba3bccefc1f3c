// Private parts of the segment matcher (stereo/match.hpp) shared by its source files: the
// per-segment summary every stage reads, and the stages that need more than a candidate list.
#pragma once

#include <span>
#include <vector>

#include "stereo/expected.hpp"
#include "stereo/match.hpp"
#include "stereo/stripe_segment.hpp"

namespace stereo::match_internal {

// What the constraints and penalties read of one segment, computed once.
struct SegmentSummary {
  const float* x = nullptr;  // x of rows y_first .. y_last (the segment's own storage)
  int y_first = 0;
  int y_last = 0;
  int rows = 0;
  float x_min = 0.0f;  // least and greatest x over the rows (0 when summarised without bounds)
  float x_max = 0.0f;
  float x_first = 0.0f;     // x(y_first) and x(y_last), kept here so that the end-point rule
  float x_last = 0.0f;      // reads no segment's own storage
  double x_position = 0.0;  // (x(y_first) + x(y_last)) / 2, the midpoint of the end points
  double y_position = 0.0;  // (y_first + y_last) / 2
  float XAt(int y) const { return x[y - y_first]; }
};

// Summaries of one image's segments; an Error names the first segment with no rows or a
// non-finite x ("left[3]: ..."). `side` is "left" or "right". x_min and x_max are only found
// with `bounds` (the row-overlap rule's index needs them; the end-point rule does not).
Expected<std::vector<SegmentSummary>> Summarise(std::span<const StripeSegment> segments,
                                                const char* side, bool bounds);

// The candidates of two summarised sets (options already validated).
CandidateSet Candidates(std::span<const SegmentSummary> left, std::span<const SegmentSummary> right,
                        const MatchOptions& options);

// The ordering-constrained matcher: within each connected component of the candidate graph and
// each epipolar band (a run of rows over which the set of the component's candidates whose
// segments both cover it does not change), the chain of candidates in left-to-right order in
// both images of greatest total gain no_match_gate - P; each pair earns the band's rows as
// votes, and the pairs are taken greedily by votes (then penalty) into an at most one-to-one
// set. Bands start at most once every `row_step` rows (MatchOptions::ordered_row_step). `bands`
// receives the number of bands over all components.
std::vector<SegmentPair> OrderedMatch(std::span<const SegmentSummary> left,
                                      std::span<const SegmentSummary> right,
                                      std::span<const SegmentPair> candidates, double no_match_gate,
                                      int row_step, Uniqueness uniqueness, int* bands);

// OptimalAssignment, also giving the number of connected components it solved.
std::vector<SegmentPair> AssignByComponents(std::span<const SegmentPair> candidates,
                                            double no_match_gate, int* components);

// Uniqueness::kRow: the row ranges each left and each right segment has given to pairs so far.
// Rows lo..hi of a segment are free when no earlier range overlaps them by more than
// kRowsSharedAtJoin rows or a quarter of lo..hi: two pieces of one broken stripe may share the
// rows where they meet (linking leaves the gap row to both, and where a stripe breaks at an
// object's foot in one image and not in the other, the two pieces overlap by a few rows: 6 keeps
// those pairs; with 2, pair recall on the held-out scenes was 0.973 against 0.984, and a stripe
// missing on an object split it). The ranges of all segments live in one list, each segment's
// linked from its latest, so that taking pairs allocates nothing per segment.
inline constexpr int kRowsSharedAtJoin = 6;
class RowLedger {
 public:
  RowLedger(std::size_t left_segments, std::size_t right_segments);
  // Gives rows lo..hi of both segments to their pair if they are free in both; returns whether
  // it did.
  bool Take(int left, int right, int lo, int hi);

 private:
  struct Range {
    int lo;
    int hi;
    int next;  // the segment's previous range, -1 at its first
  };
  bool Free(int head, int lo, int hi) const;

  std::vector<int> left_head_, right_head_;  // each segment's latest range, -1 for none
  std::vector<Range> ranges_;
};

// The support-plane stage (MatchOptions::support): the candidates that follow the plane, taken
// by most rows on it with at most one partner per segment on each row.
std::vector<SegmentPair> SupportPlanePairs(std::span<const SegmentSummary> left,
                                           std::span<const SegmentSummary> right,
                                           std::span<const SegmentPair> candidates,
                                           const SupportPlane& support);

// `pairs` sorted by left index, then right index.
std::vector<SegmentPair> SortedByLeft(std::vector<SegmentPair> pairs);

}  // namespace stereo::match_internal
