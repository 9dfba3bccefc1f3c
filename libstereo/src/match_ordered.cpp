// The ordering-constrained matcher: dynamic programming along epipolar bands.
//
// On one row (an epipolar line) the stripes of a continuous surface appear in the same
// left-to-right order in both images, so the pairs matched on that row should form a chain
// increasing in both images' x. The order is kept among the pairs that compete, i.e. within one
// connected component of the candidate graph: pairs of different components share no segment,
// so ordering them against each other could only drop pairs (wrongly where a thin object stands
// in front of the table, which breaks the order). Each component's rows are cut into bands where
// one of its candidates' shared rows begin or end, so that the set of candidates whose two
// segments both cover a band, and their order, hardly changes within it, and one programme, on
// the band's first row, serves every row of the band. Cuts closer than ordered_row_step rows to
// the previous one are skipped (1 keeps every cut: the set is then exactly constant), except
// that every candidate gets the first of its shared rows as a cut when no kept cut falls among
// them. With skip cost g / 2 per unmatched segment the programme minimises
//   sum_{matched} P + (g / 2) (unmatched left + unmatched right),
// which is the chain of greatest total gain g - P over the band's candidates with P < g: a
// longest weighted chain in two dimensions, found in O(K log K) for K candidates by sweeping
// the left ranks and keeping, in a Fenwick tree over the right ranks, the best chain that ends at
// or before each right rank. Every pair of a band's best chain earns the band's rows as votes;
// pairs are then taken by most votes (then least penalty) into an at most one-to-one set.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

#include "match_internal.hpp"

namespace stereo::match_internal {
namespace {

// Best chain value ending at right rank <= r, and the candidate that ends it.
class PrefixBest {
 public:
  void Reset(int size) { tree_.assign(size + 1, {0.0, -1}); }
  void Update(int rank, double value, int item) {  // rank >= 1
    std::pair<double, int>* const tree = tree_.data();
    const int size = static_cast<int>(tree_.size());
    for (int r = rank; r < size; r += r & -r) {
      if (value > tree[r].first) tree[r] = {value, item};
    }
  }
  std::pair<double, int> Query(int rank) const {  // best over ranks 1..rank
    const std::pair<double, int>* const tree = tree_.data();
    std::pair<double, int> best{0.0, -1};
    for (int r = rank; r > 0; r -= r & -r) {
      if (tree[r].first > best.first) best = tree[r];
    }
    return best;
  }

