// SymmetricProduct::sweep (symmetric_product.hpp): inline, the finish step is the caller's.
#pragma once

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <cstddef>

namespace bfsim::detail {

template <class Finish>
void SymmetricProduct::sweep(const double* x, double* acc, Finish&& finish) const {
  const int* outer = outer_.data();
  const int* col = col_.data();
  const double* up = upper_.data();
  const double* dg = diag_.data();
  if (block_ == 1) {
    for (Eigen::Index i = 0; i < blocks_; ++i) {
      const double xi = x[i];
      double t = acc[i] + dg[i] * xi;
      for (int k = outer[i]; k < outer[i + 1]; ++k) {
        const std::size_t j = static_cast<std::size_t>(col[k]);
        t += up[k] * x[j];
        acc[j] += up[k] * xi;
      }
      acc[i] = 0;
      finish(i, &t);
    }
    return;
  }
  // D = 2. Block (i, j) = [c0 c1] by columns; row i gets c0 x_j0 + c1 x_j1, column j's rows the
  // transpose's (c0[0], c1[0]) x_i0 + (c0[1], c1[1]) x_i1, each term added in column order.
  for (Eigen::Index i = 0; i < blocks_; ++i) {
    const double* xi = x + 2 * i;
    const double* d = dg + 4 * i;
#if defined(__SSE2__)
    const __m128d xi0 = _mm_set1_pd(xi[0]), xi1 = _mm_set1_pd(xi[1]);
    __m128d t = _mm_loadu_pd(acc + 2 * i);
    t = _mm_add_pd(t, _mm_mul_pd(_mm_loadu_pd(d), xi0));
    t = _mm_add_pd(t, _mm_mul_pd(_mm_loadu_pd(d + 2), xi1));
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const double* a = up + 4 * static_cast<std::size_t>(k);
      const std::size_t j = 2 * static_cast<std::size_t>(col[k]);
      const __m128d c0 = _mm_loadu_pd(a), c1 = _mm_loadu_pd(a + 2);
      t = _mm_add_pd(t, _mm_mul_pd(c0, _mm_set1_pd(x[j])));
      t = _mm_add_pd(t, _mm_mul_pd(c1, _mm_set1_pd(x[j + 1])));
      __m128d yj = _mm_loadu_pd(acc + j);
      yj = _mm_add_pd(yj, _mm_mul_pd(_mm_unpacklo_pd(c0, c1), xi0));
      yj = _mm_add_pd(yj, _mm_mul_pd(_mm_unpackhi_pd(c0, c1), xi1));
      _mm_storeu_pd(acc + j, yj);
    }
    double out[2];
    _mm_storeu_pd(out, t);
#else
    double out[2] = {acc[2 * i] + d[0] * xi[0], acc[2 * i + 1] + d[1] * xi[0]};
    out[0] += d[2] * xi[1];
    out[1] += d[3] * xi[1];
    for (int k = outer[i]; k < outer[i + 1]; ++k) {
      const double* a = up + 4 * static_cast<std::size_t>(k);
      const std::size_t j = 2 * static_cast<std::size_t>(col[k]);
      out[0] += a[0] * x[j];
      out[1] += a[1] * x[j];
      out[0] += a[2] * x[j + 1];
      out[1] += a[3] * x[j + 1];
      acc[j] += a[0] * xi[0];
      acc[j + 1] += a[2] * xi[0];
      acc[j] += a[1] * xi[1];
      acc[j + 1] += a[3] * xi[1];
    }
#endif
    acc[2 * i] = 0;
    acc[2 * i + 1] = 0;
    finish(i, out);
  }
}

}  // namespace bfsim::detail
