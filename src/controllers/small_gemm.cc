#include "controllers/small_gemm.h"

#include <algorithm>
#include <cmath>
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

// Columns c of [M | X] (n rows, column-major) get c -= a c_k / pivot, then c_k = c_k / pivot:
// one elimination step of Gauss-Jordan, a[k] set to zero so the pivot row is only rescaled.
__attribute__((target("avx2,fma"))) inline void eliminate_column(long n, const double* a, long k,
                                                                 double inv, double* c) {
  const double s = c[k] * inv;
  const __m256d sv = _mm256_set1_pd(s);
  long i = 0;
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(c + i, _mm256_fnmadd_pd(_mm256_loadu_pd(a + i), sv, _mm256_loadu_pd(c + i)));
  if (i < n) {
    const __m256i m = lanes(n - i);
    const __m256d ci = _mm256_maskload_pd(c + i, m);
    _mm256_maskstore_pd(c + i, m, _mm256_fnmadd_pd(_mm256_maskload_pd(a + i, m), sv, ci));
  }
  c[k] = s;
}

__attribute__((target("avx2,fma"))) bool gauss_jordan_avx2(long n, double* M, long ldm, long nx,
                                                           double* X, long ldx) {
  double a[kMaxKernelSize];
  for (long k = 0; k < n; ++k) {
    long p = k;
    for (long i = k + 1; i < n; ++i)
      if (std::abs(M[i + k * ldm]) > std::abs(M[p + k * ldm])) p = i;
    const double piv = M[p + k * ldm];
    if (!(piv != 0) || !std::isfinite(piv)) return false;
    if (p != k) {
      for (long j = k; j < n; ++j) std::swap(M[k + j * ldm], M[p + j * ldm]);
      for (long j = 0; j < nx; ++j) std::swap(X[k + j * ldx], X[p + j * ldx]);
    }
    for (long i = 0; i < n; ++i) a[i] = M[i + k * ldm];
    a[k] = 0;
    const double inv = 1.0 / piv;
    for (long j = k + 1; j < n; ++j) eliminate_column(n, a, k, inv, M + j * ldm);
    for (long j = 0; j < nx; ++j) eliminate_column(n, a, k, inv, X + j * ldx);
  }
  return true;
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

bool small_kernels_apply(Eigen::Index n) {
  return small_product_uses_avx2() && n >= 4 && n <= kMaxKernelSize;
}

bool small_solve_in_place(Eigen::Ref<Mat> M, Eigen::Ref<Mat> X) {
#ifdef PHRISIM_AVX2_KERNEL
  if (small_kernels_apply(M.rows()) && M.cols() == M.rows() && X.rows() == M.rows())
    return gauss_jordan_avx2(M.rows(), M.data(), M.outerStride(), X.cols(), X.data(),
                             X.outerStride());
#endif
  const Eigen::PartialPivLU<Mat> lu(M);
  if (!(std::abs(lu.determinant()) > 0)) return false;
  X = lu.solve(Mat(X));
  return X.allFinite();
}

}  // namespace phrisim
