// The row scan with 32 pixels at a time; this file alone is compiled with -mavx2 and runs only
// where SelectScanRow has found AVX2.
#include <immintrin.h>

#include <algorithm>
#include <utility>

#include "stripe_scan.hpp"

namespace stereo::stripe_scan {

namespace {

// kSparse: the bits of two blocks listed together (see ScanSparseRowAvx2).
template <bool kSparse>
int ScanRow(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
            std::uint8_t threshold, std::uint8_t* d_out, std::int32_t* xs) {
  auto load = [](const std::uint8_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  };
  int x = 0;
  const std::uint8_t* d = d_out;
  if (ambient == nullptr) {
    d = stripes;  // read in place
    if (d_out != nullptr) std::copy(stripes, stripes + width, d_out);
  } else {
    // The last block overlaps the one before it.
    for (; x < width && width >= 32; x += 32) {
      x = std::min(x, width - 32);
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(d_out + x),
                          _mm256_subs_epu8(load(stripes + x), load(ambient + x)));
    }
    for (; x < width; ++x) {
      d_out[x] = static_cast<std::uint8_t>(std::max(stripes[x] - ambient[x], 0));
    }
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
    if constexpr (kSparse) {
      for (; x + 64 <= hi; x += 64) {
        count = AppendBits(block(x) | block(x + 32) << 32, x, xs, count);
      }
    }
    for (; x + 32 <= hi; x += 32) count = AppendBits(block(x), x, xs, count);
    // The last pixels: a block ending at hi, without the pixels already scanned.
    if (x < hi) count = AppendBits(BitsFrom(block(hi - 32), hi - 32, x), hi - 32, xs, count);
    return count;
  }
  return ScanScalar(d, x, hi, radius, threshold, xs, count);
}

}  // namespace

int ScanRowAvx2(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
                std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs) {
  return ScanRow<false>(stripes, ambient, width, radius, threshold, d, xs);
}

int ScanSparseRowAvx2(const std::uint8_t* stripes, const std::uint8_t* ambient, int width,
                      int radius, std::uint8_t threshold, std::uint8_t* d, std::int32_t* xs) {
  return ScanRow<true>(stripes, ambient, width, radius, threshold, d, xs);
}

}  // namespace stereo::stripe_scan

namespace stereo::stripe_scan {

// 32 differences at a time: the signed differences in 16 bits (bytes unpacked against zero; the
// order of the values does not matter for counting), packed back to bytes with saturation, and
// counted for each small value in byte lanes that are summed into the totals once a row.
std::int64_t SmallStepsAvx2(const std::uint8_t* stripes, std::size_t stripes_step,
                            const std::uint8_t* ambient, std::size_t ambient_step, int width,
                            int height, int row_step, std::int64_t* counts) {
  auto load = [](const std::uint8_t* p) {
    return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p));
  };
  const __m256i zero = _mm256_setzero_si256();
  __m256i totals[kSmallSteps];
  for (auto& t : totals) t = zero;
  std::int64_t tail[kSmallSteps] = {};
  std::int64_t differences = 0;
  for (int y = 0; y < height; y += row_step) {
    const std::uint8_t* s = stripes + static_cast<std::size_t>(y) * stripes_step;
    const std::uint8_t* a =
        ambient ? ambient + static_cast<std::size_t>(y) * ambient_step : nullptr;
    __m256i lanes[kSmallSteps];
    for (auto& l : lanes) l = zero;
    // |e[at + 1 + j] - e[at + j]| in byte j, for j < 32.
    auto steps = [&](int at) {
      const __m256i s0 = load(s + at), s1 = load(s + at + 1);
      __m256i e0_lo = _mm256_unpacklo_epi8(s0, zero), e0_hi = _mm256_unpackhi_epi8(s0, zero);
      __m256i e1_lo = _mm256_unpacklo_epi8(s1, zero), e1_hi = _mm256_unpackhi_epi8(s1, zero);
      if (a) {
        const __m256i a0 = load(a + at), a1 = load(a + at + 1);
        e0_lo = _mm256_sub_epi16(e0_lo, _mm256_unpacklo_epi8(a0, zero));
        e0_hi = _mm256_sub_epi16(e0_hi, _mm256_unpackhi_epi8(a0, zero));
        e1_lo = _mm256_sub_epi16(e1_lo, _mm256_unpacklo_epi8(a1, zero));
        e1_hi = _mm256_sub_epi16(e1_hi, _mm256_unpackhi_epi8(a1, zero));
      }
      return _mm256_packus_epi16(_mm256_abs_epi16(_mm256_sub_epi16(e1_lo, e0_lo)),
                                 _mm256_abs_epi16(_mm256_sub_epi16(e1_hi, e0_hi)));
    };
    auto count = [&](__m256i v) {
      for (int t = 0; t < kSmallSteps; ++t) {
        lanes[t] =
            _mm256_sub_epi8(lanes[t], _mm256_cmpeq_epi8(v, _mm256_set1_epi8(static_cast<char>(t))));
      }
    };
    auto flush = [&] {
      for (int t = 0; t < kSmallSteps; ++t) {
        totals[t] = _mm256_add_epi64(totals[t], _mm256_sad_epu8(lanes[t], zero));
        lanes[t] = zero;
      }
    };
    // A byte lane counts at most one difference a block: summed before 255 blocks.
    int x = 0, blocks = 0;
    for (; x + 33 <= width; x += 32) {
      count(steps(x));
      if (++blocks == 255) flush(), blocks = 0;
    }
    if (width >= 33 && x + 1 < width) {
      // The last differences: the block that ends at the row's end, its lanes before x set to
      // 255 (counted already; 255 is no small value).
      const int at = width - 33;
      const __m256i lane =
          _mm256_setr_epi8(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20,
                           21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31);
      const __m256i counted = _mm256_cmpgt_epi8(_mm256_set1_epi8(static_cast<char>(x - at)), lane);
      count(_mm256_or_si256(steps(at), counted));
      x = width - 1;
    }
    flush();
    for (; x + 1 < width; ++x) {
      const int e0 = s[x] - (a ? a[x] : 0), e1 = s[x + 1] - (a ? a[x + 1] : 0);
      const int v = e1 > e0 ? e1 - e0 : e0 - e1;
      if (v < kSmallSteps) ++tail[v];
    }
    differences += width - 1;
  }
  for (int t = 0; t < kSmallSteps; ++t) {
    alignas(32) std::int64_t sum[4];
    _mm256_store_si256(reinterpret_cast<__m256i*>(sum), totals[t]);
    counts[t] = sum[0] + sum[1] + sum[2] + sum[3] + tail[t];
  }
  return differences;
}

}  // namespace stereo::stripe_scan