 private:
  std::vector<std::pair<double, int>> tree_;
};

// A candidate worth matching and the rows its two segments share.
struct Live {
  int candidate;
  int lo;
  int hi;
};

int Find(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

// The programme over one component's candidates, band by band; adds votes, returns the bands.
class BandVoter {
 public:
  BandVoter(std::span<const SegmentSummary> left, std::span<const SegmentSummary> right,
            std::span<const SegmentPair> candidates, double no_match_gate)
      : left_(left),
        right_(right),
        candidates_(candidates),
        gate_(no_match_gate),
        votes_(candidates.size(), 0.0),
        previous_(candidates.size(), -1),
        rank_left_(left.size()),
        rank_right_(right.size()),
        seen_left_(left.size(), 0),
        seen_right_(right.size(), 0) {}

  // Bands start at the cuts (where a candidate's shared rows begin or end) that lie at least
  // `step` rows after the previous kept cut, plus the first shared row of any candidate that
  // would otherwise hold no band start; each band runs to the next start.
  int Vote(std::span<const Live> component, int step) {
    cuts_.clear();
    for (const Live& l : component) {
      cuts_.push_back(l.lo);
      cuts_.push_back(l.hi + 1);
    }
    SortUnique(cuts_);
    starts_.clear();
    for (std::size_t k = 0; k + 1 < cuts_.size(); ++k) {
      if (starts_.empty() || cuts_[k] >= starts_.back() + step) starts_.push_back(cuts_[k]);
    }
    if (step > 1) {
      const std::size_t kept = starts_.size();
      for (const Live& l : component) {
        const auto next = std::lower_bound(starts_.begin(), starts_.begin() + kept, l.lo);
        if (next == starts_.begin() + kept || *next > l.hi) starts_.push_back(l.lo);
      }
      SortUnique(starts_);
    }
    starts_.push_back(cuts_.back());  // the end of the last band
    // Sweep the band starts with the candidates sorted by first shared row: `active_` holds
    // those whose shared rows contain the current start.
    SortByLo(component);
    active_.clear();
    std::size_t next = 0;
    const int bands = static_cast<int>(starts_.size()) - 1;
    for (int b = 0; b < bands; ++b) {
      const int y = starts_[b];
      while (next < by_lo_.size() && by_lo_[next].lo <= y) active_.push_back(by_lo_[next++]);
      active_.erase(
          std::remove_if(active_.begin(), active_.end(), [y](const Live& l) { return l.hi < y; }),
          active_.end());
      if (!active_.empty()) VoteInBand(y, starts_[b + 1] - y);
    }
    return bands;
  }

  const std::vector<double>& votes() const { return votes_; }

 private:
  // Ranks 1..n, by x on row y (ties: lower index), of the distinct segments in `ids`, which
  // holds each segment once. An insertion sort of (x, id) keys: a band holds a few segments, and
  // the keys spare the comparisons a load from each segment's rows.
  int Rank(std::span<const SegmentSummary> segments, std::vector<int>& ids, int y,
           std::vector<int>& rank_of) {
    // (x, id) before (x', id') as std::pair orders them, for the finite x the matcher admits.
    auto before = [](const std::pair<float, int>& a, const std::pair<float, int>& b) {
      return a.first < b.first || (a.first == b.first && a.second < b.second);
    };
    const std::size_t n = ids.size();
    keys_.resize(n);
    std::pair<float, int>* const keys = keys_.data();
    for (std::size_t i = 0; i < n; ++i) {
      const int id = ids[i];
      const std::pair<float, int> key{segments[id].XAt(y), id};
      std::size_t k = i;
      for (; k > 0 && before(key, keys[k - 1]); --k) keys[k] = keys[k - 1];
      keys[k] = key;
    }
    for (std::size_t k = 0; k < n; ++k) {
      ids[k] = keys[k].second;
      rank_of[keys[k].second] = static_cast<int>(k) + 1;
    }
    return static_cast<int>(n);
  }

  // Rows are image rows: a component's span a few hundred. Sorting them through a bitmap or a
  // count per row costs no comparisons, whose outcomes a branch predictor cannot guess.
  static constexpr long kRowsByCounting = 1 << 14;

  // `values` sorted, repeats dropped.
  void SortUnique(std::vector<int>& values) {
    if (values.empty()) return;
    const auto [least, most] = std::minmax_element(values.begin(), values.end());
    const int lo = *least;
    const long span = static_cast<long>(*most) - lo + 1;
    if (span > kRowsByCounting) {
      std::sort(values.begin(), values.end());
      values.erase(std::unique(values.begin(), values.end()), values.end());
      return;
    }
    bits_.assign(static_cast<std::size_t>(span + 63) / 64, 0);
    for (const int v : values) bits_[(v - lo) >> 6] |= std::uint64_t{1} << ((v - lo) & 63);
    values.clear();
    for (std::size_t w = 0; w < bits_.size(); ++w) {
      for (std::uint64_t b = bits_[w]; b != 0; b &= b - 1) {
        values.push_back(lo + static_cast<int>(64 * w) + std::countr_zero(b));
      }
    }
  }

  // by_lo_: the component's candidates by first shared row, then candidate (the component
  // comes in candidate order, and the count sort keeps it).
  void SortByLo(std::span<const Live> component) {
    by_lo_.assign(component.begin(), component.end());
    if (component.empty()) return;
    int lo = component.front().lo, hi = lo;
    for (const Live& l : component) lo = std::min(lo, l.lo), hi = std::max(hi, l.lo);
    const long span = static_cast<long>(hi) - lo + 1;
    const bool in_order =
        std::is_sorted(component.begin(), component.end(),
                       [](const Live& a, const Live& b) { return a.candidate < b.candidate; });
    if (span > kRowsByCounting || !in_order) {
      std::sort(by_lo_.begin(), by_lo_.end(), [](const Live& a, const Live& b) {
        return a.lo < b.lo || (a.lo == b.lo && a.candidate < b.candidate);
      });
      return;
    }
    counts_.assign(static_cast<std::size_t>(span) + 1, 0);
    for (const Live& l : component) ++counts_[l.lo - lo + 1];
    for (std::size_t r = 1; r < counts_.size(); ++r) counts_[r] += counts_[r - 1];
    for (const Live& l : component) by_lo_[counts_[l.lo - lo]++] = l;
  }

  void VoteInBand(int y, int rows) {
    // The members' arrays as locals: the stores below are to ints, which the compiler would
    // otherwise have to assume may change stamp_ or the sizes it reads.
    const int stamp = ++stamp_;
    const SegmentPair* const candidates = candidates_.data();
    int* const seen_left = seen_left_.data();
    int* const seen_right = seen_right_.data();
    left_ids_.clear();
    right_ids_.clear();
    for (const Live& l : active_) {
      const SegmentPair& c = candidates[l.candidate];
      if (seen_left[c.left] != stamp) seen_left[c.left] = stamp, left_ids_.push_back(c.left);
      if (seen_right[c.right] != stamp) {
        seen_right[c.right] = stamp;
        right_ids_.push_back(c.right);
      }
    }
    const int left_count = Rank(left_, left_ids_, y, rank_left_);
    const int right_count = Rank(right_, right_ids_, y, rank_right_);
    const int* const rank_left = rank_left_.data();
    const int* const rank_right = rank_right_.data();
    // Sweep by left rank (a counting sort); within one left rank by decreasing right rank, so
    // that no chain holds two pairs of one left segment.
    bucket_.assign(left_count + 2, 0);
    int* const bucket = bucket_.data();
    for (const Live& l : active_) ++bucket[rank_left[candidates[l.candidate].left] + 1];
    for (int r = 1; r < left_count + 2; ++r) bucket[r] += bucket[r - 1];
    const std::size_t n = active_.size();
    band_.resize(n);
    int* const band = band_.data();
    for (const Live& l : active_)
      band[bucket[rank_left[candidates[l.candidate].left]]++] = l.candidate;
    auto right_rank = [&](int k) { return rank_right[candidates[k].right]; };
    for (std::size_t begin = 0; begin < n;) {
      std::size_t end = begin + 1;
      const int rank = rank_left[candidates[band[begin]].left];
      while (end < n && rank_left[candidates[band[end]].left] == rank) ++end;
      // Decreasing right rank (an insertion sort: a left segment has a few candidates).
      for (std::size_t i = begin + 1; i < end; ++i) {
        const int item = band[i], rank_of_item = right_rank(item);
        std::size_t k = i;
        for (; k > begin && right_rank(band[k - 1]) < rank_of_item; --k) band[k] = band[k - 1];
        band[k] = item;
      }
      begin = end;
    }
    best_.Reset(right_count);
    int* const previous = previous_.data();
    for (std::size_t i = 0; i < n; ++i) {
      const int k = band[i], r = right_rank(k);
      const auto [before, link] = best_.Query(r - 1);
      previous[k] = link;
      best_.Update(r, before + (gate_ - candidates[k].penalty), k);
    }
    double* const votes = votes_.data();
    for (int k = best_.Query(right_count).second; k >= 0; k = previous[k]) votes[k] += rows;
  }

  std::span<const SegmentSummary> left_, right_;
  std::span<const SegmentPair> candidates_;
  double gate_;
  std::vector<double> votes_;
  std::vector<int> previous_;
  std::vector<int> rank_left_, rank_right_;
  std::vector<int> seen_left_, seen_right_;  // stamp_ of the band that last listed each segment
  int stamp_ = 0;
  std::vector<int> cuts_, starts_, band_, left_ids_, right_ids_, bucket_;
  std::vector<Live> by_lo_, active_;
  std::vector<std::pair<float, int>> keys_;
  std::vector<std::uint64_t> bits_;
  std::vector<int> counts_;
  PrefixBest best_;
};

}  // namespace

std::vector<SegmentPair> OrderedMatch(std::span<const SegmentSummary> left,
                                      std::span<const SegmentSummary> right,
                                      std::span<const SegmentPair> candidates, double no_match_gate,
                                      int row_step, Uniqueness uniqueness, int* bands) {
  HMI_CHECK(row_step >= 1);
  const int S = static_cast<int>(left.size());
  std::vector<Live> live;
  std::vector<int> parent(left.size() + right.size());
  std::iota(parent.begin(), parent.end(), 0);
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    const SegmentPair& c = candidates[k];
    if (!(c.penalty < no_match_gate)) continue;
    const int lo = std::max(left[c.left].y_first, right[c.right].y_first);
    const int hi = std::min(left[c.left].y_last, right[c.right].y_last);
    if (lo > hi) continue;
    live.push_back({k, lo, hi});
    parent[Find(parent, c.left)] = Find(parent, S + c.right);
  }
  // The live candidates grouped by component.
  std::vector<int> root(live.size());
  for (std::size_t i = 0; i < live.size(); ++i) {
    root[i] = Find(parent, candidates[live[i].candidate].left);
  }
  // A stable counting sort by component root (roots are segment numbers below S + T).
  std::vector<int> start(parent.size() + 1, 0);
  for (const int r : root) ++start[r + 1];
  for (std::size_t r = 1; r < start.size(); ++r) start[r] += start[r - 1];
  std::vector<int> order(live.size());
  for (std::size_t i = 0; i < live.size(); ++i) order[start[root[i]]++] = static_cast<int>(i);
  std::vector<Live> grouped;
  grouped.reserve(live.size());
  for (const int i : order) grouped.push_back(live[i]);

