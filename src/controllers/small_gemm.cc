#include "controllers/small_gemm.h"

#include <algorithm>
#include <cstdlib>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define PHRISIM_AVX2_KERNEL 1
#endif

namespace phrisim {
namespace {

constexpr Eigen::Index kMaxKernelSize = 64;

#ifdef PHRISIM_AVX2_KERNEL
// Lanes 0 .. rows - 1 of a 4-lane mask (rows <= 0: none). Masked-off lanes are neither read nor
// written, so the row tails need no padding.
__attribute__((target("avx2,fma"))) inline __m256i lanes(long rows) {
  return _mm256_cmpgt_epi64(_mm256_set1_epi64x(rows), _mm256_set_epi64x(3, 2, 1, 0));
}

// C(:, 0:JN) = A B(:, 0:JN): eight rows of C at a time in registers; each entry is summed over
// p in order with one fused multiply-add per term.
template <int JN>
__attribute__((target("avx2,fma"))) void columns(long m, long k, const double* A, long lda,
                                                 const double* B, long ldb, double* C, long ldc) {
  for (long i = 0; i < m; i += 8) {
    const __m256i m0 = lanes(std::min<long>(4, m - i));
    const __m256i m1 = lanes(std::min<long>(4, m - i - 4));
    __m256d c0[JN], c1[JN];
    for (int j = 0; j < JN; ++j) c0[j] = c1[j] = _mm256_setzero_pd();
#pragma GCC unroll 4
    for (long p = 0; p < k; ++p) {
      const double* a = A + i + p * lda;
      const __m256d a0 = _mm256_maskload_pd(a, m0);
      const __m256d a1 = _mm256_maskload_pd(a + 4, m1);
#pragma GCC unroll 4
      for (int j = 0; j < JN; ++j) {
        const __m256d b = _mm256_broadcast_sd(B + p + j * ldb);
        c0[j] = _mm256_fmadd_pd(a0, b, c0[j]);
        c1[j] = _mm256_fmadd_pd(a1, b, c1[j]);
      }
    }
    for (int j = 0; j < JN; ++j) {
      _mm256_maskstore_pd(C + i + j * ldc, m0, c0[j]);
      _mm256_maskstore_pd(C + i + 4 + j * ldc, m1, c1[j]);
    }
  }
}

__attribute__((target("avx2,fma"))) void product_avx2(long m, long n, long k, const double* A,
                                                      long lda, const double* B, long ldb,
                                                      double* C, long ldc) {
  long j = 0;
  for (; j + 4 <= n; j += 4) columns<4>(m, k, A, lda, B + j * ldb, ldb, C + j * ldc, ldc);
  const double* Bj = B + j * ldb;
  double* Cj = C + j * ldc;
  switch (n - j) {
    case 3:
      columns<3>(m, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    case 2:
      columns<2>(m, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    case 1:
      columns<1>(m, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    default:
      break;
  }
}
#endif

bool detect_avx2() {
#ifdef PHRISIM_AVX2_KERNEL
  if (const char* off = std::getenv("PHRISIM_NO_AVX2"); off && *off && *off != '0') return false;
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}

}  // namespace

bool small_product_uses_avx2() {
  static const bool avx2 = detect_avx2();
  return avx2;
}

void small_product(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B, Mat& C) {
  C.resize(A.rows(), B.cols());
#ifdef PHRISIM_AVX2_KERNEL
  // Below four rows a vector is mostly masked lanes: Eigen's kernel is as fast.
  if (small_product_uses_avx2() && A.rows() >= 4 && A.rows() <= kMaxKernelSize &&
      A.cols() <= kMaxKernelSize && B.cols() <= kMaxKernelSize) {
    product_avx2(A.rows(), B.cols(), A.cols(), A.data(), A.outerStride(), B.data(), B.outerStride(),
                 C.data(), C.outerStride());
    return;
  }
#endif
  C.noalias() = A * B;
}

}  // namespace phrisim
