// Candidate pairs of the segment matcher: the epipolar and disparity constraints, tested through
// an index so that most of the S x T pairs are never looked at, then the paper's penalties.
//
// Index: the right segments sorted by their least x. A right segment t can meet the disparity
// constraint with a left segment s only if, at some shared row, x_t lies in
// (x_s - max disparity, x_s - min disparity); over s's bounding box that confines x_min(t) to
// [x_min(s) - max_hi - W, x_max(s) - min_lo), W the widest right segment's x extent, max_hi and
// min_lo the bounds' extremes over the box's corners (an affine bound is extreme at a corner).
// Only that slice of the sorted right segments is examined.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "match_internal.hpp"

namespace stereo::match_internal {
namespace {

// Penalties of one candidate before normalisation: |x position|, |y position|, |length|
// differences.
struct RawCandidate {
  int left = 0;
  int right = 0;
  double p[3] = {0.0, 0.0, 0.0};
};

// min.At(p) < disparity < max.At(p) at the left pixel p = (x, y).
bool InWindow(const DisparityWindow& window, double x, double y, double disparity) {
  return disparity > window.min.At(x, y) && disparity < window.max.At(x, y);
}

// The epipolar and disparity constraints for one pair, by the chosen rule.
bool MeetsConstraints(const SegmentSummary& s, const SegmentSummary& t,
                      const MatchOptions& options) {
  const DisparityWindow& window = options.disparity;
  if (options.epipolar == EpipolarRule::kEndPoints) {
    const double tolerance = options.epipolar_tolerance_px;
    if (std::abs(s.y_first - t.y_first) > tolerance) return false;
    if (std::abs(s.y_last - t.y_last) > tolerance) return false;
    const double x_first = s.x[0], x_last = s.x[s.rows - 1];
    return InWindow(window, x_first, s.y_first, x_first - t.x[0]) &&
           InWindow(window, x_last, s.y_last, x_last - t.x[t.rows - 1]);
  }
  const int lo = std::max(s.y_first, t.y_first);
  const int hi = std::min(s.y_last, t.y_last);
  const int shared = hi - lo + 1;
  if (shared < 1 || shared < options.min_row_overlap * std::min(s.rows, t.rows)) return false;
  const double x_lo = s.XAt(lo), x_hi = s.XAt(hi);
  return InWindow(window, x_lo, lo, x_lo - t.XAt(lo)) &&
         InWindow(window, x_hi, hi, x_hi - t.XAt(hi));
}

// Extremes of an affine bound over the box [x0, x1] x [y0, y1].
double LeastOver(const DisparityBound& b, double x0, double x1, double y0, double y1) {
  return b.constant_px + std::min(b.per_x * x0, b.per_x * x1) +
         std::min(b.per_y * y0, b.per_y * y1);
}
double GreatestOver(const DisparityBound& b, double x0, double x1, double y0, double y1) {
  return b.constant_px + std::max(b.per_x * x0, b.per_x * x1) +
         std::max(b.per_y * y0, b.per_y * y1);
}

}  // namespace

Expected<std::vector<SegmentSummary>> Summarise(std::span<const StripeSegment> segments,
                                                const char* side) {
  std::vector<SegmentSummary> out(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const StripeSegment& segment = segments[i];
    const std::string name = std::string(side) + "[" + std::to_string(i) + "]";
    if (segment.x.empty()) return Unexpected(name + ": the segment has no rows");
    if (segment.x.size() > static_cast<std::size_t>(1 << 24)) {
      return Unexpected(name + ": " + std::to_string(segment.x.size()) + " rows is not a segment");
    }
    const int rows = static_cast<int>(segment.x.size());
    // y_last = y_first + rows - 1 must not overflow an int.
    if (segment.y_first > (1 << 30) || segment.y_first < -(1 << 30)) {
      return Unexpected(name + ": y_first " + std::to_string(segment.y_first) + " is out of range");
    }
    float x_min = segment.x[0], x_max = segment.x[0];
    bool finite = true;
    for (const float x : segment.x) {
      finite &= std::isfinite(x);
      x_min = std::min(x_min, x);
      x_max = std::max(x_max, x);
    }
    if (!finite) {
      const auto bad = std::find_if(segment.x.begin(), segment.x.end(),
                                    [](float x) { return !std::isfinite(x); });
      return Unexpected(name + ": x[" + std::to_string(bad - segment.x.begin()) +
                        "] is not a finite number");
    }
    SegmentSummary& s = out[i];
    s.x = segment.x.data();
    s.y_first = segment.y_first;
    s.y_last = segment.y_first + rows - 1;
    s.rows = rows;
    s.x_min = x_min;
    s.x_max = x_max;
    s.x_position = 0.5 * (static_cast<double>(segment.x.front()) + segment.x.back());
    s.y_position = 0.5 * (static_cast<double>(s.y_first) + s.y_last);
  }
  return out;
}

CandidateSet Candidates(std::span<const SegmentSummary> left, std::span<const SegmentSummary> right,
                        const MatchOptions& options) {
  CandidateSet set;
  set.counts.pairs = static_cast<std::int64_t>(left.size()) * right.size();
  if (left.empty() || right.empty()) return set;

  std::vector<int> by_x(right.size());
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](int a, int b) {
    return right[a].x_min < right[b].x_min || (right[a].x_min == right[b].x_min && a < b);
  });
  std::vector<float> sorted_x_min(right.size());
  float widest = 0.0f;
  for (std::size_t k = 0; k < by_x.size(); ++k) {
    const SegmentSummary& t = right[by_x[k]];
    sorted_x_min[k] = t.x_min;
    widest = std::max(widest, t.x_max - t.x_min);
  }

  std::vector<RawCandidate> raw;
  double max_p[3] = {0.0, 0.0, 0.0};
  std::vector<int> found;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const SegmentSummary& s = left[i];
    const double y0 = s.y_first, y1 = s.y_last;
    const double min_lo = LeastOver(options.disparity.min, s.x_min, s.x_max, y0, y1);
    const double max_hi = GreatestOver(options.disparity.max, s.x_min, s.x_max, y0, y1);
    const double from = s.x_min - max_hi - widest;
    const double to = s.x_max - min_lo;
    if (!(from < to)) continue;
    auto k = static_cast<std::size_t>(
        std::lower_bound(sorted_x_min.begin(), sorted_x_min.end(), from) - sorted_x_min.begin());
    found.clear();
    for (; k < by_x.size() && sorted_x_min[k] < to; ++k) {
      ++set.counts.examined;
      const int j = by_x[k];
      if (MeetsConstraints(s, right[j], options)) found.push_back(j);
    }
    std::sort(found.begin(), found.end());
    for (const int j : found) {
      const SegmentSummary& t = right[j];
      RawCandidate c;
      c.left = static_cast<int>(i);
      c.right = j;
      c.p[0] = std::abs(s.x_position - t.x_position);
      c.p[1] = std::abs(s.y_position - t.y_position);
      c.p[2] = std::abs(s.rows - t.rows);
      for (int l = 0; l < 3; ++l) max_p[l] = std::max(max_p[l], c.p[l]);
      raw.push_back(c);
    }
  }

  // Normalised so that each penalty's maximum over the candidates is 1; a penalty that is 0 for
  // every candidate tells them nothing apart and adds 0.
  double scale[3];
  for (int l = 0; l < 3; ++l) scale[l] = max_p[l] > 0.0 ? options.alpha[l] / max_p[l] : 0.0;
  set.pairs.reserve(raw.size());
  for (const RawCandidate& c : raw) {
    set.pairs.push_back(
        {c.left, c.right, scale[0] * c.p[0] + scale[1] * c.p[1] + scale[2] * c.p[2]});
  }
  set.counts.candidates = static_cast<std::int64_t>(set.pairs.size());
  return set;
}

}  // namespace stereo::match_internal
