// The paper's matcher after the candidates: the initial set (each left segment's candidate of
// least total penalty) and the adjustment of conflicts to at most one-to-one.
//
// The adjustment generalises the paper's 2 x 2 example. Left segments s1, s2 both want t; their
// next bests are t1', t2'. The paper rejects the resolution holding the highest penalty, which in
// its example is the resolution of higher total: [s1 -> t, s2 -> t2'] wins over
// [s2 -> t, s1 -> t1'] when P(s1, t) + P(s2, t2') < P(s2, t) + P(s1, t1'), i.e. when the regret
// of s1, P(s1, t1') - P(s1, t), exceeds that of s2. Settling every conflict by the larger regret
// and letting each loser try its next best against that segment's holder is deferred acceptance
// (Gale-Shapley): every right segment ranks its suitors by regret, every left segment its
// candidates by penalty, each rejection moves one left segment down its list, so it ends after
// at most as many proposals as there are candidates, with no conflict left. ConflictRule::
// kLowerPenalty ranks the suitors by penalty instead.
#include <algorithm>
#include <cmath>
#include <limits>

#include "match_internal.hpp"

namespace stereo {

std::vector<SegmentPair> AdjustToOneToOne(std::span<const SegmentPair> candidates,
                                          ConflictRule rule) {
  HMI_CHECK(rule == ConflictRule::kRegret || rule == ConflictRule::kLowerPenalty);
  if (candidates.empty()) return {};
  int S = 0, T = 0;
  for (const SegmentPair& c : candidates) {
    HMI_CHECK(c.left >= 0 && c.right >= 0 && std::isfinite(c.penalty));
    S = std::max(S, c.left + 1);
    T = std::max(T, c.right + 1);
  }

  // Each left segment's candidates by increasing penalty (ties: lower right index), as one array.
  // Candidates usually come grouped by left segment (FindCandidates' order), each group a few
  // entries: then an insertion sort within each group; otherwise a full sort.
  std::vector<SegmentPair> list(candidates.begin(), candidates.end());
  auto before = [](const SegmentPair& x, const SegmentPair& y) {
    if (x.left != y.left) return x.left < y.left;
    if (x.penalty != y.penalty) return x.penalty < y.penalty;
    return x.right < y.right;
  };
  const bool grouped = std::is_sorted(list.begin(), list.end(),
                                      [](const auto& x, const auto& y) { return x.left < y.left; });
  if (grouped) {
    for (std::size_t i = 1; i < list.size(); ++i) {
      const SegmentPair item = list[i];
      std::size_t k = i;
      for (; k > 0 && before(item, list[k - 1]); --k) list[k] = list[k - 1];
      list[k] = item;
    }
  } else {
    std::sort(list.begin(), list.end(), before);
  }
  std::vector<int> end(S, 0);   // one past each left segment's last entry in `list`
  std::vector<int> next(S, 0);  // each left segment's current proposal in `list`
  for (int k = static_cast<int>(list.size()) - 1; k >= 0; --k) next[list[k].left] = k;
  for (int k = 0; k < static_cast<int>(list.size()); ++k) end[list[k].left] = k + 1;

  // Regret of entry k: what its left segment loses by moving on to its next best.
  constexpr double kNoNextBest = std::numeric_limits<double>::infinity();
  std::vector<double> regret(list.size());
  for (std::size_t k = 0; k < list.size(); ++k) {
    const bool last = static_cast<int>(k) + 1 == end[list[k].left];
    regret[k] = last ? kNoNextBest : list[k + 1].penalty - list[k].penalty;
  }
  // Entry a keeps the right segment against entry b.
  const bool by_regret = rule == ConflictRule::kRegret;
  auto beats = [&](int a, int b) {
    if (by_regret && regret[a] != regret[b]) return regret[a] > regret[b];
    if (list[a].penalty != list[b].penalty) return list[a].penalty < list[b].penalty;
    return list[a].left < list[b].left;
  };

  std::vector<int> holder(T, -1);  // entry holding each right segment
  std::vector<int> free;           // left segments to place, smallest index on top
  for (int s = S - 1; s >= 0; --s) {
    if (end[s] > 0) free.push_back(s);
  }
  while (!free.empty()) {
    const int s = free.back();
    free.pop_back();
    if (next[s] >= end[s]) continue;  // no candidate left: unmatched
    const int k = next[s];
    const int t = list[k].right;
    if (holder[t] < 0) {
      holder[t] = k;
    } else if (beats(k, holder[t])) {
      const int loser = list[holder[t]].left;
      holder[t] = k;
      ++next[loser];
      free.push_back(loser);
    } else {
      ++next[s];
      free.push_back(s);
    }
  }

  // The held entries in `list` order: by left segment (each holds at most one), as promised.
  std::vector<char> held(list.size(), 0);
  for (int t = 0; t < T; ++t) {
    if (holder[t] >= 0) held[holder[t]] = 1;
  }
  std::vector<SegmentPair> pairs;
  for (std::size_t k = 0; k < list.size(); ++k) {
    if (held[k]) pairs.push_back(list[k]);
  }
  return pairs;
}

}  // namespace stereo
