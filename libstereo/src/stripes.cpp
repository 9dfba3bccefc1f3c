// Stripe extraction: a vectorised row scan for prominent local maxima of the difference image
// (stripe_scan.hpp), sub-pixel centres from a log-parabola, and linking across rows.
#include "stereo/stripes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>
#include <opencv2/core/hal/intrin.hpp>
#include <opencv2/imgproc.hpp>

#include "stripe_scan.hpp"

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

// Robust noise sigma of d from every 8th row, measured on the signed difference stripes -
// ambient (the clipped d would hide half the noise): for Gaussian noise the absolute difference
// of two neighbours has median 0.954 sigma sqrt(2); the sparse stripes barely move the median.
// The differences of a row are computed into a buffer first (the compiler vectorises that loop),
// then counted into four interleaved histograms, so that runs of equal values do not stall on
// one counter.
double NoiseSigma(const cv::Mat1b& stripes, const cv::Mat1b& ambient) {
  if (const stripe_scan::SmallStepsFunction small = stripe_scan::SelectSmallSteps()) {
    // The median is nearly always a small difference: counted for those values alone.
    std::int64_t counts[stripe_scan::kSmallSteps];
    const std::int64_t count =
        small(stripes.data, stripes.step, ambient.empty() ? nullptr : ambient.data,
              ambient.empty() ? 0 : ambient.step, stripes.cols, stripes.rows, 8, counts);
    std::int64_t seen = 0;
    for (int v = 0; v < stripe_scan::kSmallSteps; ++v) {
      seen += counts[v];
      if (2 * seen >= count) return (v + 0.5) / (0.954 * std::sqrt(2.0));
    }
  }
  std::array<std::array<std::int32_t, 512>, 4> histogram{};
  const int width = stripes.cols;
  std::vector<std::int16_t> signed_row(width);
  std::vector<std::uint16_t> step(width);
  std::int64_t count = 0;
  for (int y = 0; y < stripes.rows; y += 8) {
    const std::uint8_t* s = stripes[y];
    if (ambient.empty()) {
      for (int x = 0; x < width; ++x) signed_row[x] = s[x];
    } else {
      const std::uint8_t* a = ambient[y];
      for (int x = 0; x < width; ++x) signed_row[x] = static_cast<std::int16_t>(s[x] - a[x]);
    }
    const std::int16_t* d = signed_row.data();
    std::uint16_t* v = step.data();
    int i = 0;
#if CV_SIMD128
    for (; i + 9 <= width; i += 8) {  // |d[i + 1] - d[i]|, eight at a time (at most 510)
      cv::v_store(v + i, cv::v_abs(cv::v_load(d + i + 1) - cv::v_load(d + i)));
    }
#endif
    for (; i + 1 < width; ++i) v[i] = static_cast<std::uint16_t>(std::abs(d[i + 1] - d[i]));
    int x = 0;
    for (; x + 4 < width; x += 4) {
      ++histogram[0][v[x]];
      ++histogram[1][v[x + 1]];
      ++histogram[2][v[x + 2]];
      ++histogram[3][v[x + 3]];
    }
    for (; x + 1 < width; ++x) ++histogram[0][v[x]];
    count += width - 1;
  }
  std::int64_t seen = 0;
  for (int v = 0; v < 511; ++v) {
    seen += histogram[0][v] + histogram[1][v] + histogram[2][v] + histogram[3][v];
    if (2 * seen >= count) return (v + 0.5) / (0.954 * std::sqrt(2.0));
  }
  return 0.0;
}

