// The row scan with 32 pixels at a time; this file alone is compiled with -mavx2 and runs only
// where SelectScanRow has found AVX2.
#include <immintrin.h>

#include <algorithm>

#include "stripe_scan.hpp"

namespace stereo::stripe_scan {

int ScanRowAvx2(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
                std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs) {
  auto load = [](const std::uint8_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  };
  int x = 0;
  if (ambient == nullptr) {
    std::copy(stripes, stripes + width, d);
  } else {
    // The last block overlaps the one before it.
    for (; x < width && width >= 32; x += 32) {
      x = std::min(x, width - 32);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(d + x),
                          _mm256_subs_epu8(load(stripes + x), load(ambient + x)));
    }
    for (; x < width; ++x) d[x] = static_cast<std::uint8_t>(std::max(stripes[x] - ambient[x], 0));
  }
  const int lo = std::max(1, radius), hi = width - std::max(1, radius);
  int count = 0;
  x = lo;
  const __m256i t = _mm256_set1_epi8(static_cast<char>(threshold));
  const __m256i zero = _mm256_setzero_si256();
  auto block = [&](int at) {
    const __m256i c = load(d + at);
    const __m256i base = _mm256_min_epu8(load(d + at - radius), load(d + at + radius));
    const __m256i short_of = _mm256_or_si256(_mm256_subs_epu8(t, _mm256_subs_epu8(c, base)),
                                             _mm256_subs_epu8(load(d + at + 1), c));
    const auto ok =
        static_cast<std::uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(short_of, zero)));
    const auto flat = static_cast<std::uint32_t>(
        _mm256_movemask_epi8(_mm256_cmpeq_epi8(_mm256_subs_epu8(c, load(d + at - 1)), zero)));
    return std::uint64_t{ok & ~flat};
  };
  if (hi - lo >= 32) {
    for (; x + 32 <= hi; x += 32) count = AppendBits(block(x), x, xs, count);
    // The last pixels: a block ending at hi, without the pixels already scanned.
    if (x < hi) count = AppendBits(BitsFrom(block(hi - 32), hi - 32, x), hi - 32, xs, count);
    return count;
  }
  return ScanScalar(d, x, hi, radius, threshold, xs, count);
}

}  // namespace stereo::stripe_scan
