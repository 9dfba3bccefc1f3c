// The thin-object pass's count of points within a band of a line (segmentation_thin.cpp), four
// points at a time; this file alone is compiled with -mavx2 and runs only where the CPU has AVX2.
// Each distance is the scalar loop's, normal_x (x - cx) + normal_y (y - cy) with a product and
// a sum in that order, so the count is the scalar loop's exactly.
#include <immintrin.h>

#include <bit>
#include <cmath>

#include "segmentation_internal.hpp"

namespace stereo::segmentation_internal {

int CountInBandAvx2(const double* x, const double* y, int n, const Eigen::Vector2d& point,
                    const Eigen::Vector2d& normal, double band) {
  const __m256d cx = _mm256_set1_pd(point.x()), cy = _mm256_set1_pd(point.y());
  const __m256d nx = _mm256_set1_pd(normal.x()), ny = _mm256_set1_pd(normal.y());
  const __m256d limit = _mm256_set1_pd(band), sign = _mm256_set1_pd(-0.0);
  int count = 0, k = 0;
  for (; k + 4 <= n; k += 4) {
    const __m256d dx = _mm256_sub_pd(_mm256_loadu_pd(x + k), cx);
    const __m256d dy = _mm256_sub_pd(_mm256_loadu_pd(y + k), cy);
    const __m256d v = _mm256_add_pd(_mm256_mul_pd(nx, dx), _mm256_mul_pd(ny, dy));
    const __m256d inside = _mm256_cmp_pd(_mm256_andnot_pd(sign, v), limit, _CMP_LE_OQ);
    count += std::popcount(static_cast<unsigned>(_mm256_movemask_pd(inside)));
  }
  for (; k < n; ++k) {
    const double v = normal.x() * (x[k] - point.x()) + normal.y() * (y[k] - point.y());
    count += std::abs(v) <= band ? 1 : 0;
  }
  return count;
}

}  // namespace stereo::segmentation_internal
