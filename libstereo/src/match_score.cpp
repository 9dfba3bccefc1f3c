#include "stereo/match_score.hpp"

#include <algorithm>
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

namespace {

// Truth crossings by row, sorted by x: (x, id).
using RowIndex = std::map<int, std::vector<std::pair<double, int>>>;

RowIndex IndexRows(std::span<const TruthSegment> truth) {
  RowIndex rows;
  for (const TruthSegment& t : truth) {
    for (std::size_t i = 0; i < t.x.size(); ++i) {
      rows[t.y_first + static_cast<int>(i)].push_back({t.x[i], t.id});
    }
  }
  for (auto& [y, crossings] : rows) std::sort(crossings.begin(), crossings.end());
  return rows;
}

// The truth segment crossing row y nearest to x within the tolerance, or -1.
int TruthAt(const RowIndex& rows, int y, double x, double tolerance) {
  const auto it = rows.find(y);
  if (it == rows.end()) return -1;
  const auto& c = it->second;
  auto at = std::lower_bound(c.begin(), c.end(), std::pair<double, int>{x, -1});
  int id = -1;
  double best = tolerance;
  for (auto k = at; k != c.end() && k->first - x <= best; ++k) {
    if (k->first - x <= best) best = k->first - x, id = k->second;
  }
  for (auto k = at; k != c.begin();) {
    --k;
    if (x - k->first > best) break;
    if (x - k->first < best || id < 0) best = x - k->first, id = k->second;
  }
  return id;
}

// TruthAt for the extracted pixel (x, y), taken into the truth's image first.
int TruthAtPixel(const RowIndex& rows, const PixelMap& to_truth, int y, double x,
                 double tolerance) {
  if (!to_truth) return TruthAt(rows, y, x, tolerance);
  const Eigen::Vector2d p = to_truth(x, y);
  if (!p.allFinite()) return -1;
  return TruthAt(rows, static_cast<int>(std::lround(p.y())), p.x(), tolerance);
}

}  // namespace

std::vector<int> FollowedTruth(std::span<const StripeSegment> extracted,
                               std::span<const TruthSegment> truth,
                               const MatchScoreOptions& options, const PixelMap& to_truth) {
  const RowIndex rows = IndexRows(truth);
  std::vector<int> follows;
  follows.reserve(extracted.size());
  for (const StripeSegment& s : extracted) {
    std::unordered_map<int, int> votes;
    for (int i = 0; i < s.length(); ++i) {
      const int id = TruthAtPixel(rows, to_truth, s.y_first + i, s.x[i], options.tolerance_px);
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

namespace {

// For each truth id, the rows on which some extracted segment lies on it.
std::unordered_map<int, std::set<int>> RowsSeen(std::span<const StripeSegment> extracted,
                                                const RowIndex& rows, const PixelMap& to_truth,
                                                double tolerance) {
  std::unordered_map<int, std::set<int>> seen;
  for (const StripeSegment& s : extracted) {
    for (int i = 0; i < s.length(); ++i) {
      const int id = TruthAtPixel(rows, to_truth, s.y_first + i, s.x[i], tolerance);
      if (id >= 0) seen[id].insert(s.y_first + i);
    }
  }
  return seen;
}

}  // namespace

RowScore ScoreRows(std::span<const StripeSegment> left, std::span<const StripeSegment> right,
                   std::span<const PredictedPair> predicted, const SceneTruth& truth,
                   const MatchScoreOptions& options) {
  std::set<std::pair<int, int>> true_pairs;
  for (const TruthPair& p : truth.pairs) true_pairs.insert({p.left, p.right});
  const RowIndex left_rows = IndexRows(truth.segments_left);
  const RowIndex right_rows = IndexRows(truth.segments_right);

  RowScore score;
  std::map<std::pair<int, int>, std::set<int>> found;           // by any correct row
  std::map<std::pair<int, int>, std::set<int>> found_by_pairs;  // by rows of correct pairs
  std::vector<std::pair<std::pair<int, int>, int>> rows;        // this pair's correct rows
  for (const PredictedPair& p : predicted) {
    const StripeSegment& s = left[p.left];
    const StripeSegment& t = right[p.right];
    const int lo = std::max(s.y_first, t.y_first);
    const int hi = std::min(s.y_first + s.length(), t.y_first + t.length()) - 1;
    rows.clear();
    for (int y = lo; y <= hi; ++y) {
      const int l = TruthAtPixel(left_rows, options.left_to_truth, y, s.x[y - s.y_first],
                                 options.tolerance_px);
      const int r = TruthAtPixel(right_rows, options.right_to_truth, y, t.x[y - t.y_first],
                                 options.tolerance_px);
      if (l < 0 || r < 0 || true_pairs.count({l, r}) == 0) continue;
      rows.push_back({{l, r}, y});
      found[{l, r}].insert(y);
    }
    score.points.predicted += std::max(0, hi - lo + 1);
    score.points.correct += static_cast<long>(rows.size());
    ++score.pairs.predicted;
    if (hi < lo || 2 * static_cast<int>(rows.size()) <= hi - lo + 1) continue;
    ++score.pairs.correct;
    for (const auto& [key, y] : rows) found_by_pairs[key].insert(y);
  }
  const auto left_seen = RowsSeen(left, left_rows, options.left_to_truth, options.tolerance_px);
  const auto right_seen = RowsSeen(right, right_rows, options.right_to_truth, options.tolerance_px);
  for (const auto& pair : true_pairs) {
    const auto sl = left_seen.find(pair.first), sr = right_seen.find(pair.second);
    if (sl == left_seen.end() || sr == right_seen.end()) continue;
    const auto f = found.find(pair);
    const auto fp = found_by_pairs.find(pair);
    int findable = 0, by_pairs = 0;
    for (const int y : sl->second) {
      if (sr->second.count(y) == 0) continue;
      ++findable;
      score.points.found += f != found.end() && f->second.count(y) != 0 ? 1 : 0;
      by_pairs += fp != found_by_pairs.end() && fp->second.count(y) != 0 ? 1 : 0;
    }
    score.points.findable += findable;
    if (findable < options.min_rows) continue;
    ++score.pairs.truth_pairs;
    score.pairs.found += by_pairs >= std::min(options.min_rows, findable) ? 1 : 0;
  }
  return score;
}

PointScore& PointScore::operator+=(const PointScore& other) {
  predicted += other.predicted;
  correct += other.correct;
  findable += other.findable;
  found += other.found;
  return *this;
}

}  // namespace stereo