// The sub-pixel centre of a peak at x0 that is a plateau (d[x0 + 1] == d[x0]) or saturated (see
// the header for the model); `end` is set to the last pixel of the plateau or saturated run. The
// common peak, one pixel above both neighbours, is handled inline in PeakCentres.
float PlateauCentre(const std::uint8_t* d, const std::uint8_t* raw, int width, int x0, int& end) {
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

// The sub-pixel centres of a row's candidate peaks (xs, increasing; see stripe_scan.hpp) into
// `peaks`; returns how many. A candidate inside the previous peak's plateau or saturated run is
// not a peak of its own. Not inlined into ExtractStripes, so that its loop keeps its state in
// registers.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
int PeakCentres(const std::uint8_t* d, const std::uint8_t* raw, int width, const std::int32_t* xs,
                int candidates, Peak* peaks) {
  const auto& ln = LogTable();
  int count = 0;
  int last_end = -1;
  for (int k = 0; k < candidates; ++k) {
    const int x = xs[k];
    if (x <= last_end) continue;
    const int c = d[x];
    int end = x;
    float centre;
    if (raw[x] == 255 || d[x + 1] == c) [[unlikely]] {
      centre = PlateauCentre(d, raw, width, x, end);
    } else {
      // d[x - 1] < c > d[x + 1], so the log-parabola's curvature is negative, at least
      // 2 ln(256 / 255) in size: the offset is finite, and the clamp to [-0.5, 0.5] is
      // std::clamp's, written in the form of the CPU's max and min (which differs from
      // std::clamp's for NaN only) so that it costs fewer instructions and branches.
      const float a = ln[d[x - 1]], b = ln[c], e = ln[d[x + 1]];
      const float offset = 0.5f * (a - e) / (a - 2.0f * b + e);
      const float at_least = offset > -0.5f ? offset : -0.5f;
      centre = static_cast<float>(x) + (at_least < 0.5f ? at_least : 0.5f);
    }
    last_end = end;
    peaks[count++] = {centre, static_cast<float>(c)};
  }
  return count;
}

// Rows of segments under construction live in chunks of kChunkRows rows from one pool, each
// chunk linking back to its segment's chunk before it: a segment's rows lie together, so that
// copying one out reads a few chunks instead of following a link per row, and a chunk is taken
// again as soon as its segment has ended, so that the pool stays small (and in cache) while an
// ambient image's noise starts and ends thousands of short chains.
constexpr int kChunkRows = 32;

struct RowRecord {
  float x;
  float peak;
};

// A growable buffer of trivially copyable elements that is never zero-filled: the extractor
// writes every element before it reads it.
template <typename T>
class Buffer {
 public:
  Buffer() = default;
  T* data() { return data_.get(); }
  const T& operator[](std::size_t i) const { return data_[i]; }
  // Makes room for `needed` elements, keeping the first `used`.
  void Reserve(std::size_t needed, std::size_t used) {
    if (needed <= capacity_) return;
    const std::size_t capacity = std::max(needed, 2 * capacity_);
    std::unique_ptr<T[]> grown(new T[capacity]);
    std::copy(data_.get(), data_.get() + used, grown.get());
    data_ = std::move(grown);
    capacity_ = capacity;
  }

 private:
  std::unique_ptr<T[]> data_;
  std::size_t capacity_ = 0;
};

// The chunk pool (see kChunkRows): rows, each chunk's link to the one before it (-1 at a
// segment's first), and the chunks free to take again.
struct ChunkPool {
  RowRecord* rows;
  int* previous;
  int* free;
  std::size_t count;       // chunks ever taken
  std::size_t free_count;  // of those, free again
};

// Gives back the chunks of a segment whose last chunk is `chunk`.
void FreeChunks(ChunkPool& pool, int chunk) {
  for (; chunk >= 0; chunk = pool.previous[chunk]) pool.free[pool.free_count++] = chunk;
}

// Copies a finished segment out of the chunks, and smooths its x (see the header).
class Finisher {
 public:
  // `prefix` is room for the smoothing's prefix sums, kept from one image to the next.
  Finisher(int smooth_rows, std::vector<double>& prefix)
      : smooth_rows_(smooth_rows), prefix_(prefix) {}

  // Copies out the segment of rows first_y .. last_y whose last chunk is `chunk`, and gives its
  // chunks back.
  void Finish(int first_y, int last_y, int chunk, ChunkPool& pool) {
    const int n = last_y - first_y + 1;
    StripeSegment segment;
    segment.y_first = first_y;
    segment.x.resize(n);
    segment.peak.resize(n);
    float* x = segment.x.data();
    float* peak = segment.peak.data();
    for (int from = (n - 1) / kChunkRows * kChunkRows; from >= 0; from -= kChunkRows) {
      const RowRecord* r = pool.rows + static_cast<std::size_t>(chunk) * kChunkRows;
      const int rows = std::min(kChunkRows, n - from);
      for (int i = 0; i < rows; ++i) {
        x[from + i] = r[i].x;
        peak[from + i] = r[i].peak;
      }
      pool.free[pool.free_count++] = chunk;
      chunk = pool.previous[chunk];
    }
    // Stripes are smooth curves: a moving average over 2 * smooth_rows + 1 rows (shrinking at
    // the ends) cuts the per-row noise of the centres by about its square root.
    if (smooth_rows_ > 0 && n > 2) {
      // Prefix sums (in double, so that a long segment's sum loses nothing): the mean of rows
      // i - half .. i + half is one difference. Every mean reads the sums only, so x is
      // overwritten in place.
      prefix_.resize(static_cast<std::size_t>(n) + 1);
      double* sum = prefix_.data();
      double running = 0.0;
      sum[0] = running;
      // (Unrolled: the sum is one chain of additions, so the loop's own instructions would be
      // a third of it.)
#pragma GCC unroll 4
      for (int i = 0; i < n; ++i) sum[i + 1] = running += x[i];
      const int k = smooth_rows_;
      auto mean = [sum](int i, int half) {
        return static_cast<float>((sum[i + half + 1] - sum[i - half]) / (2 * half + 1));
      };
      // Rows closer than k to an end average fewer rows; the rows between, 2 k + 1 each.
      const int head = std::min(k, n), tail = std::max(head, n - k);
      for (int i = 0; i < head; ++i) x[i] = mean(i, std::min({k, i, n - 1 - i}));
      const double rows = 2 * k + 1;
#pragma GCC unroll 4
      for (int i = head; i < tail; ++i) {
        x[i] = static_cast<float>((sum[i + k + 1] - sum[i - k]) / rows);
      }
      for (int i = tail; i < n; ++i) x[i] = mean(i, std::min({k, i, n - 1 - i}));
    }
    done_.push_back(std::move(segment));
  }

  std::vector<StripeSegment>& done() { return done_; }

 private:
  int smooth_rows_;
  std::vector<double>& prefix_;
  std::vector<StripeSegment> done_;
};

// A segment under construction, in the active list (sorted by x): its last x and row, first row,
// last chunk, and whether one of its peaks is strong (see ExtractStripes; the only use of its
// strongest peak), so that the walk over a row touches nothing else. 16 bytes, one vector move.
struct ActiveEntry {
  float x;
  int last_y;
  int first_y;
  int chunk_and_strong;  // 2 chunk + strong

  static int Pack(int chunk, bool strong) { return 2 * chunk + static_cast<int>(strong); }
  int chunk() const { return chunk_and_strong >> 1; }
  bool strong() const { return (chunk_and_strong & 1) != 0; }
};

// What one row's walk reads and writes (see ExtractStripes).
struct RowWalk {
  int y;
  const Peak* row;  // the row's peaks by x, and a +infinity sentinel
  std::size_t n;
  const ActiveEntry* active;  // by x, and two +infinity sentinels
  std::size_t active_count;
  ActiveEntry* next;   // the next active list
  ActiveEntry* ended;  // segments that end here (room for active_count + 1), for the caller
  float step;
  int max_gap;
  int min_length;  // a segment is kept when it is this long and one of its peaks is ...
  float strong;    // ... at least this (see ExtractStripes)
};

// One walk over the row's peaks and the active segments, both sorted by x: a peak continues
// the segment within max_step_px unless the next peak is nearer to that segment, or the next
// segment nearer to the peak. Segments passed over survive a gap of max_gap_rows, then end. The
// next active list comes out sorted by x, as both walks are; returns its length, and the number
// of segments ended in `ended_count`. The pool needs room for two chunks a peak. A function of
// its own (not inlined into ExtractStripes), so that its loop keeps its state in registers.
#if defined(__GNUC__) || defined(__clang__)
__attribute__((noinline))
#endif
std::size_t
LinkRow(const RowWalk& walk, ChunkPool& pool, std::size_t& ended_count) {
  const int y = walk.y, max_gap = walk.max_gap, min_length = walk.min_length;
  const float step = walk.step, strong = walk.strong;
  const ActiveEntry* a = walk.active;
  const ActiveEntry* const a_end = a + walk.active_count;
  ActiveEntry* out = walk.next;
  ActiveEntry* ended = walk.ended;
  RowRecord* const rows = pool.rows;
  int* const previous = pool.previous;
  int* const free = pool.free;
  std::size_t chunk_count = pool.count, free_count = pool.free_count;
  auto new_chunk = [&](int before) {
    const int id = free_count > 0 ? free[--free_count] : static_cast<int>(chunk_count++);
    previous[id] = before;
    return id;
  };
  // Row index i of a segment is record i % kChunkRows of its (i / kChunkRows)-th chunk.
  auto record = [rows](int chunk, int i) {
    return rows + static_cast<std::size_t>(chunk) * kChunkRows + (i & (kChunkRows - 1));
  };
  // A segment that ends and is not kept (most are short chains of noise peaks) gives its chunk
  // back at once when it has one; the others are the caller's.
  // Passes over segment a when `pass`, without a branch: whether it is passed over, and then
  // whether it survives its gap or ends (and so which list it goes to), follow no pattern that a
  // branch predictor could learn. Each of the three places is written, and the one that counts
  // advances. A segment that ends and is not kept (most are short chains of noise peaks) gives
  // its chunk back at once when it has one; the others are the caller's.
  const int short_span = std::min(min_length - 1, kChunkRows);
  auto pass_over_if = [&](bool pass) {
    const ActiveEntry& e = *a;
    const bool stays = y - e.last_y <= max_gap;
    const int span = e.last_y - e.first_y;
    // (& and |, not && and ||, which would branch.)
    const bool dropped = (!stays) & ((span < short_span) | ((span < kChunkRows) & (!e.strong())));
    // Whole entries copied (one vector move each), not field by field.
    std::memcpy(static_cast<void*>(out), a, sizeof(ActiveEntry));
    out += pass & stays;
    free[free_count] = e.chunk();
    free_count += pass & dropped;
    std::memcpy(static_cast<void*>(ended), a, sizeof(ActiveEntry));
    ended += pass & (!stays) & (!dropped);
    a += pass;
  };
  const Peak* const row_end = walk.row + walk.n;
  for (const Peak* peak = walk.row; peak != row_end; ++peak) {
    const float px = peak->x, height_dn = peak->height;
    // Segments left behind.
    const float reach = px - step;
    while (a->x < reach) pass_over_if(true);
    // The nearer of the next two segments (a sentinel is never nearer).
    float distance = std::abs(a->x - px);
    for (float d_next; (d_next = std::abs(a[1].x - px)) < distance; distance = d_next) {
      pass_over_if(true);
    }
    // Segment a is within reach, and the next peak is not nearer to it.
    if (distance <= step && !(std::abs(peak[1].x - a->x) < distance)) {
      // Continue segment a, filling a gap by linear interpolation.
      const ActiveEntry& e = *a++;
      int chunk = e.chunk();
      const int i = y - e.first_y;
      // Both rare, so tested with one branch: a gap to fill, and a row that starts a chunk.
      const bool gap = e.last_y + 1 < y;
      if (gap | (i % kChunkRows == 0)) [[unlikely]] {
        if (gap) {
          const float last_x = e.x;
          const int last_y = e.last_y;
          for (int gap_y = last_y + 1; gap_y < y; ++gap_y) {
            const float t = static_cast<float>(gap_y - last_y) / static_cast<float>(y - last_y);
            const int gap_i = gap_y - e.first_y;
            if (gap_i % kChunkRows == 0) chunk = new_chunk(chunk);
            *record(chunk, gap_i) = {last_x + t * (px - last_x), 0.0f};
          }
        }
        if (i % kChunkRows == 0) chunk = new_chunk(chunk);
      }
      *record(chunk, i) = {px, height_dn};
      *out++ = {px, y, e.first_y, ActiveEntry::Pack(chunk, e.strong() | (height_dn >= strong))};
    } else {
      // A new segment (also a peak whose segment goes to a nearer peak).
      const int chunk = new_chunk(-1);
      *record(chunk, 0) = {px, height_dn};
      *out++ = {px, y, y, ActiveEntry::Pack(chunk, height_dn >= strong)};
    }
  }
  while (a != a_end) pass_over_if(true);
  pool.count = chunk_count;
  pool.free_count = free_count;
  ended_count = static_cast<std::size_t>(ended - walk.ended);
  return static_cast<std::size_t>(out - walk.next);
}

// The extractor's working memory, kept from one image to the next on each thread: a frame
// extracts five images (both stripe images, three ambient ridge passes), and allocating the chunk
// pool and the row buffers afresh for each one let the C library give the memory back to the
// system and take it again, so that every image paid page faults for the pages it wrote,
// depending on the heap's state (in one program the cross-ridge pass took 0.68 ms, 46 faults a
// call, instead of 0.07 ms). It holds about 0.4 MB a thread for 640-pixel rows.
struct Scratch {
  std::vector<std::uint8_t> d;
  std::vector<std::int32_t> candidates;
  std::vector<Peak> peaks;
  Buffer<RowRecord> chunk_rows;
  Buffer<int> chunk_previous, free_chunks;
  Buffer<ActiveEntry> active, next, ended;
  std::vector<double> prefix;
};

// Grows `v` to at least `n` elements (never shrinks it, so that its memory is kept).
template <typename T>
T* AtLeast(std::vector<T>& v, std::size_t n) {
  if (v.size() < n) v.resize(n);
  return v.data();
}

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

  thread_local Scratch scratch;
  std::uint8_t* const d = AtLeast(scratch.d, static_cast<std::size_t>(width));
  std::int32_t* const candidates = AtLeast(scratch.candidates, static_cast<std::size_t>(width) + 2);
  // Rows scanned by the sparse version while the row before held fewer than one candidate in
  // 32 pixels (both give the same candidates).
  const stripe_scan::ScanRowFunction scan_row = stripe_scan::SelectScanRow();
  const stripe_scan::ScanRowFunction scan_sparse_row = stripe_scan::SelectScanSparseRow();
  int candidates_before = width;
  // Room for a row's peaks and one sentinel.
  const std::size_t peak_room = static_cast<std::size_t>(width) / 2 + 2;
  Peak* const peaks = AtLeast(scratch.peaks, peak_room);
  // The chunk pool: a chunk is taken for a peak that starts a segment, and for every
  // kChunkRows-th row of one, a filled gap's rows included (so at most two a peak).
  const std::size_t initial_chunks = 4 * peak_room;
  Buffer<RowRecord>& chunk_rows = scratch.chunk_rows;
  Buffer<int>&chunk_previous = scratch.chunk_previous, &free_chunks = scratch.free_chunks;
  chunk_rows.Reserve(initial_chunks * kChunkRows, 0);
  chunk_previous.Reserve(initial_chunks, 0);
  free_chunks.Reserve(initial_chunks, 0);
  ChunkPool pool{nullptr, nullptr, nullptr, 0, 0};
  // Active segments: those of the previous rows (at most all of max_gap_rows + 1 rows' peaks),
  // sorted by x, in an array that ends in two +infinity sentinels, so that the walk below needs
  // no bounds checks.
  constexpr float kFar = std::numeric_limits<float>::infinity();
  constexpr ActiveEntry kSentinel = {kFar, 0, 0, 0};
  Buffer<ActiveEntry>&active = scratch.active, &next = scratch.next, &ended = scratch.ended;
  active.Reserve(peak_room + 2, 0);
  next.Reserve(peak_room + 2, 0);
  ended.Reserve(peak_room, 0);
  active.data()[0] = active.data()[1] = kSentinel;
  std::size_t active_count = 0;
  Finisher finisher(options.smooth_rows, scratch.prefix);
  // Hysteresis, as in Canny's edge linking: a segment grows through peaks above the threshold
  // but is kept only if it is long enough and one of them reaches strong_factor times it; chains
  // of noise peaks rarely do.
  const auto strong = static_cast<float>(options.strong_factor * result.threshold_dn);
  auto keeps = [&](const ActiveEntry& e) {
    return e.last_y - e.first_y >= options.min_length - 1 && e.strong();
  };

  const auto step = static_cast<float>(options.max_step_px);
  const int max_gap = options.max_gap_rows;
  const bool has_ambient = !ambient.empty();
  // The walk's fixed fields; the others are set for each row.
  RowWalk walk{0,     peaks, 0, nullptr, 0, nullptr, nullptr, step, max_gap, options.min_length,
               strong};
  for (int y = 0; y < height; ++y) {
    // Without an ambient image d is the stripe row itself, read in place.
    const std::uint8_t* const ambient_row = has_ambient ? ambient[y] : nullptr;
    std::uint8_t* const d_row = ambient_row ? d : nullptr;
    const int candidate_count = (32 * candidates_before < width ? scan_sparse_row : scan_row)(
        stripes[y], ambient_row, width, options.prominence_radius, threshold, d_row, candidates);
    candidates_before = candidate_count;
    const int peak_count = PeakCentres(ambient_row ? d_row : stripes[y], stripes[y], width,
                                       candidates, candidate_count, peaks);
    result.peaks += peak_count;

    // Linking (LinkRow).
    const std::size_t n = static_cast<std::size_t>(peak_count);
    peaks[n] = {kFar, 0.0f};
    const std::size_t chunks_needed = pool.count + 2 * n;
    chunk_rows.Reserve(chunks_needed * kChunkRows, pool.count * kChunkRows);
    chunk_previous.Reserve(chunks_needed, pool.count);
    free_chunks.Reserve(chunks_needed, pool.free_count);
    pool.rows = chunk_rows.data();
    pool.previous = chunk_previous.data();
    pool.free = free_chunks.data();
    next.Reserve(active_count + n + 2, 0);
    ended.Reserve(active_count + 1, 0);
    std::size_t ended_count = 0;
    walk.y = y;
    walk.n = n;
    walk.active = active.data();
    walk.active_count = active_count;
    walk.next = next.data();
    walk.ended = ended.data();
    const std::size_t out = LinkRow(walk, pool, ended_count);
    // Ended segments are finished in the order they ended, if they are kept (see Keeps); their
    // chunks serve the next rows.
    for (std::size_t k = 0; k < ended_count; ++k) {
      const ActiveEntry& e = ended[k];
      if (keeps(e)) {
        finisher.Finish(e.first_y, e.last_y, e.chunk(), pool);
      } else {
        FreeChunks(pool, e.chunk());
      }
    }
    next.data()[out] = next.data()[out + 1] = kSentinel;
    std::swap(active, next);
    active_count = out;
  }
  for (std::size_t j = 0; j < active_count; ++j) {
    const ActiveEntry& e = active[j];
    if (keeps(e)) finisher.Finish(e.first_y, e.last_y, e.chunk(), pool);
  }

  std::vector<StripeSegment>& done = finisher.done();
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
