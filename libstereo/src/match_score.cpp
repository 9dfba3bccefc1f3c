#include "stereo/match_score.hpp"

#include <cmath>
#include <map>
#include <set>
#include <unordered_map>

namespace stereo {

PairScore& PairScore::operator+=(const PairScore& other) {
  predicted += other.predicted;
  correct += other.correct;
  truth_pairs += other.truth_pairs;
  found += other.found;
  return *this;
}

std::vector<int> FollowedTruth(std::span<const StripeSegment> extracted,
                               std::span<const TruthSegment> truth,
                               const MatchScoreOptions& options) {
  // Truth crossings by row: (x, id).
  std::map<int, std::vector<std::pair<double, int>>> rows;
  for (const TruthSegment& t : truth) {
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      rows[t.y_first + static_cast<int>(i)].push_back({t.x[i], t.id});
    }
  }
  std::vector<int> follows;
  follows.reserve(extracted.size());
  for (const StripeSegment& s : extracted) {
    std::unordered_map<int, int> votes;
    for (int i = 0; i < s.length(); ++i) {
      const auto it = rows.find(s.y_first + i);
      if (it == rows.end()) continue;
      double best = options.tolerance_px;
      int id = -1;
      for (const auto& [x, truth_id] : it->second) {
        const double distance = std::abs(x - s.x[i]);
        if (distance <= best) best = distance, id = truth_id;
      }
      if (id >= 0) ++votes[id];
    }
    int chosen = -1, most = 0;
    for (const auto& [id, count] : votes) {
      if (count > most || (count == most && id < chosen)) most = count, chosen = id;
    }
    follows.push_back(chosen);
  }
  return follows;
}

PairScore ScorePairs(std::span<const PredictedPair> predicted, std::span<const int> left_follows,
                     std::span<const int> right_follows, const SceneTruth& truth,
                     const MatchScoreOptions& options) {
  std::set<std::pair<int, int>> true_pairs;
  for (const TruthPair& p : truth.pairs) true_pairs.insert({p.left, p.right});
  std::map<int, int> length;
  for (const auto* side : {&truth.segments_left, &truth.segments_right}) {
    for (const TruthSegment& t : *side) length[t.id] = static_cast<int>(t.x.size());
  }
  const std::set<int> left_seen(left_follows.begin(), left_follows.end());
  const std::set<int> right_seen(right_follows.begin(), right_follows.end());

  PairScore score;
  std::set<std::pair<int, int>> found;
  for (const PredictedPair& p : predicted) {
    ++score.predicted;
    const std::pair<int, int> key{left_follows[p.left], right_follows[p.right]};
    if (true_pairs.count(key) != 0) {
      ++score.correct;
      found.insert(key);
    }
  }
  for (const auto& [l, r] : true_pairs) {
    if (length[l] < options.min_rows || length[r] < options.min_rows) continue;
    if (left_seen.count(l) == 0 || right_seen.count(r) == 0) continue;
    ++score.truth_pairs;
    score.found += found.count({l, r}) != 0 ? 1 : 0;
  }
  return score;
}

}  // namespace stereo
