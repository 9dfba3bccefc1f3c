// Candidate pairs of the segment matcher: the epipolar and disparity constraints, tested through
// an index so that most of the S x T pairs are never looked at, then the paper's penalties.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif
#include <opencv2/core/hal/intrin.hpp>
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

// The row-overlap rule's epipolar and disparity constraints for one pair (the end-point rule's
// are EndPointTest's).
bool MeetsRowOverlap(const SegmentSummary& s, const SegmentSummary& t,
                     const MatchOptions& options) {
  const DisparityWindow& window = options.disparity;
  const int lo = std::max(s.y_first, t.y_first);
  const int hi = std::min(s.y_last, t.y_last);
  const int shared = hi - lo + 1;
  if (shared < 1 || shared < options.min_row_overlap * std::min(s.rows, t.rows)) return false;
  const double x_lo = s.XAt(lo), x_hi = s.XAt(hi);
  return InWindow(window, x_lo, lo, x_lo - t.XAt(lo)) &&
         InWindow(window, x_hi, hi, x_hi - t.XAt(hi));
}

// The end-point rule for one left segment against many right ones: |delta y| of both end points
// within the tolerance and both end points' disparities inside the window, which is computed
// once for the left segment.
class EndPointTest {
 public:
  EndPointTest(const SegmentSummary& s, const MatchOptions& options)
      : s_(s),
        tolerance_(options.epipolar_tolerance_px),
        x_first_(s.x_first),
        x_last_(s.x_last),
        first_min_(options.disparity.min.At(x_first_, s.y_first)),
        first_max_(options.disparity.max.At(x_first_, s.y_first)),
        last_min_(options.disparity.min.At(x_last_, s.y_last)),
        last_max_(options.disparity.max.At(x_last_, s.y_last)) {}

  bool Meets(const SegmentSummary& t) const {
    if (std::abs(s_.y_first - t.y_first) > tolerance_) return false;
    if (std::abs(s_.y_last - t.y_last) > tolerance_) return false;
    const double d_first = x_first_ - t.x_first;
    if (!(d_first > first_min_ && d_first < first_max_)) return false;
    const double d_last = x_last_ - t.x_last;
    return d_last > last_min_ && d_last < last_max_;
  }

 private:
  const SegmentSummary& s_;
  double tolerance_, x_first_, x_last_, first_min_, first_max_, last_min_, last_max_;
};

// Extremes of an affine bound over the box [x0, x1] x [y0, y1].
double LeastOver(const DisparityBound& b, double x0, double x1, double y0, double y1) {
  return b.constant_px + std::min(b.per_x * x0, b.per_x * x1) +
         std::min(b.per_y * y0, b.per_y * y1);
}
double GreatestOver(const DisparityBound& b, double x0, double x1, double y0, double y1) {
  return b.constant_px + std::max(b.per_x * x0, b.per_x * x1) +
         std::max(b.per_y * y0, b.per_y * y1);
}

// Least and greatest x of a segment's rows, and whether every x is finite: four rows at a time
// (OpenCV's universal intrinsics; reading the rows is most of the matcher's memory traffic).
struct RowRange {
  float min = 0.0f;
  float max = 0.0f;
  bool finite = true;
};

RowRange ScanRows(const float* x, int rows) {
  constexpr float kLargest = std::numeric_limits<float>::max();
  RowRange range{x[0], x[0], true};
  int i = 0;
#if CV_SIMD128
  if (rows >= 4) {
    cv::v_float32x4 lo = cv::v_load(x), hi = lo;
    const cv::v_float32x4 largest = cv::v_setall_f32(kLargest);
    cv::v_float32x4 finite = cv::v_abs(lo) <= largest;
    for (i = 4; i + 4 <= rows; i += 4) {
      const cv::v_float32x4 v = cv::v_load(x + i);
      lo = cv::v_min(lo, v);
      hi = cv::v_max(hi, v);
      finite = finite & (cv::v_abs(v) <= largest);
    }
    range = {cv::v_reduce_min(lo), cv::v_reduce_max(hi), cv::v_check_all(finite)};
  }
#endif
  for (; i < rows; ++i) {
    range.min = std::min(range.min, x[i]);
    range.max = std::max(range.max, x[i]);
    range.finite &= std::abs(x[i]) <= kLargest;
  }
  return range;
}

