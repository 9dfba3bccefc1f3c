// Scoring matched stripe segments against a renderer's truth: which truth segment each
// extracted segment follows, and the precision and recall of the pairs.
//
// An extracted segment follows the truth segment (of the same image) that has the most of its
// rows within `tolerance_px` in x; a segment that follows none is noise. A predicted pair is
// correct when the truth segments its two sides follow are a true pair. A true pair counts as
// found when some predicted pair is correct for it; true pairs whose sides were never extracted
// (or are shorter than `min_rows`) are left out of the recall, so that matching is scored apart
// from extraction. Pixel conventions as docs/conventions.md.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <span>
#include <unordered_map>
#include <vector>

#include "stereo/stripe_segment.hpp"
#include "stereo/truth.hpp"

namespace stereo {

// Where pixel (x, y) of an extracted image lies in the image the truth describes: the identity
// (empty) when segments were extracted from the images as given, the way back through the
// remap tables when they were extracted from rectified images (Rectification::LeftOriginal).
using PixelMap = std::function<Eigen::Vector2d(double x, double y)>;

struct MatchScoreOptions {
  double tolerance_px = 1.0;
  int min_rows = 5;
  PixelMap left_to_truth;  // ScoreRows only; FollowedTruth takes the map of its side
  PixelMap right_to_truth;
};

// For each extracted segment, the id of the truth segment it follows, or -1.
std::vector<int> FollowedTruth(std::span<const StripeSegment> extracted,
                               std::span<const TruthSegment> truth,
                               const MatchScoreOptions& options = {},
                               const PixelMap& to_truth = {});

struct PairScore {
  int predicted = 0;
  int correct = 0;
  int truth_pairs = 0;  // true pairs whose both sides were extracted
  int found = 0;        // of those, found by a correct predicted pair
  double precision() const { return predicted > 0 ? double(correct) / predicted : 1.0; }
  double recall() const { return truth_pairs > 0 ? double(found) / truth_pairs : 1.0; }
  double f1() const {
    const double p = precision(), r = recall();
    return p + r > 0 ? 2 * p * r / (p + r) : 0.0;
  }
  PairScore& operator+=(const PairScore& other);
};

struct PredictedPair {
  int left = 0;   // index into the left extracted segments
  int right = 0;  // index into the right extracted segments
};

PairScore ScorePairs(std::span<const PredictedPair> predicted, std::span<const int> left_follows,
                     std::span<const int> right_follows, const SceneTruth& truth,
                     const MatchScoreOptions& options = {});

// Pairs and points judged row by row, for extracted segments, which need not break where the
// renderer's truth segments do (extraction may join two truth pieces of one stripe across a
// short gap, or end one early). On each shared row of a predicted pair the left and the right x
// are looked up among that row's truth crossings (within tolerance_px); the row is correct when
// the two truth segments found are a true pair.
//   pairs: a predicted pair is correct when more than half of its shared rows are. A true pair
//     counts in the recall when on at least min_rows rows some extracted segment lies on its
//     left side and some on its right side ("findable" rows), and it is found when the correct
//     pairs recover at least min_rows of those rows.
//   points: the same for the matched rows (the 3D points), so that a long stripe and a
//     three-row fragment weigh by their rows: precision = correct rows / matched rows, recall =
//     findable rows recovered / findable rows.
struct PointScore {
  long predicted = 0;
  long correct = 0;
  long findable = 0;
  long found = 0;
  double precision() const { return predicted > 0 ? double(correct) / double(predicted) : 1.0; }
  double recall() const { return findable > 0 ? double(found) / double(findable) : 1.0; }
  PointScore& operator+=(const PointScore& other);
};

struct RowScore {
  PairScore pairs;
  PointScore points;
};

RowScore ScoreRows(std::span<const StripeSegment> left, std::span<const StripeSegment> right,
                   std::span<const PredictedPair> predicted, const SceneTruth& truth,
                   const MatchScoreOptions& options = {});

// What the truth says of one image's extracted segments, computed once when many pair sets are
// scored against one extraction (a weight sweep): each extracted row's truth segment (or -1),
// each segment's followed truth segment (FollowedTruth), and for each truth segment the rows on
// which some extracted segment lies on it.
struct ExtractedTruth {
  std::vector<std::vector<int>> ids;
  std::vector<int> followed;
  std::unordered_map<int, std::vector<int>> seen_rows;  // sorted
};

ExtractedTruth LookUpTruth(std::span<const StripeSegment> extracted,
                           std::span<const TruthSegment> truth, const MatchScoreOptions& options,
                           const PixelMap& to_truth = {});

// ScoreRows for many pair sets against one extraction: the lookups and the findable rows are
// computed once (the same result as ScoreRows).
class RowScorer {
 public:
  RowScorer(ExtractedTruth left, ExtractedTruth right, const SceneTruth& truth,
            const MatchScoreOptions& options = {});
  RowScore Score(std::span<const StripeSegment> left, std::span<const StripeSegment> right,
                 std::span<const PredictedPair> predicted) const;
  const ExtractedTruth& left() const { return left_; }
  const ExtractedTruth& right() const { return right_; }

 private:
  ExtractedTruth left_, right_;
  int min_rows_ = 5;
  std::vector<std::int64_t> true_pairs_;  // (left id, right id) keys, sorted
  std::vector<int> findable_;             // per true pair
  int rows_ = 0;                          // one past the last findable row
};

}  // namespace stereo
