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
  return LookUpTruth(extracted, truth, options, to_truth).followed;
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

ExtractedTruth LookUpTruth(std::span<const StripeSegment> extracted,
                           std::span<const TruthSegment> truth, const MatchScoreOptions& options,
                           const PixelMap& to_truth) {
  const RowIndex rows = IndexRows(truth);
  ExtractedTruth out;
  out.ids.resize(extracted.size());
  out.followed.reserve(extracted.size());
  for (std::size_t k = 0; k < extracted.size(); ++k) {
    const StripeSegment& s = extracted[k];
    std::vector<int>& ids = out.ids[k];
    ids.resize(s.length());
    std::unordered_map<int, int> votes;
    for (int i = 0; i < s.length(); ++i) {
      ids[i] = TruthAtPixel(rows, to_truth, s.y_first + i, s.x[i], options.tolerance_px);
      if (ids[i] < 0) continue;
      ++votes[ids[i]];
      out.seen_rows[ids[i]].push_back(s.y_first + i);
    }
    int chosen = -1, most = 0;
    for (const auto& [id, count] : votes) {
      if (count > most || (count == most && id < chosen)) most = count, chosen = id;
    }
    out.followed.push_back(chosen);
  }
  for (auto& [id, seen] : out.seen_rows) {
    std::sort(seen.begin(), seen.end());
    seen.erase(std::unique(seen.begin(), seen.end()), seen.end());
  }
  return out;
}

RowScore ScoreRows(std::span<const StripeSegment> left, std::span<const StripeSegment> right,
                   std::span<const PredictedPair> predicted, const SceneTruth& truth,
                   const MatchScoreOptions& options) {
  const RowScorer scorer(LookUpTruth(left, truth.segments_left, options, options.left_to_truth),
                         LookUpTruth(right, truth.segments_right, options, options.right_to_truth),
                         truth, options);
  return scorer.Score(left, right, predicted);
}

namespace {

std::int64_t PairKey(int l, int r) {
  return (static_cast<std::int64_t>(l) << 32) | static_cast<std::uint32_t>(r);
}

}  // namespace

RowScorer::RowScorer(ExtractedTruth left, ExtractedTruth right, const SceneTruth& truth,
                     const MatchScoreOptions& options)
    : left_(std::move(left)), right_(std::move(right)), min_rows_(options.min_rows) {
  for (const TruthPair& p : truth.pairs) true_pairs_.push_back(PairKey(p.left, p.right));
  std::sort(true_pairs_.begin(), true_pairs_.end());
  true_pairs_.erase(std::unique(true_pairs_.begin(), true_pairs_.end()), true_pairs_.end());
  // Rows on which both sides of each true pair were extracted: a merge of two sorted lists.
  findable_.assign(true_pairs_.size(), 0);
  for (std::size_t k = 0; k < true_pairs_.size(); ++k) {
    const int l = static_cast<int>(true_pairs_[k] >> 32);
    const int r = static_cast<int>(static_cast<std::uint32_t>(true_pairs_[k] & 0xffffffff));
    const auto sl = left_.seen_rows.find(l), sr = right_.seen_rows.find(r);
    if (sl == left_.seen_rows.end() || sr == right_.seen_rows.end()) continue;
    auto a = sl->second.begin(), b = sr->second.begin();
    while (a != sl->second.end() && b != sr->second.end()) {
      if (*a < *b) {
        ++a;
      } else if (*b < *a) {
        ++b;
      } else {
        ++findable_[k];
        rows_ = std::max(rows_, *a + 1);
        ++a, ++b;
      }
    }
  }
}

RowScore RowScorer::Score(std::span<const StripeSegment> left, std::span<const StripeSegment> right,
                          std::span<const PredictedPair> predicted) const {
  RowScore score;
  // Rows recovered per true pair: one bit per (pair, row) for any correct row and for rows of
  // correct pairs, so that a row two pairs cover counts once.
  const std::size_t pairs = true_pairs_.size();
  const std::size_t stride = static_cast<std::size_t>(rows_);
  std::vector<char> any(pairs * stride, 0), by_pairs(pairs * stride, 0);
  std::vector<int> found_by_pairs(pairs, 0);
  std::vector<std::pair<int, int>> rows;  // (true pair index, row) of this pair's correct rows
  for (const PredictedPair& p : predicted) {
    const StripeSegment& s = left[p.left];
    const StripeSegment& t = right[p.right];
    const std::vector<int>& ls = left_.ids[p.left];
    const std::vector<int>& rs = right_.ids[p.right];
    const int lo = std::max(s.y_first, t.y_first);
    const int hi = std::min(s.y_first + s.length(), t.y_first + t.length()) - 1;
    rows.clear();
    for (int y = lo; y <= hi; ++y) {
      const int l = ls[y - s.y_first], r = rs[y - t.y_first];
      if (l < 0 || r < 0) continue;
      const auto it = std::lower_bound(true_pairs_.begin(), true_pairs_.end(), PairKey(l, r));
      if (it == true_pairs_.end() || *it != PairKey(l, r)) continue;
      rows.push_back({static_cast<int>(it - true_pairs_.begin()), y});
    }
    for (const auto& [k, y] : rows) {
      // A correct row lies on rows both sides were extracted on, so within rows_.
      char& bit = any[k * stride + y];
      score.points.found += bit == 0 ? 1 : 0;
      bit = 1;
    }
    score.points.predicted += std::max(0, hi - lo + 1);
    score.points.correct += static_cast<long>(rows.size());
    ++score.pairs.predicted;
    if (hi < lo || 2 * static_cast<int>(rows.size()) <= hi - lo + 1) continue;
    ++score.pairs.correct;
    for (const auto& [k, y] : rows) {
      char& bit = by_pairs[k * stride + y];
      found_by_pairs[k] += bit == 0 ? 1 : 0;
      bit = 1;
    }
  }
  for (std::size_t k = 0; k < pairs; ++k) {
    score.points.findable += findable_[k];
    if (findable_[k] < min_rows_) continue;
    ++score.pairs.truth_pairs;
    score.pairs.found += found_by_pairs[k] >= std::min(min_rows_, findable_[k]) ? 1 : 0;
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
