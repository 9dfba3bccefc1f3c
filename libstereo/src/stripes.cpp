// Stripe extraction: a row scan for prominent local maxima of the difference image (written so
// the compiler vectorises it), sub-pixel centres from a log-parabola, and linking across rows.
#include "stereo/stripes.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

namespace stereo {
namespace {

// ln(v + 1) for every 8-bit value: the Gaussian peak fit without calls to log().
const std::array<float, 256>& LogTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[v] = std::log(static_cast<float>(v) + 1.0f);
    return t;
  }();
  return table;
}

// d = max(stripes - ambient, 0) for one row (OpenCV's 8-bit vector subtraction saturates).
void DifferenceRow(const std::uint8_t* stripes, const std::uint8_t* ambient, int width,
                   std::uint8_t* d) {
  if (ambient == nullptr) {
    std::copy(stripes, stripes + width, d);
    return;
  }
  int x = 0;
#if CV_SIMD128
  for (; x + 16 <= width; x += 16) {
    cv::v_store(d + x, cv::v_load(stripes + x) - cv::v_load(ambient + x));
  }
#endif
  for (; x < width; ++x) {
    const int v = stripes[x] - ambient[x];
    d[x] = static_cast<std::uint8_t>(v > 0 ? v : 0);
  }
}

// Robust noise sigma of d from every 8th row, measured on the signed difference stripes -
// ambient (the clipped d would hide half the noise): for Gaussian noise the absolute difference
// of two neighbours has median 0.954 sigma sqrt(2); the sparse stripes barely move the median.
double NoiseSigma(const cv::Mat1b& stripes, const cv::Mat1b& ambient) {
  std::array<std::int64_t, 511> histogram{};
  std::int64_t count = 0;
  for (int y = 0; y < stripes.rows; y += 8) {
    const std::uint8_t* s = stripes[y];
    const std::uint8_t* a = ambient.empty() ? nullptr : ambient[y];
    for (int x = 0; x + 1 < stripes.cols; ++x) {
      const int d0 = s[x] - (a ? a[x] : 0), d1 = s[x + 1] - (a ? a[x + 1] : 0);
      ++histogram[std::abs(d1 - d0)];
      ++count;
    }
  }
  std::int64_t seen = 0;
  for (int v = 0; v < 511; ++v) {
    seen += histogram[v];
    if (2 * seen >= count) return (v + 0.5) / (0.954 * std::sqrt(2.0));
  }
  return 0.0;
}

// The sub-pixel centre of the peak at x0 (see the header for the model); `end` is set to the last
// pixel of the peak's plateau or saturated run.
float PeakCentre(const std::uint8_t* d, const std::uint8_t* raw, int width, int x0, int& end) {
  const auto& ln = LogTable();
  end = x0;
  if (raw[x0] == 255) {  // saturated: the middle of the run of 255 in the stripe image
    while (end + 1 < width && raw[end + 1] == 255) ++end;
    return 0.5f * static_cast<float>(x0 + end);
  }
  while (end + 2 < width && d[end + 1] == d[x0]) ++end;  // a plateau: fit around its middle
  const float a = ln[d[x0 - 1]], b = ln[d[x0]], c = ln[d[end + 1]];
  const float curvature = a - 2.0f * b + c;
  const float offset =
      curvature < 0.0f ? std::clamp(0.5f * (a - c) / curvature, -0.5f, 0.5f) : 0.0f;
  return 0.5f * static_cast<float>(x0 + end) + offset;
}

struct Peak {
  float x;
  float height;
};

// Finds the row's prominent local maxima and their sub-pixel centres. A pixel is a candidate
// when it reaches the threshold, rises above its left neighbour and not below its right one (a
// plateau counts once, at its left end), and stands the threshold above the lower of x -+ radius:
// sixteen pixels at a time, the candidates read off a bit mask.
void FindPeaks(const std::uint8_t* d, const std::uint8_t* raw, int width, int radius,
               std::uint8_t threshold, std::vector<Peak>& peaks) {
  peaks.clear();
  const int lo = std::max(1, radius), hi = width - std::max(1, radius);
  int last_end = -1;
  auto take = [&](int x) {
    if (x <= last_end) return;  // inside the previous peak's plateau or saturated run
    int end = x;
    const float centre = PeakCentre(d, raw, width, x, end);
    last_end = end;
    peaks.push_back({centre, static_cast<float>(d[x])});
  };
  int x = lo;
#if CV_SIMD128
  const cv::v_uint8x16 t = cv::v_setall_u8(threshold);
  for (; x + 16 <= hi; x += 16) {
    const cv::v_uint8x16 c = cv::v_load(d + x);
    const cv::v_uint8x16 base = cv::v_min(cv::v_load(d + x - radius), cv::v_load(d + x + radius));
    const cv::v_uint8x16 mask =
        (c >= t) & ((c - base) >= t) & (c > cv::v_load(d + x - 1)) & (c >= cv::v_load(d + x + 1));
    for (unsigned bits = static_cast<unsigned>(cv::v_signmask(mask)); bits != 0; bits &= bits - 1) {
      take(x + std::countr_zero(bits));
    }
  }
#endif
  for (; x < hi; ++x) {
    const int c = d[x];
    const int base = std::min(d[x - radius], d[x + radius]);
    if (c >= threshold && c - base >= threshold && c > d[x - 1] && c >= d[x + 1]) take(x);
  }
}