// Whether every x is finite, without the bounds (the end-point rule does not use them): v - v is
// 0 for a finite v and NaN for an infinite or NaN one, so a sum of them stays 0 exactly when all
// are finite.
bool AllFinite(const float* x, int rows) {
  int i = 0;
  bool finite = true;
#if CV_SIMD128
  if (rows >= 8) {
    cv::v_float32x4 sum0 = cv::v_setzero_f32(), sum1 = sum0;
    for (; i + 8 <= rows; i += 8) {
      const cv::v_float32x4 a = cv::v_load(x + i), b = cv::v_load(x + i + 4);
      sum0 = sum0 + (a - a);
      sum1 = sum1 + (b - b);
    }
    finite = cv::v_check_all((sum0 + sum1) == cv::v_setzero_f32());
  }
#endif
  for (; i < rows; ++i) finite &= std::isfinite(x[i]);
  return finite;
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define HMI_MATCH_ROWS_AVX2 1
// The same two scans eight rows at a time, for CPUs with AVX2 (chosen at run time). Least and
// greatest of a set do not depend on the order they are taken in (but for the sign of a zero,
// which no comparison sees), so the bounds are those of ScanRows.
// One block of eight rows into the bounds and the lanes seen not finite.
__attribute__((target("avx2"))) inline void AddRows(__m256 v, __m256& lo, __m256& hi, __m256& bad) {
  const __m256 magnitude = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 largest = _mm256_set1_ps(std::numeric_limits<float>::max());
  lo = _mm256_min_ps(lo, v);
  hi = _mm256_max_ps(hi, v);
  bad = _mm256_or_ps(bad, _mm256_cmp_ps(_mm256_and_ps(v, magnitude), largest, _CMP_NLE_UQ));
}

__attribute__((target("avx2"))) inline void AddFinite(__m256 v, __m256& sum) {
  sum = _mm256_add_ps(sum, _mm256_sub_ps(v, v));
}

__attribute__((target("avx2"))) RowRange ScanRowsAvx2(const float* x, int rows) {
  if (rows < 16) return ScanRows(x, rows);
  __m256 lo0 = _mm256_loadu_ps(x), hi0 = lo0, lo1 = _mm256_loadu_ps(x + 8), hi1 = lo1;
  // Lanes whose |x| is not <= the largest float (infinite or NaN).
  __m256 bad = _mm256_setzero_ps();
  AddRows(lo0, lo0, hi0, bad);
  AddRows(lo1, lo1, hi1, bad);
  int i = 16;
  for (; i + 16 <= rows; i += 16) {
    AddRows(_mm256_loadu_ps(x + i), lo0, hi0, bad);
    AddRows(_mm256_loadu_ps(x + i + 8), lo1, hi1, bad);
  }
  // The last rows: the 16 that end the segment (rows seen twice change no bound).
  if (i < rows) {
    AddRows(_mm256_loadu_ps(x + rows - 16), lo0, hi0, bad);
    AddRows(_mm256_loadu_ps(x + rows - 8), lo1, hi1, bad);
  }
  const __m256 lo8 = _mm256_min_ps(lo0, lo1), hi8 = _mm256_max_ps(hi0, hi1);
  __m128 lo = _mm_min_ps(_mm256_castps256_ps128(lo8), _mm256_extractf128_ps(lo8, 1));
  __m128 hi = _mm_max_ps(_mm256_castps256_ps128(hi8), _mm256_extractf128_ps(hi8, 1));
  lo = _mm_min_ps(lo, _mm_movehl_ps(lo, lo));
  hi = _mm_max_ps(hi, _mm_movehl_ps(hi, hi));
  lo = _mm_min_ss(lo, _mm_shuffle_ps(lo, lo, 1));
  hi = _mm_max_ss(hi, _mm_shuffle_ps(hi, hi, 1));
  return {_mm_cvtss_f32(lo), _mm_cvtss_f32(hi), _mm256_movemask_ps(bad) == 0};
}

__attribute__((target("avx2"))) bool AllFiniteAvx2(const float* x, int rows) {
  if (rows < 32) return AllFinite(x, rows);
  __m256 sum0 = _mm256_setzero_ps(), sum1 = sum0, sum2 = sum0, sum3 = sum0;
  int i = 0;
  for (; i + 32 <= rows; i += 32) {
    AddFinite(_mm256_loadu_ps(x + i), sum0);
    AddFinite(_mm256_loadu_ps(x + i + 8), sum1);
    AddFinite(_mm256_loadu_ps(x + i + 16), sum2);
    AddFinite(_mm256_loadu_ps(x + i + 24), sum3);
  }
  if (i < rows) {  // the 32 rows that end the segment
    AddFinite(_mm256_loadu_ps(x + rows - 32), sum0);
    AddFinite(_mm256_loadu_ps(x + rows - 24), sum1);
    AddFinite(_mm256_loadu_ps(x + rows - 16), sum2);
    AddFinite(_mm256_loadu_ps(x + rows - 8), sum3);
  }
  const __m256 sum = _mm256_add_ps(_mm256_add_ps(sum0, sum1), _mm256_add_ps(sum2, sum3));
  return _mm256_movemask_ps(_mm256_cmp_ps(sum, _mm256_setzero_ps(), _CMP_EQ_OQ)) == 0xff;
}
#endif

using ScanRowsFunction = RowRange (*)(const float*, int);
using AllFiniteFunction = bool (*)(const float*, int);

ScanRowsFunction SelectScanRows() {
#if defined(HMI_MATCH_ROWS_AVX2)
  if (__builtin_cpu_supports("avx2")) return &ScanRowsAvx2;
#endif
  return &ScanRows;
}

AllFiniteFunction SelectAllFinite() {
#if defined(HMI_MATCH_ROWS_AVX2)
  if (__builtin_cpu_supports("avx2")) return &AllFiniteAvx2;
#endif
  return &AllFinite;
}

// End-point rule: the right segments grouped by first row, each group sorted by x on that row.
// A left segment s visits the groups within the tolerance of its first row and, in each, the
// x range (x_s - max, x_s - min) of its first end point's disparity window.
class FirstRowIndex {
 public:
  explicit FirstRowIndex(std::span<const SegmentSummary> right) {
    keys_.reserve(right.size());
    for (int j = 0; j < static_cast<int>(right.size()); ++j) {
      keys_.push_back({right[j].y_first, right[j].x_first, j});
    }
    std::sort(keys_.begin(), keys_.end(), [](const Key& a, const Key& b) {
      if (a.y != b.y) return a.y < b.y;
      return a.x < b.x || (a.x == b.x && a.index < b.index);
    });
    for (int k = 0; k < static_cast<int>(keys_.size()); ++k) {
      if (k == 0 || keys_[k].y != keys_[k - 1].y) {
        group_y_.push_back(keys_[k].y);
        group_start_.push_back(k);
      }
    }
    group_start_.push_back(static_cast<int>(keys_.size()));
  }

  template <typename Test>
  void Visit(const SegmentSummary& s, const MatchOptions& options, Test&& test) const {
    const double tolerance = options.epipolar_tolerance_px;
    const double x0 = s.x_first, y0 = s.y_first;
    const double from = x0 - options.disparity.max.At(x0, y0);
    const double to = x0 - options.disparity.min.At(x0, y0);
    if (!(from < to)) return;
    auto g = std::lower_bound(group_y_.begin(), group_y_.end(), y0 - tolerance,
                              [](int y, double v) { return y < v; }) -
             group_y_.begin();
    for (; g < static_cast<std::ptrdiff_t>(group_y_.size()) && group_y_[g] <= y0 + tolerance; ++g) {
      const auto begin = keys_.begin() + group_start_[g], end = keys_.begin() + group_start_[g + 1];
      for (auto k = std::lower_bound(begin, end, from,
                                     [](const Key&key, double v) { return key.x < v; });
           k != end && k->x < to; ++k) {
        test(k->index);
      }
    }
  }

 private:
  struct Key {
    int y;
    float x;
    int index;
  };
  std::vector<Key> keys_;
  std::vector<int> group_y_;
  std::vector<int> group_start_;
};

// Row-overlap rule: the right segments sorted by least x. A right segment t can meet the
// disparity constraint with s only if, at some shared row, x_t lies in (x_s - max, x_s - min);
// over s's bounding box that confines x_min(t) to [x_min(s) - max_hi - W, x_max(s) - min_lo),
// W the widest right segment's x extent, max_hi and min_lo the bounds' extremes over the box
// (an affine bound is extreme at a corner).
class ExtentIndex {
 public:
  explicit ExtentIndex(std::span<const SegmentSummary> right) {
    std::vector<int> order(right.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) {
      return right[a].x_min < right[b].x_min || (right[a].x_min == right[b].x_min && a < b);
    });
    x_min_.reserve(right.size());
    boxes_.reserve(right.size());
    for (const int j : order) {
      const SegmentSummary& t = right[j];
      x_min_.push_back(t.x_min);
      boxes_.push_back({t.x_max, t.y_first, t.y_last, j});
      widest_ = std::max(widest_, t.x_max - t.x_min);
    }
  }

  // Calls test(j) for every right segment j whose box can meet s's (x_max and rows checked here
  // on the index's own contiguous copy, the rest by the caller).
  template <typename Test>
  void Visit(const SegmentSummary& s, const MatchOptions& options, Test&& test) const {
    const double y0 = s.y_first, y1 = s.y_last;
    const double min_lo = LeastOver(options.disparity.min, s.x_min, s.x_max, y0, y1);
    const double max_hi = GreatestOver(options.disparity.max, s.x_min, s.x_max, y0, y1);
    const double lowest = s.x_min - max_hi;  // no right x at or below this can pair with s
    const double to = s.x_max - min_lo;      // nor at or above this
    if (!(lowest < to)) return;
    for (auto k = std::lower_bound(x_min_.begin(), x_min_.end(), lowest - widest_) - x_min_.begin();
         k < static_cast<std::ptrdiff_t>(x_min_.size()) && x_min_[k] < to; ++k) {
      const Box& box = boxes_[k];
      if (box.x_max > lowest && box.y_first <= s.y_last && box.y_last >= s.y_first) {
        test(box.index);
      }
    }
  }

 private:
  struct Box {
    float x_max;
    int y_first;
    int y_last;
    int index;
  };
  std::vector<float> x_min_;
  std::vector<Box> boxes_;
  float widest_ = 0.0f;
};

}  // namespace

