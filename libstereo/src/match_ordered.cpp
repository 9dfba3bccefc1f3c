// The ordering-constrained matcher: dynamic programming along epipolar bands.
//
// On one row (an epipolar line) the stripes of a continuous surface appear in the same
// left-to-right order in both images, so the pairs matched on that row should form a chain
// increasing in both images' x. Rows are grouped into bands: the rows are cut wherever a
// candidate's shared rows begin or end, so within a band the set of candidates whose segments
// both cover it, and their order, does not change, and one programme serves every row of it.
// With skip cost g / 2 per unmatched segment the programme minimises
//   sum_{matched} P + (g / 2) (unmatched left + unmatched right),
// which is the chain of greatest total gain g - P over the band's candidates with P < g: a
// longest weighted chain in two dimensions, found in O(K log K) for K candidates by sweeping
// the left ranks and keeping, in a Fenwick tree over the right ranks, the best chain that ends at
// or before each right rank. Every pair of a band's best chain earns the band's rows as votes;
// pairs are then taken by most votes (then least penalty) into an at most one-to-one set.
#include <algorithm>
#include <numeric>

#include "match_internal.hpp"

namespace stereo::match_internal {
namespace {

// Best chain value ending at right rank <= r, and the candidate that ends it.
class PrefixBest {
 public:
  void Reset(int size) { tree_.assign(size + 1, {0.0, -1}); }
  void Update(int rank, double value, int item) {  // rank >= 1
    for (int r = rank; r < static_cast<int>(tree_.size()); r += r & -r) {
      if (value > tree_[r].first) tree_[r] = {value, item};
    }
  }
  std::pair<double, int> Query(int rank) const {  // best over ranks 1..rank
    std::pair<double, int> best{0.0, -1};
    for (int r = rank; r > 0; r -= r & -r) {
      if (tree_[r].first > best.first) best = tree_[r];
    }
    return best;
  }

 private:
  std::vector<std::pair<double, int>> tree_;
};

// Ranks 1..n of the distinct segments among `ids` by x on row y (ties: lower index).
int RankSegments(std::span<const SegmentSummary> segments, std::vector<int>& ids, int y,
                 std::vector<int>& rank_of) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  std::sort(ids.begin(), ids.end(), [&](int a, int b) {
    const float xa = segments[a].XAt(y), xb = segments[b].XAt(y);
    return xa < xb || (xa == xb && a < b);
  });
  for (std::size_t k = 0; k < ids.size(); ++k) rank_of[ids[k]] = static_cast<int>(k) + 1;
  return static_cast<int>(ids.size());
}

}  // namespace

std::vector<SegmentPair> OrderedMatch(std::span<const SegmentSummary> left,
                                      std::span<const SegmentSummary> right,
                                      std::span<const SegmentPair> candidates, double no_match_gate,
                                      int* bands) {
  // Candidates worth matching that share rows, with their shared rows [lo, hi].
  struct Live {
    int candidate;
    int lo;
    int hi;
  };
  std::vector<Live> live;
  std::vector<int> cuts;
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    const SegmentPair& c = candidates[k];
    if (!(c.penalty < no_match_gate)) continue;
    const int lo = std::max(left[c.left].y_first, right[c.right].y_first);
    const int hi = std::min(left[c.left].y_last, right[c.right].y_last);
    if (lo > hi) continue;
    live.push_back({k, lo, hi});
    cuts.push_back(lo);
    cuts.push_back(hi + 1);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  const int band_count = cuts.empty() ? 0 : static_cast<int>(cuts.size()) - 1;
  if (bands) *bands = band_count;

  // Members of each band (band b covers rows cuts[b] .. cuts[b + 1] - 1), as one array.
  auto band_of = [&](int y) {
    return static_cast<int>(std::lower_bound(cuts.begin(), cuts.end(), y) - cuts.begin());
  };
  std::vector<int> offset(band_count + 1, 0);
  for (const Live& l : live) {
    for (int b = band_of(l.lo), last = band_of(l.hi + 1); b < last; ++b) ++offset[b + 1];
  }
  std::partial_sum(offset.begin(), offset.end(), offset.begin());
  std::vector<int> members(offset[band_count]);
  std::vector<int> fill(offset.begin(), offset.end() - 1);
  for (int i = 0; i < static_cast<int>(live.size()); ++i) {
    for (int b = band_of(live[i].lo), last = band_of(live[i].hi + 1); b < last; ++b) {
      members[fill[b]++] = live[i].candidate;
    }
  }

  std::vector<double> votes(candidates.size(), 0.0);
  std::vector<int> rank_left(left.size()), rank_right(right.size());
  std::vector<int> left_ids, right_ids, order, previous(candidates.size(), -1);
  PrefixBest best;
  for (int b = 0; b < band_count; ++b) {
    const std::span<const int> band(members.data() + offset[b], offset[b + 1] - offset[b]);
    if (band.empty()) continue;
    const int y = cuts[b];
    left_ids.clear();
    right_ids.clear();
    for (const int k : band) {
      left_ids.push_back(candidates[k].left);
      right_ids.push_back(candidates[k].right);
    }
    RankSegments(left, left_ids, y, rank_left);
    const int right_count = RankSegments(right, right_ids, y, rank_right);
    // Sweep by left rank; within one left rank by decreasing right rank, so that no chain holds
    // two pairs of one left segment.
    order.assign(band.begin(), band.end());
    std::sort(order.begin(), order.end(), [&](int a, int c) {
      const int la = rank_left[candidates[a].left], lc = rank_left[candidates[c].left];
      if (la != lc) return la < lc;
      return rank_right[candidates[a].right] > rank_right[candidates[c].right];
    });
    best.Reset(right_count);
    for (const int k : order) {
      const int r = rank_right[candidates[k].right];
      const auto [before, link] = best.Query(r - 1);
      previous[k] = link;
      best.Update(r, before + (no_match_gate - candidates[k].penalty), k);
    }
    const double rows = cuts[b + 1] - cuts[b];
    for (int k = best.Query(right_count).second; k >= 0; k = previous[k]) votes[k] += rows;
  }

  std::vector<int> voted;
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    if (votes[k] > 0.0) voted.push_back(k);
  }
  std::sort(voted.begin(), voted.end(), [&](int a, int c) {
    if (votes[a] != votes[c]) return votes[a] > votes[c];
    if (candidates[a].penalty != candidates[c].penalty) {
      return candidates[a].penalty < candidates[c].penalty;
    }
    return a < c;
  });
  std::vector<char> left_taken(left.size(), 0), right_taken(right.size(), 0);
  std::vector<SegmentPair> pairs;
  for (const int k : voted) {
    const SegmentPair& c = candidates[k];
    if (left_taken[c.left] || right_taken[c.right]) continue;
    left_taken[c.left] = right_taken[c.right] = 1;
    pairs.push_back(c);
  }
  return SortedByLeft(std::move(pairs));
}

}  // namespace stereo::match_internal