  BandVoter voter(left, right, candidates, no_match_gate);
  int band_count = 0;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && root[order[end]] == root[order[begin]]) ++end;
    band_count +=
        voter.Vote(std::span<const Live>(grouped.data() + begin, grouped.data() + end), row_step);
    begin = end;
  }
  if (bands) *bands = band_count;

  const std::vector<double>& votes = voter.votes();
  std::vector<int> voted;
  for (int k = 0; k < static_cast<int>(candidates.size()); ++k) {
    if (votes[k] > 0.0) voted.push_back(k);
  }
  // Most votes first, then least penalty, then lower index. Votes are counts of rows: when
  // they are small whole numbers, a count sort by votes (stable, so indices stay increasing)
  // and an insertion sort by penalty within each vote count, which holds a few candidates.
  auto before = [&](int a, int c) {
    if (votes[a] != votes[c]) return votes[a] > votes[c];
    if (candidates[a].penalty != candidates[c].penalty) {
      return candidates[a].penalty < candidates[c].penalty;
    }
    return a < c;
  };
  constexpr double kMostVotesByCounting = 1 << 16;
  const bool countable = std::all_of(voted.begin(), voted.end(), [&](int k) {
    return votes[k] <= kMostVotesByCounting && votes[k] == std::floor(votes[k]);
  });
  if (countable && !voted.empty()) {
    int most = 0;
    for (const int k : voted) most = std::max(most, static_cast<int>(votes[k]));
    std::vector<int> first(static_cast<std::size_t>(most) + 2, 0);  // by most - votes
    for (const int k : voted) ++first[most - static_cast<int>(votes[k]) + 1];
    for (std::size_t v = 1; v < first.size(); ++v) first[v] += first[v - 1];
    std::vector<int> by_votes(voted.size());
    for (const int k : voted) by_votes[first[most - static_cast<int>(votes[k])]++] = k;
    for (std::size_t i = 1; i < by_votes.size(); ++i) {
      const int item = by_votes[i];
      std::size_t j = i;
      for (; j > 0 && before(item, by_votes[j - 1]); --j) by_votes[j] = by_votes[j - 1];
      by_votes[j] = item;
    }
    voted.swap(by_votes);
  } else {
    std::sort(voted.begin(), voted.end(), before);
  }
  std::vector<SegmentPair> pairs;
  if (uniqueness == Uniqueness::kSegment) {
    std::vector<char> left_taken(left.size(), 0), right_taken(right.size(), 0);
    for (const int k : voted) {
      const SegmentPair& c = candidates[k];
      if (left_taken[c.left] || right_taken[c.right]) continue;
      left_taken[c.left] = right_taken[c.right] = 1;
      pairs.push_back(c);
    }
  } else {
    // The rows each segment has given to a pair so far: a pair is taken only if its shared rows
    // are still free in both of its segments.
    RowLedger ledger(left.size(), right.size());
    for (const int k : voted) {
      const SegmentPair& c = candidates[k];
      const int lo = std::max(left[c.left].y_first, right[c.right].y_first);
      const int hi = std::min(left[c.left].y_last, right[c.right].y_last);
      if (ledger.Take(c.left, c.right, lo, hi)) pairs.push_back(c);
    }
  }
  return SortedByLeft(std::move(pairs));
}

}  // namespace stereo::match_internal