Expected<std::vector<SegmentSummary>> Summarise(std::span<const StripeSegment> segments,
                                                const char* side, bool bounds) {
  static const ScanRowsFunction scan_rows = SelectScanRows();
  static const AllFiniteFunction all_finite = SelectAllFinite();
  std::vector<SegmentSummary> out(segments.size());
  for (std::size_t i = 0; i < segments.size(); ++i) {
    const StripeSegment& segment = segments[i];
    auto name = [&] { return std::string(side) + "[" + std::to_string(i) + "]"; };
    if (segment.x.empty()) return Unexpected(name() + ": the segment has no rows");
    if (segment.x.size() > static_cast<std::size_t>(1 << 24)) {
      return Unexpected(name() + ": " + std::to_string(segment.x.size()) +
                        " rows is not a segment");
    }
    const int rows = static_cast<int>(segment.x.size());
    // y_last = y_first + rows - 1 must not overflow an int.
    if (segment.y_first > (1 << 30) || segment.y_first < -(1 << 30)) {
      return Unexpected(name() + ": y_first " + std::to_string(segment.y_first) +
                        " is out of range");
    }
    const RowRange range = bounds ? scan_rows(segment.x.data(), rows)
                                  : RowRange{0.0f, 0.0f, all_finite(segment.x.data(), rows)};
    if (!range.finite) {
      const auto bad = std::find_if(segment.x.begin(), segment.x.end(),
                                    [](float x) { return !std::isfinite(x); });
      return Unexpected(name() + ": x[" + std::to_string(bad - segment.x.begin()) +
                        "] is not a finite number");
    }
    SegmentSummary& s = out[i];
    s.x = segment.x.data();
    s.y_first = segment.y_first;
    s.y_last = segment.y_first + rows - 1;
    s.rows = rows;
    s.x_min = range.min;
    s.x_max = range.max;
    s.x_first = segment.x.front();
    s.x_last = segment.x.back();
    s.x_position = 0.5 * (static_cast<double>(s.x_first) + s.x_last);
    s.y_position = 0.5 * (static_cast<double>(s.y_first) + s.y_last);
  }
  return out;
}

