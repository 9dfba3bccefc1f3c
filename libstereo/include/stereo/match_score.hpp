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

#include <span>
#include <vector>

#include "stereo/stripe_segment.hpp"
#include "stereo/truth.hpp"

namespace stereo {

struct MatchScoreOptions {
  double tolerance_px = 1.0;
  int min_rows = 5;
};

// For each extracted segment, the id of the truth segment it follows, or -1.
std::vector<int> FollowedTruth(std::span<const StripeSegment> extracted,
                               std::span<const TruthSegment> truth,
                               const MatchScoreOptions& options = {});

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

}  // namespace stereo
