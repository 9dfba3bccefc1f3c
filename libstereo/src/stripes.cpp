// Stripe extraction: a row scan for prominent local maxima of the difference image (written so
// the compiler vectorises it), sub-pixel centres from a log-parabola, and linking across rows.
#include "stereo/stripes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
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

// d = max(stripes - ambient, 0) for one row.
void DifferenceRow(const std::uint8_t* stripes, const std::uint8_t* ambient, int width,
                   std::uint8_t* d) {
  if (ambient == nullptr) {
    std::copy(stripes, stripes + width, d);
    return;
  }
  for (int x = 0; x < width; ++x) {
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

struct Peak {
  float x;
  float height;
};

// Finds the row's prominent local maxima and their sub-pixel centres.
void FindPeaks(const std::uint8_t* d, const std::uint8_t* raw, int width, int radius,
               std::uint8_t threshold, std::vector<std::uint8_t>& mask, std::vector<Peak>& peaks) {
  peaks.clear();
  const int lo = radius, hi = width - radius;
  if (hi <= lo) return;
  // Branch-free per pixel, so that it vectorises: rises above its left neighbour, not below its
  // right one (a plateau counts once, at its left end), and prominent against x +- radius.
  for (int x = lo; x < hi; ++x) {
    const std::uint8_t c = d[x];
    const std::uint8_t base = std::min(d[x - radius], d[x + radius]);
    const bool prominent = c >= threshold && c - base >= threshold;
    mask[x] = static_cast<std::uint8_t>(prominent & (c > d[x - 1]) & (c >= d[x + 1]));
  }
  const auto& ln = LogTable();
  for (int x = lo; x < hi; ++x) {
    if (mask[x] == 0) continue;
    float centre;
    if (raw[x] == 255) {
      // Saturated: the middle of the run of 255 in the stripe image.
      int end = x;
      while (end + 1 < width && raw[end + 1] == 255) ++end;
      centre = 0.5f * static_cast<float>(x + end);
      x = end;
    } else {
      int right = x + 1;
      while (right + 1 < width && d[right] == d[x]) ++right;  // plateau: fit over its middle
      const float mid = 0.5f * static_cast<float>(x + right - 1);
      const float a = ln[d[x - 1]], b = ln[d[x]], c = ln[d[right]];
      const float curvature = a - 2.0f * b + c;
      float offset = curvature < 0.0f ? 0.5f * (a - c) / curvature : 0.0f;
      offset = std::clamp(offset, -0.5f, 0.5f);
      centre = (right == x + 1 ? static_cast<float>(x) : mid) + offset;
    }
    peaks.push_back({centre, static_cast<float>(d[x])});
  }
}

struct Active {
  int segment;  // index into the segments under construction
  float last_x;
  int last_y;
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

  std::vector<std::uint8_t> d(width), mask(width, 0);
  std::vector<Peak> peaks;
  peaks.reserve(width / 2);
  std::vector<StripeSegment> building;
  std::vector<Active> active, next;
  std::vector<int> claimed;  // for each peak of the row: the active segment it continues
  std::vector<StripeSegment> done;
  std::vector<float> best_distance;  // per active segment: its nearest peak's distance ...
  std::vector<int> best_peak;        // ... and that peak
  std::vector<std::uint8_t> continued;

  // Hysteresis, as in Canny's edge linking: a segment grows through peaks above the threshold
  // but is kept only if one of them reaches strong_factor times it; chains of noise peaks
  // rarely do.
  const float strong = static_cast<float>(options.strong_factor * result.threshold_dn);
  auto finish = [&](int index) {
    StripeSegment& s = building[index];
    if (s.length() >= options.min_length &&
        *std::max_element(s.peak.begin(), s.peak.end()) >= strong) {
      done.push_back(std::move(s));
    }
    s = StripeSegment{};
  };

  for (int y = 0; y < height; ++y) {
    DifferenceRow(stripes[y], ambient.empty() ? nullptr : ambient[y], width, d.data());
    FindPeaks(d.data(), stripes[y], width, options.prominence_radius, threshold, mask, peaks);
    result.peaks += static_cast<int>(peaks.size());

    // Each peak to the nearest active segment within reach; both lists are sorted by x.
    claimed.assign(peaks.size(), -1);
    best_distance.assign(active.size(), 1e30f);
    best_peak.assign(active.size(), -1);
    std::size_t a = 0;
    for (std::size_t p = 0; p < peaks.size(); ++p) {
      while (a < active.size() && active[a].last_x < peaks[p].x - options.max_step_px) ++a;
      float nearest = static_cast<float>(options.max_step_px);
      int chosen = -1;
      for (std::size_t k = a;
           k < active.size() && active[k].last_x <= peaks[p].x + options.max_step_px; ++k) {
        const float distance = std::abs(active[k].last_x - peaks[p].x);
        if (distance <= nearest) {
          nearest = distance;
          chosen = static_cast<int>(k);
        }
      }
      if (chosen < 0) continue;
      claimed[p] = chosen;
      if (nearest < best_distance[chosen]) {
        best_distance[chosen] = nearest;
        best_peak[chosen] = static_cast<int>(p);
      }
    }
    next.clear();
    continued.assign(active.size(), 0);
    for (std::size_t p = 0; p < peaks.size(); ++p) {
      const int k = claimed[p];
      if (k >= 0 && best_peak[k] == static_cast<int>(p)) {
        // Continue segment k, filling a gap by linear interpolation.
        Active& act = active[k];
        StripeSegment& s = building[act.segment];
        for (int gap_y = act.last_y + 1; gap_y < y; ++gap_y) {
          const float t =
              static_cast<float>(gap_y - act.last_y) / static_cast<float>(y - act.last_y);
          s.x.push_back(act.last_x + t * (peaks[p].x - act.last_x));
          s.peak.push_back(0.0f);
        }
        s.x.push_back(peaks[p].x);
        s.peak.push_back(peaks[p].height);
        continued[k] = 1;
        next.push_back({act.segment, peaks[p].x, y});
      } else {
        // A new segment (a peak that lost its segment to a nearer peak starts one too).
        StripeSegment s;
        s.y_first = y;
        s.x = {peaks[p].x};
        s.peak = {peaks[p].height};
        building.push_back(std::move(s));
        next.push_back({static_cast<int>(building.size()) - 1, peaks[p].x, y});
      }
    }
    // Segments not continued survive a gap of max_gap_rows, then end.
    for (std::size_t k = 0; k < active.size(); ++k) {
      if (continued[k]) continue;
      if (y - active[k].last_y <= options.max_gap_rows) {
        next.push_back(active[k]);
      } else {
        finish(active[k].segment);
      }
    }
    std::sort(next.begin(), next.end(),
              [](const Active& l, const Active& r) { return l.last_x < r.last_x; });
    active.swap(next);
  }
  for (const Active& act : active) finish(act.segment);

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
