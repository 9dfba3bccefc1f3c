#include "stripe_scan.hpp"

#include <algorithm>
#include <opencv2/core/hal/intrin.hpp>

namespace stereo::stripe_scan {

int ScanRowPortable(const std::uint8_t* stripes, const std::uint8_t* ambient, int width, int radius,
                    std::uint8_t threshold, std::uint8_t* d_out, std::int32_t* xs) {
  int x = 0;
  const std::uint8_t* d = d_out;
  if (ambient == nullptr) {
    d = stripes;  // read in place
    if (d_out != nullptr) std::copy(stripes, stripes + width, d_out);
  } else {
#if CV_SIMD128
    // u8 subtraction saturates at 0; the last block overlaps the one before it.
    for (; x < width && width >= 16; x += 16) {
      x = std::min(x, width - 16);
      cv::v_store(d_out + x, cv::v_load(stripes + x) - cv::v_load(ambient + x));
    }
#endif
    for (; x < width; ++x) {
      d_out[x] = static_cast<std::uint8_t>(std::max(stripes[x] - ambient[x], 0));
    }
  }
  const int lo = std::max(1, radius), hi = width - std::max(1, radius);
  int count = 0;
  x = lo;
#if CV_SIMD128
  // c - base >= threshold (which implies c >= threshold) and c >= d[x + 1]: both saturating
  // differences below are then zero; c > d[x - 1]: c - d[x - 1] is not.
  const cv::v_uint8x16 t = cv::v_setall_u8(threshold), zero = cv::v_setzero_u8();
  auto block = [&](int at) {
    const cv::v_uint8x16 c = cv::v_load(d + at);
    const cv::v_uint8x16 base = cv::v_min(cv::v_load(d + at - radius), cv::v_load(d + at + radius));
    const cv::v_uint8x16 short_of = (t - (c - base)) | (cv::v_load(d + at + 1) - c);
    const auto ok = static_cast<std::uint32_t>(cv::v_signmask(short_of == zero));
    const auto flat =
        static_cast<std::uint32_t>(cv::v_signmask((c - cv::v_load(d + at - 1)) == zero));
    return std::uint64_t{ok & ~flat};
  };
  if (hi - lo >= 16) {
    for (; x + 16 <= hi; x += 16) count = AppendBits(block(x), x, xs, count);
    // The last pixels: a block ending at hi, without the pixels already scanned.
    if (x < hi) count = AppendBits(BitsFrom(block(hi - 16), hi - 16, x), hi - 16, xs, count);
    return count;
  }
#endif
  return ScanScalar(d, x, hi, radius, threshold, xs, count);
}

void AverageRowPortable(const std::uint8_t* a, const std::uint8_t* b, const std::uint8_t* c,
                        int width, std::uint8_t* out) {
  int x = 0;
#if CV_SIMD128
  const cv::v_uint16x8 one = cv::v_setall_u16(1), magic = cv::v_setall_u16(0xAAAB);
  for (; x + 16 <= width; x += 16) {
    cv::v_uint16x8 a0, a1, b0, b1, c0, c1;
    cv::v_expand(cv::v_load(a + x), a0, a1);
    cv::v_expand(cv::v_load(b + x), b0, b1);
    cv::v_expand(cv::v_load(c + x), c0, c1);
    const cv::v_uint16x8 low = cv::v_mul_hi(a0 + b0 + c0 + one, magic) >> 1;
    const cv::v_uint16x8 high = cv::v_mul_hi(a1 + b1 + c1 + one, magic) >> 1;
    cv::v_store(out + x, cv::v_pack(low, high));
  }
#endif
  for (; x < width; ++x) out[x] = static_cast<std::uint8_t>((a[x] + b[x] + c[x] + 1) / 3);
}

AverageRowFunction SelectAverageRow() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &AverageRowAvx2;
#endif
  return &AverageRowPortable;
}

SmallStepsFunction SelectSmallSteps() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &SmallStepsAvx2;
#endif
  return nullptr;
}

TransposeFunction SelectTranspose() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &TransposeAvx2;
#endif
  return nullptr;
}

ScanRowFunction SelectScanSparseRow() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &ScanSparseRowAvx2;
#endif
  return &ScanRowPortable;
}

ScanRowFunction SelectScanRow() {
#if defined(HMI_STRIPE_SCAN_AVX2)
  if (__builtin_cpu_supports("avx2")) return &ScanRowAvx2;
#endif
  return &ScanRowPortable;
}

}  // namespace stereo::stripe_scan
