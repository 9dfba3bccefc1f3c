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
    // 64 pixels at a time: an ambient image's row holds a few peaks, mostly none in 64 pixels,
    // so that the branch past an empty pair of blocks is well predicted in both kinds of image.
    for (; x + 64 <= hi; x += 64) {
      const std::uint64_t bits = block(x) | (block(x + 32) << 32);
      if (bits != 0) count = AppendBits(bits, x, xs, count);
    }
    for (; x + 32 <= hi; x += 32) count = AppendBits(block(x), x, xs, count);
    // The last pixels: a block ending at hi, without the pixels already scanned.
    if (x < hi) count = AppendBits(BitsFrom(block(hi - 32), hi - 32, x), hi - 32, xs, count);
    return count;
  }
  return ScanScalar(d, x, hi, radius, threshold, xs, count);
}

}  // namespace stereo::stripe_scan

namespace stereo::stripe_scan {

// Eight candidates at a time (the last group padded with its last candidate): one 32-bit gather
// reads d[x - 1 .. x + 2], another the stripe pixel, three more the logarithms; the same float
// operations in the same order as ScalarCentres (no fused multiply-add: this file is compiled
// without -mfma), so the same bits. In a group with a plateau or a saturated pixel, or one that
// starts inside the previous peak's run, those lanes are PlateauCentre's and the candidates inside
// a run are dropped one by one; a group that reaches a row's ends goes through ScalarCentres.
int PeakCentresAvx2(const std::uint8_t* d, const std::uint8_t* raw, int width,
                    const std::int32_t* xs, int candidates, Peak* peaks) {
  const float* ln = LogTable();
  const __m256i byte = _mm256_set1_epi32(0xff), one = _mm256_set1_epi32(1),
                three = _mm256_set1_epi32(3), lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 half = _mm256_set1_ps(0.5f), two = _mm256_set1_ps(2.0f), low = _mm256_set1_ps(-0.5f);
  const bool raw_is_d = raw == d;
  int count = 0, last_end = -1;
  for (int k = 0; k < candidates; k += 8) {
    const int lanes = std::min(8, candidates - k);
    const int first = xs[k], last = xs[k + lanes - 1];
    if (first < 3 || last + 3 > width) {
      count = ScalarCentres(d, raw, width, xs, k, k + lanes, peaks, count, last_end);
      continue;
    }
    const __m256i valid = _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), lane);
    const __m256i x =
        _mm256_blendv_epi8(_mm256_set1_epi32(last), _mm256_maskload_epi32(xs + k, valid), valid);
    const __m256i around =
        _mm256_i32gather_epi32(reinterpret_cast<const int*>(d), _mm256_sub_epi32(x, one), 1);
    const __m256i left = _mm256_and_si256(around, byte);
    const __m256i centre = _mm256_and_si256(_mm256_srli_epi32(around, 8), byte);
    const __m256i right = _mm256_and_si256(_mm256_srli_epi32(around, 16), byte);
    const __m256i stripe =
        raw_is_d ? centre
                 : _mm256_srli_epi32(_mm256_i32gather_epi32(reinterpret_cast<const int*>(raw),
                                                            _mm256_sub_epi32(x, three), 1),
                                     24);
    const __m256i special =
        _mm256_or_si256(_mm256_cmpeq_epi32(right, centre), _mm256_cmpeq_epi32(stripe, byte));
    const int special_lanes = _mm256_movemask_ps(_mm256_castsi256_ps(special));
    const __m256 a = _mm256_i32gather_ps(ln, left, 4);
    const __m256 b = _mm256_i32gather_ps(ln, centre, 4);
    const __m256 e = _mm256_i32gather_ps(ln, right, 4);
    const __m256 offset = _mm256_div_ps(_mm256_mul_ps(half, _mm256_sub_ps(a, e)),
                                        _mm256_add_ps(_mm256_sub_ps(a, _mm256_mul_ps(two, b)), e));
    // std::clamp(offset, -0.5, 0.5): offset is never NaN here.
    const __m256 clamped = _mm256_min_ps(_mm256_max_ps(offset, low), half);
    const __m256 at = _mm256_add_ps(_mm256_cvtepi32_ps(x), clamped);
    const __m256 height = _mm256_cvtepi32_ps(centre);
    const __m256 lo = _mm256_unpacklo_ps(at, height), hi = _mm256_unpackhi_ps(at, height);
    const int saturated_lanes =
        _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(stripe, byte)));
    if ((saturated_lanes & ((1 << lanes) - 1)) == 0 && first > last_end) [[likely]] {
      // All eight written (peaks has room for eight past the candidates); `lanes` of them count.
      float* out = reinterpret_cast<float*>(peaks + count);
      _mm256_storeu_ps(out, _mm256_permute2f128_ps(lo, hi, 0x20));
      _mm256_storeu_ps(out + 8, _mm256_permute2f128_ps(lo, hi, 0x31));
      // A plateau's centre is PlateauCentre's; no candidate lies inside a plateau (each of its
      // pixels but the first has an equal left neighbour).
      last_end = last;
      for (int plateaus = special_lanes & ((1 << lanes) - 1); plateaus != 0;
           plateaus &= plateaus - 1) {
        const int i = __builtin_ctz(plateaus);
        peaks[count + i].x = PlateauCentre(d, raw, width, xs[k + i], last_end);
      }
      if (!((special_lanes >> (lanes - 1)) & 1)) last_end = last;
      count += lanes;
      continue;
    }
    // A saturated run: its centre is PlateauCentre's, and the candidates inside it are none.
    Peak group[8];
    float* out = reinterpret_cast<float*>(group);
    _mm256_storeu_ps(out, _mm256_permute2f128_ps(lo, hi, 0x20));
    _mm256_storeu_ps(out + 8, _mm256_permute2f128_ps(lo, hi, 0x31));
    for (int i = 0; i < lanes; ++i) {
      const int at_x = xs[k + i];
      if (at_x <= last_end) continue;
      int end = at_x;
      if ((special_lanes >> i) & 1) {
        peaks[count] = {PlateauCentre(d, raw, width, at_x, end), group[i].height};
      } else {
        peaks[count] = group[i];
      }
      ++count;
      last_end = end;
    }
  }
  return count;
}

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
    // A byte lane counts at most one difference a block: summed before 255 blocks.
    int x = 0, blocks = 0;
    for (; x + 33 <= width; x += 32) {
      const __m256i s0 = load(s + x), s1 = load(s + x + 1);
      __m256i e0_lo = _mm256_unpacklo_epi8(s0, zero), e0_hi = _mm256_unpackhi_epi8(s0, zero);
      __m256i e1_lo = _mm256_unpacklo_epi8(s1, zero), e1_hi = _mm256_unpackhi_epi8(s1, zero);
      if (a) {
        const __m256i a0 = load(a + x), a1 = load(a + x + 1);
        e0_lo = _mm256_sub_epi16(e0_lo, _mm256_unpacklo_epi8(a0, zero));
        e0_hi = _mm256_sub_epi16(e0_hi, _mm256_unpackhi_epi8(a0, zero));
        e1_lo = _mm256_sub_epi16(e1_lo, _mm256_unpacklo_epi8(a1, zero));
        e1_hi = _mm256_sub_epi16(e1_hi, _mm256_unpackhi_epi8(a1, zero));
      }
      const __m256i v = _mm256_packus_epi16(_mm256_abs_epi16(_mm256_sub_epi16(e1_lo, e0_lo)),
                                            _mm256_abs_epi16(_mm256_sub_epi16(e1_hi, e0_hi)));
      for (int t = 0; t < kSmallSteps; ++t) {
        lanes[t] =
            _mm256_sub_epi8(lanes[t], _mm256_cmpeq_epi8(v, _mm256_set1_epi8(static_cast<char>(t))));
      }
      if (++blocks == 255 || x + 65 > width) {
        for (int t = 0; t < kSmallSteps; ++t) {
          totals[t] = _mm256_add_epi64(totals[t], _mm256_sad_epu8(lanes[t], zero));
          lanes[t] = zero;
        }
        blocks = 0;
      }
    }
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
