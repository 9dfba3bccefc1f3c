// The rows of a rectified pair through the reprojection matrix Q four at a time (see
// triangulate.cpp); this file alone is compiled with -mavx2 and runs only where the CPU has AVX2.
// Each coordinate of h = Q (x, y, d, 1) is summed in the order of the scalar loop (with fused
// multiply-adds exactly where that loop has them, when the build targets a CPU with FMA), and
// divided by w, so the points are the scalar loop's, bit for bit.
#include <immintrin.h>

#include <cstdint>

namespace stereo::triangulate_internal {

int ReprojectRowsAvx2(const double* Q, const float* lx, const float* rx, int y0, int n,
                      double* out) {
  // Q is column-major: Q(i, j) = Q[i + 4 j].
  __m256d q[4][4];
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) q[i][j] = _mm256_set1_pd(Q[i + 4 * j]);
  }
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    const __m256d x = _mm256_cvtps_pd(_mm_loadu_ps(lx + k));
    const __m256d y =
        _mm256_cvtepi32_pd(_mm_add_epi32(_mm_set1_epi32(y0 + k), _mm_setr_epi32(0, 1, 2, 3)));
    const __m256d d = _mm256_sub_pd(x, _mm256_cvtps_pd(_mm_loadu_ps(rx + k)));
    auto h = [&](int i) {
#if defined(__FMA__)
      return _mm256_add_pd(
          _mm256_fmadd_pd(q[i][2], d, _mm256_fmadd_pd(q[i][1], y, _mm256_mul_pd(q[i][0], x))),
          q[i][3]);
#else
      return _mm256_add_pd(
          _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(q[i][0], x), _mm256_mul_pd(q[i][1], y)),
                        _mm256_mul_pd(q[i][2], d)),
          q[i][3]);
#endif
    };
    const __m256d w = h(3);
    alignas(32) double c[3][4];
    _mm256_store_pd(c[0], _mm256_div_pd(h(0), w));
    _mm256_store_pd(c[1], _mm256_div_pd(h(1), w));
    _mm256_store_pd(c[2], _mm256_div_pd(h(2), w));
    for (int p = 0; p < 4; ++p) {
      double* X = out + 3 * (k + p);
      X[0] = c[0][p];
      X[1] = c[1][p];
      X[2] = c[2][p];
    }
  }
  return k;
}

}  // namespace stereo::triangulate_internal