CandidateSet Candidates(std::span<const SegmentSummary> left, std::span<const SegmentSummary> right,
                        const MatchOptions& options) {
  CandidateSet set;
  set.counts.pairs = static_cast<std::int64_t>(left.size()) * right.size();
  if (left.empty() || right.empty()) return set;

  const FirstRowIndex first_rows(options.epipolar == EpipolarRule::kEndPoints ? right
                                                                              : right.first(0));
  const ExtentIndex extents(options.epipolar == EpipolarRule::kRowOverlap ? right : right.first(0));
  std::vector<RawCandidate> raw;
  double max_p[3] = {0.0, 0.0, 0.0};
  std::vector<int> found;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const SegmentSummary& s = left[i];
    found.clear();
    // Pairs tested against the constraints are counted as examined.
    if (options.epipolar == EpipolarRule::kEndPoints) {
      const EndPointTest end_points(s, options);
      first_rows.Visit(s, options, [&](int j) {
        ++set.counts.examined;
        if (end_points.Meets(right[j])) found.push_back(j);
      });
    } else {
      extents.Visit(s, options, [&](int j) {
        ++set.counts.examined;
        if (MeetsRowOverlap(s, right[j], options)) found.push_back(j);
      });
    }
    // By right index: an insertion sort, as a left segment has a few candidates.
    for (std::size_t a = 1; a < found.size(); ++a) {
      const int item = found[a];
      std::size_t b = a;
      for (; b > 0 && item < found[b - 1]; --b) found[b] = found[b - 1];
      found[b] = item;
    }
    for (const int j : found) {
      const SegmentSummary& t = right[j];
      RawCandidate c;
      c.left = static_cast<int>(i);
      c.right = j;
      if (options.penalties == PenaltyRule::kPaper) {
        c.p[0] = std::abs(s.x_position - t.x_position);
        c.p[1] = std::abs(s.y_position - t.y_position);
      } else {
        const int lo = std::max(s.y_first, t.y_first);
        const int hi = std::min(s.y_last, t.y_last);
        const int y = (lo + hi) / 2;
        const double x = s.XAt(y);
        c.p[0] = std::abs(x - t.XAt(y) - options.disparity.min.At(x, y));
        c.p[1] = std::min(s.rows, t.rows) - std::max(0, hi - lo + 1);
      }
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