namespace stereo::stripe_scan {

// Blocks of 16 x 16 pixels, transposed in registers by four rounds of interleaving (bytes, then
// pairs, quadruples and octets of rows); the pixels of a partial block at the right or bottom
// edge one at a time.
void TransposeAvx2(const std::uint8_t* src, std::size_t src_step, int rows, int cols,
                   std::uint8_t* dst, std::size_t dst_step) {
  const int full_rows = rows / 16 * 16, full_cols = cols / 16 * 16;
  for (int y0 = 0; y0 < full_rows; y0 += 16) {
    for (int x0 = 0; x0 < full_cols; x0 += 16) {
      __m128i r[16];
      for (int i = 0; i < 16; ++i) {
        r[i] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(
            src + static_cast<std::size_t>(y0 + i) * src_step + x0));
      }
      // a[2k]: columns 0..7 of rows 2k, 2k + 1 (a 16-bit unit a column); a[2k + 1]: 8..15.
      __m128i a[16];
      for (int k = 0; k < 8; ++k) {
        a[2 * k] = _mm_unpacklo_epi8(r[2 * k], r[2 * k + 1]);
        a[2 * k + 1] = _mm_unpackhi_epi8(r[2 * k], r[2 * k + 1]);
      }
      // b[4g + q]: columns 4q .. 4q + 3 of rows 4g .. 4g + 3 (a 32-bit unit a column).
      __m128i b[16];
      for (int g = 0; g < 4; ++g) {
        b[4 * g + 0] = _mm_unpacklo_epi16(a[4 * g], a[4 * g + 2]);
        b[4 * g + 1] = _mm_unpackhi_epi16(a[4 * g], a[4 * g + 2]);
        b[4 * g + 2] = _mm_unpacklo_epi16(a[4 * g + 1], a[4 * g + 3]);
        b[4 * g + 3] = _mm_unpackhi_epi16(a[4 * g + 1], a[4 * g + 3]);
      }
      // c[8h + m]: columns 2m, 2m + 1 of rows 8h .. 8h + 7 (a 64-bit unit a column).
      __m128i c[16];
      for (int h = 0; h < 2; ++h) {
        for (int q = 0; q < 4; ++q) {
          c[8 * h + 2 * q] = _mm_unpacklo_epi32(b[8 * h + q], b[8 * h + 4 + q]);
          c[8 * h + 2 * q + 1] = _mm_unpackhi_epi32(b[8 * h + q], b[8 * h + 4 + q]);
        }
      }
      for (int m = 0; m < 8; ++m) {
        std::uint8_t* out = dst + static_cast<std::size_t>(x0 + 2 * m) * dst_step + y0;
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_unpacklo_epi64(c[m], c[8 + m]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(out + dst_step),
                         _mm_unpackhi_epi64(c[m], c[8 + m]));
      }
    }
  }
  for (int y = 0; y < rows; ++y) {
    const std::uint8_t* row = src + static_cast<std::size_t>(y) * src_step;
    for (int x = y < full_rows ? full_cols : 0; x < cols; ++x) {
      dst[static_cast<std::size_t>(x) * dst_step + y] = row[x];
    }
  }
}

}  // namespace stereo::stripe_scan

namespace stereo::stripe_scan {

// 32 pixels at a time, widened to 16 bits; the last block overlaps the one before it (each output
// depends on its own column only).
void AverageRowAvx2(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c, int width,
                    std::uint8_t* out) {
  if (width < 32) {
    AverageRowPortable(a, b, c, width, out);
    return;
  }
  const __m256i one = _mm256_set1_epi16(1);
  const __m256i magic = _mm256_set1_epi16(static_cast<short>(0xAAAB));
  auto widen = [](const std::uint8_t* p, int at) {
    return std::pair{
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + at))),
        _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p + at + 16)))};
  };
  for (int x = 0; x < width; x += 32) {
    x = std::min(x, width - 32);
    const auto [a0, a1] = widen(a, x);
    const auto [b0, b1] = widen(b, x);
    const auto [c0, c1] = widen(c, x);
    const __m256i s0 = _mm256_add_epi16(_mm256_add_epi16(a0, b0), _mm256_add_epi16(c0, one));
    const __m256i s1 = _mm256_add_epi16(_mm256_add_epi16(a1, b1), _mm256_add_epi16(c1, one));
    const __m256i q0 = _mm256_srli_epi16(_mm256_mulhi_epu16(s0, magic), 1);
    const __m256i q1 = _mm256_srli_epi16(_mm256_mulhi_epu16(s1, magic), 1);
    // The pack works within 128-bit lanes: put the quadwords back in order.
    const __m256i packed = _mm256_permute4x64_epi64(_mm256_packus_epi16(q0, q1), 0xD8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + x), packed);
    if (x == width - 32) break;
  }
}

}  // namespace stereo::stripe_scan