// Rows of segments under construction live in one arena, each row linking back to the one
// above it, so that a short-lived chain of noise peaks costs no allocation; only segments that
// are kept are copied out into a StripeSegment.
struct RowRecord {
  float x;
  float peak;
  int previous;  // record of the row above, -1 at the first row
};

struct Active {
  int last_record;
  float last_x;
  int last_y;
  int length;
  float max_peak;
};

}  // namespace

Expected<void> StripeExtractionOptions::Validate() const {
  if (!(noise_k >= 0.0 && std::isfinite(noise_k))) return Unexpected("noise_k must be >= 0");
  if (!(min_threshold_dn >= 1.0 && min_threshold_dn <= 255.0))
    return Unexpected("min_threshold_dn must be in [1, 255]");
  if (prominence_radius < 1 || prominence_radius > 32)
    return Unexpected("prominence_radius must be in [1, 32] pixels");
  if (!(max_step_px > 0.0 && max_step_px <= 16.0))
    return Unexpected("max_step_px must be in (0, 16]");
  if (max_gap_rows < 0 || max_gap_rows > 16) return Unexpected("max_gap_rows must be in [0, 16]");
  if (min_length < 1) return Unexpected("min_length must be at least 1 row");
  if (smooth_rows < 0 || smooth_rows > 16) return Unexpected("smooth_rows must be in [0, 16]");
  if (!(strong_factor >= 1.0 && strong_factor <= 10.0))
    return Unexpected("strong_factor must be in [1, 10]");
  return {};
}

