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

// C(0:4RV, 0:JN) = A(0:4RV, :) B(:, 0:JN) for one block of at most 4 RV rows (the last vector
// masked to `rows`), held in registers; each entry is summed over p in order with one fused
// multiply-add per term, so the block height does not change any result bit.
template <int RV, int JN, bool Tail>
__attribute__((target("avx2,fma"))) void block(long rows, long k, const double* A, long lda,
                                               const double* B, long ldb, double* C, long ldc) {
  // Only the last vector can be partial; full ones use plain loads (no mask registers).
  const __m256i mk = lanes(rows - 4 * (RV - 1));
  __m256d c[RV][JN];
  for (int v = 0; v < RV; ++v)
    for (int j = 0; j < JN; ++j) c[v][j] = _mm256_setzero_pd();
#pragma GCC unroll 4
  for (long p = 0; p < k; ++p) {
    const double* a = A + p * lda;
    __m256d av[RV];
    for (int v = 0; v < RV; ++v)
      av[v] =
          (Tail && v == RV - 1) ? _mm256_maskload_pd(a + 4 * v, mk) : _mm256_loadu_pd(a + 4 * v);
#pragma GCC unroll 4
    for (int j = 0; j < JN; ++j) {
      const __m256d b = _mm256_broadcast_sd(B + p + j * ldb);
      for (int v = 0; v < RV; ++v) c[v][j] = _mm256_fmadd_pd(av[v], b, c[v][j]);
    }
  }
  for (int v = 0; v < RV; ++v)
    for (int j = 0; j < JN; ++j) {
      if (Tail && v == RV - 1)
        _mm256_maskstore_pd(C + 4 * v + j * ldc, mk, c[v][j]);
      else
        _mm256_storeu_pd(C + 4 * v + j * ldc, c[v][j]);
    }
}

// All columns of C for one block of rows: four at a time, then the tail.
template <int RV, bool Tail>
__attribute__((target("avx2,fma"))) void row_block(long rows, long n, long k, const double* A,
                                                   long lda, const double* B, long ldb, double* C,
                                                   long ldc) {
  long j = 0;
  for (; j + 4 <= n; j += 4)
    block<RV, 4, Tail>(rows, k, A, lda, B + j * ldb, ldb, C + j * ldc, ldc);
  const double* Bj = B + j * ldb;
  double* Cj = C + j * ldc;
  switch (n - j) {
    case 3:
      block<RV, 3, Tail>(rows, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    case 2:
      block<RV, 2, Tail>(rows, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    case 1:
      block<RV, 1, Tail>(rows, k, A, lda, Bj, ldb, Cj, ldc);
      break;
    default:
      break;
  }
}

template <int RV>
__attribute__((target("avx2,fma"))) void rows_of(long rows, long n, long k, const double* A,
                                                 long lda, const double* B, long ldb, double* C,
                                                 long ldc) {
  if (rows == 4 * RV)
    row_block<RV, false>(rows, n, k, A, lda, B, ldb, C, ldc);
  else
    row_block<RV, true>(rows, n, k, A, lda, B, ldb, C, ldc);
}

// Row blocks of eight, except that 9-12 remaining rows go in one block of three vectors (a
// 12-state problem then needs no masked lanes: 12 accumulators + 3 + 1 of the 16 registers).
__attribute__((target("avx2,fma"))) void product_avx2(long m, long n, long k, const double* A,
                                                      long lda, const double* B, long ldb,
                                                      double* C, long ldc) {
  for (long i = 0; i < m;) {
    const long rem = m - i;
    if (rem > 8 && rem <= 12) {
      rows_of<3>(rem, n, k, A + i, lda, B, ldb, C + i, ldc);
      i += rem;
    } else {
      rows_of<2>(std::min<long>(rem, 8), n, k, A + i, lda, B, ldb, C + i, ldc);
      i += 8;
    }
  }
}

// One Gauss-Jordan elimination step on a column c of [M | X] (n <= 4 V rows, column-major):
// c -= a c_k / pivot, then c_k = c_k / pivot; a (the pivot column, a_k = 0, so the pivot row is
// only rescaled) stays in V registers for all columns.
template <int V>
__attribute__((target("avx2,fma"))) inline void eliminate(const __m256d* a, const __m256i* mk,
                                                          long k, double inv, double* c) {
  const double s = c[k] * inv;
  const __m256d sv = _mm256_set1_pd(s);
  for (int v = 0; v < V; ++v)
    _mm256_maskstore_pd(c + 4 * v, mk[v],
                        _mm256_fnmadd_pd(a[v], sv, _mm256_maskload_pd(c + 4 * v, mk[v])));
  c[k] = s;
}

// X := M^-1 X with partial (row) pivoting, M overwritten; false on a zero or non-finite pivot.
template <int V>
__attribute__((target("avx2,fma"))) bool gauss_jordan(long n, double* M, long ldm, long nx,
                                                      double* X, long ldx) {
  __m256i mk[V];
  for (int v = 0; v < V; ++v) mk[v] = lanes(std::min<long>(4, n - 4 * v));
  alignas(32) double col[4 * V];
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
    for (long i = 0; i < n; ++i) col[i] = M[i + k * ldm];
    col[k] = 0;
    __m256d a[V];
    for (int v = 0; v < V; ++v) a[v] = _mm256_maskload_pd(col + 4 * v, mk[v]);
    const double inv = 1.0 / piv;
    for (long j = k + 1; j < n; ++j) eliminate<V>(a, mk, k, inv, M + j * ldm);
    for (long j = 0; j < nx; ++j) eliminate<V>(a, mk, k, inv, X + j * ldx);
  }
  return true;
}

// Up to 16 rows the pivot column stays in registers; beyond (up to 64) the same code, with the
// compiler spilling it.
__attribute__((target("avx2,fma"))) bool gauss_jordan_avx2(long n, double* M, long ldm, long nx,
                                                           double* X, long ldx) {
  if (n <= 4) return gauss_jordan<1>(n, M, ldm, nx, X, ldx);
  if (n <= 8) return gauss_jordan<2>(n, M, ldm, nx, X, ldx);
  if (n <= 12) return gauss_jordan<3>(n, M, ldm, nx, X, ldx);
  if (n <= 16) return gauss_jordan<4>(n, M, ldm, nx, X, ldx);
  return gauss_jordan<16>(n, M, ldm, nx, X, ldx);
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
