// The row scan of stripe extraction: the difference row d = max(stripes - ambient, 0) and the
// candidate peak pixels of that row (see stereo/stripes.hpp for the rule). One portable version
// (OpenCV's 128-bit universal intrinsics) and, on x86-64, one with AVX2 for CPUs that have it,
// chosen once at run time; both give the same candidates.
#pragma once

#include <cstddef>
#include <cstdint>

namespace stereo::stripe_scan {

// Writes d[0 .. width) and the candidates' x, increasing, into `xs` (room for width + 1
// entries); returns how many. A candidate x in [max(1, radius), width - max(1, radius)) rises above
// d[x - 1], is not below d[x + 1], and stands `threshold` above min(d[x - radius], d[x + radius]).
// `ambient` may be null, and then `d` too: d is the stripe row itself, which is read in place.
using ScanRowFunction = int (*)(const std::uint8_t* stripes, const std::uint8_t* ambient, int width,
                                int radius, std::uint8_t threshold, std::uint8_t* d,
                                std::int32_t* xs);

int ScanRowPortable(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
                    std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs);
#if defined(HMI_STRIPE_SCAN_AVX2)
int ScanRowAvx2(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
                std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs);
// The same candidates, the bits of 64 pixels listed at a time: fewer instructions where a row
// holds fewer than about one candidate in 32 pixels (the ambient images' ridges), more branches
// where it holds more (the stripes).
int ScanSparseRowAvx2(const std::uint8_t* stripes, const std::uint8_t* ambient, int width,
                      int radius, std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs);
#endif

// The fastest version this CPU runs, for rows of stripes and for sparse rows.
ScanRowFunction SelectScanRow();
ScanRowFunction SelectScanSparseRow();

// The noise estimate's histogram of |e[x + 1] - e[x]| over rows 0, row_step, 2 row_step, ... of
// the signed difference e = stripes - ambient (or stripes alone, `ambient` null; steps are bytes
// per row): counts[v] for v < kSmallSteps, and the number of differences, returned. Null where
// the CPU has no vector version (the caller then counts every value itself).
constexpr int kSmallSteps = 8;
using SmallStepsFunction = std::int64_t (*)(const std::uint8_t* stripes, std::size_t stripes_step,
                                            const std::uint8_t* ambient, std::size_t ambient_step,
                                            int width, int height, int row_step,
                                            std::int64_t* counts);
#if defined(HMI_STRIPE_SCAN_AVX2)
std::int64_t SmallStepsAvx2(const std::uint8_t* stripes, std::size_t stripes_step,
                            const std::uint8_t* ambient, std::size_t ambient_step, int width,
                            int height, int row_step, std::int64_t* counts);
#endif
SmallStepsFunction SelectSmallSteps();

// The transpose of a rows x cols 8-bit image (steps are bytes per row): dst row x is src column
// x, for the cross ridges (stereo/perception.hpp). Null where the CPU has no vector version (the
// caller then uses cv::transpose, which gives the same bytes).
using TransposeFunction = void (*)(const std::uint8_t* src, std::size_t src_step, int rows,
                                   int cols, std::uint8_t* dst, std::size_t dst_step);
#if defined(HMI_STRIPE_SCAN_AVX2)
void TransposeAvx2(const std::uint8_t* src, std::size_t src_step, int rows, int cols,
                   std::uint8_t* dst, std::size_t dst_step);
#endif
TransposeFunction SelectTranspose();

// One row of the ambient images' 3-row average (AverageThreeRows, stereo/perception.hpp):
// out[x] = (a[x] + b[x] + c[x] + 1) / 3, computed as (s * 0xAAAB) >> 17, which is exact for every
// 16-bit s. Both versions give the same bytes.
using AverageRowFunction = void (*)(const std::uint8_t* a, const std::uint8_t* b,
                                    const std::uint8_t* c, int width, std::uint8_t* out);
void AverageRowPortable(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c,
                        int width, std::uint8_t* out);
#if defined(HMI_STRIPE_SCAN_AVX2)
void AverageRowAvx2(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c, int width,
                    std::uint8_t* out);
#endif
AverageRowFunction SelectAverageRow();

// The scalar rule for x in [from, to), for rows too short for one vector.
inline int ScanScalar(const std::uint8_t* d, int from, int to, int radius, std::uint8_t threshold,
                      std::int32_t* xs, int count) {
  for (int x = from; x < to; ++x) {
    const int c = d[x];
    const int base = d[x - radius] < d[x + radius] ? d[x - radius] : d[x + radius];
    if (c >= threshold && c - base >= threshold && c > d[x - 1] && c >= d[x + 1]) xs[count++] = x;
  }
  return count;
}

// Appends x + i for every set bit i of `bits`; the first two without a branch on their count
// (most blocks of 16 or 32 pixels hold zero, one or two stripe peaks, and most blocks of 64
// pixels of a sparse row at most two). `xs` needs room for one entry more than it receives.
inline int AppendBits(std::uint64_t bits, int x, std::int32_t* xs, int count) {
  constexpr std::uint64_t kSentinel = std::uint64_t{1} << 63;
  xs[count] = x + __builtin_ctzll(bits | kSentinel);
  count += bits != 0;
  bits &= bits - 1;
  xs[count] = x + __builtin_ctzll(bits | kSentinel);
  count += bits != 0;
  bits &= bits - 1;
  for (; bits != 0; bits &= bits - 1) xs[count++] = x + __builtin_ctzll(bits);
  return count;
}

// The bits of a block starting at `start` for pixels at or after `from` (from - start in [0, 32]).
inline std::uint64_t BitsFrom(std::uint64_t bits, int start, int from) {
  return bits & (~std::uint64_t{0} << (from - start));
}

}  // namespace stereo::stripe_scan