Expected<StripeExtraction> ExtractStripes(const cv::Mat& stripes_in, const cv::Mat& ambient_in,
                                          const StripeExtractionOptions& options) {
  if (auto valid = options.Validate(); !valid) return valid.error();
  if (stripes_in.empty()) return Unexpected("stripe image is empty");
  if (stripes_in.depth() != CV_8U) return Unexpected("stripe image must be 8-bit");
  if (!ambient_in.empty()) {
    if (ambient_in.depth() != CV_8U) return Unexpected("ambient image must be 8-bit");
    if (ambient_in.size() != stripes_in.size()) {
      return Unexpected("ambient image is " + std::to_string(ambient_in.cols) + "x" +
                        std::to_string(ambient_in.rows) + " but the stripe image is " +
                        std::to_string(stripes_in.cols) + "x" + std::to_string(stripes_in.rows));
    }
  }
  auto grey = [](const cv::Mat& m) {
    if (m.empty() || m.channels() == 1) return cv::Mat1b(m);
    cv::Mat1b g;
    cv::cvtColor(m, g, m.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
    return g;
  };
  const cv::Mat1b stripes = grey(stripes_in), ambient = grey(ambient_in);

  StripeExtraction result;
  const int width = stripes.cols, height = stripes.rows;
  if (width < 2 * options.prominence_radius + 1) {
    result.empty_reason = "image narrower than a stripe peak's window";
    return result;
  }
  result.noise_sigma_dn = NoiseSigma(stripes, ambient);
  result.threshold_dn =
      std::clamp(options.noise_k * result.noise_sigma_dn, options.min_threshold_dn, 255.0);
  const auto threshold = static_cast<std::uint8_t>(std::ceil(result.threshold_dn));

  std::vector<std::uint8_t> d(width);
  std::vector<Peak> peaks;
  peaks.reserve(width / 2);
  std::vector<RowRecord> records;
  records.reserve(static_cast<std::size_t>(width) * height / 16);
  std::vector<Active> active, next;
  std::vector<StripeSegment> done;
  std::vector<float> smoothed;
  std::vector<double> prefix;

  // Hysteresis, as in Canny's edge linking: a segment grows through peaks above the threshold
  // but is kept only if one of them reaches strong_factor times it; chains of noise peaks
  // rarely do.
  const float strong = static_cast<float>(options.strong_factor * result.threshold_dn);
  auto finish = [&](const Active& act) {
    if (act.length < options.min_length || act.max_peak < strong) return;
    StripeSegment segment;
    segment.y_first = act.last_y - act.length + 1;
    segment.x.resize(act.length);
    segment.peak.resize(act.length);
    int record = act.last_record;
    for (int i = act.length - 1; i >= 0; --i) {
      segment.x[i] = records[record].x;
      segment.peak[i] = records[record].peak;
      record = records[record].previous;
    }
    // Stripes are smooth curves: a moving average over 2 * smooth_rows + 1 rows (shrinking at
    // the ends) cuts the per-row noise of the centres by about its square root.
    if (options.smooth_rows > 0 && act.length > 2) {
      std::vector<float>& x = segment.x;
      smoothed.assign(x.begin(), x.end());
      const int n = act.length, k = options.smooth_rows;
      // Prefix sums (in double, so that a long segment's sum loses nothing): the mean of rows
      // i - half .. i + half is one difference.
      prefix.resize(n + 1);
      prefix[0] = 0.0;
      for (int i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + x[i];
      for (int i = 0; i < n; ++i) {
        const int half = std::min({k, i, n - 1 - i});
        smoothed[i] =
            static_cast<float>((prefix[i + half + 1] - prefix[i - half]) / (2 * half + 1));
      }
      x.swap(smoothed);
    }
    done.push_back(std::move(segment));
  };

  for (int y = 0; y < height; ++y) {
    DifferenceRow(stripes[y], ambient.empty() ? nullptr : ambient[y], width, d.data());
    FindPeaks(d.data(), stripes[y], width, options.prominence_radius, threshold, peaks);
    result.peaks += static_cast<int>(peaks.size());

    // One walk over the row's peaks and the active segments, both sorted by x: a peak continues
    // the segment within max_step_px unless the next peak is nearer to that segment, or the
    // next segment nearer to the peak. Segments passed over survive a gap of max_gap_rows, then
    // end. `next` comes out sorted by x, as both walks are.
    next.clear();
    const auto step = static_cast<float>(options.max_step_px);
    std::size_t j = 0;
    auto pass_over = [&](const Active& act) {
      if (y - act.last_y <= options.max_gap_rows) {
        next.push_back(act);
      } else {
        finish(act);
      }
    };
    for (std::size_t p = 0; p < peaks.size(); ++p) {
      const Peak& peak = peaks[p];
      while (j < active.size() && active[j].last_x < peak.x - step) pass_over(active[j++]);
      // The nearer of the next two segments, if within reach.
      while (j + 1 < active.size() &&
             std::abs(active[j + 1].last_x - peak.x) < std::abs(active[j].last_x - peak.x)) {
        pass_over(active[j++]);
      }
      const bool reach = j < active.size() && std::abs(active[j].last_x - peak.x) <= step;
      const bool next_peak_nearer =
          reach && p + 1 < peaks.size() &&
          std::abs(peaks[p + 1].x - active[j].last_x) < std::abs(peak.x - active[j].last_x);
      if (reach && !next_peak_nearer) {
        // Continue segment j, filling a gap by linear interpolation.
        Active act = active[j++];
        for (int gap_y = act.last_y + 1; gap_y < y; ++gap_y) {
          const float t =
              static_cast<float>(gap_y - act.last_y) / static_cast<float>(y - act.last_y);
          records.push_back({act.last_x + t * (peak.x - act.last_x), 0.0f, act.last_record});
          act.last_record = static_cast<int>(records.size()) - 1;
          ++act.length;
        }
        records.push_back({peak.x, peak.height, act.last_record});
        next.push_back({static_cast<int>(records.size()) - 1, peak.x, y, act.length + 1,
                        std::max(act.max_peak, peak.height)});
      } else {
        // A new segment (also a peak whose segment goes to a nearer peak).
        records.push_back({peak.x, peak.height, -1});
        next.push_back({static_cast<int>(records.size()) - 1, peak.x, y, 1, peak.height});
      }
    }
    while (j < active.size()) pass_over(active[j++]);
    active.swap(next);
  }
  for (const Active& act : active) finish(act);

  std::sort(done.begin(), done.end(), [](const StripeSegment& l, const StripeSegment& r) {
    return l.y_first != r.y_first ? l.y_first < r.y_first : l.x.front() < r.x.front();
  });
  for (std::size_t i = 0; i < done.size(); ++i) done[i].id = static_cast<int>(i);
  result.segments = std::move(done);
  if (result.segments.empty()) {
    result.empty_reason = result.peaks == 0
                              ? "no stripe pixels above the threshold (no stripes in the image?)"
                              : "stripe pixels found, but none line up into a segment of " +
                                    std::to_string(options.min_length) + " rows";
  }
  return result;
}

}  // namespace stereo
