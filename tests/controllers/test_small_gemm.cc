// small_product against Eigen's own product (a second implementation) on every shape the
// kernel's blocking treats differently: row tails of 1-7 in the eight-row blocks, column tails
// of 1-3 in the four-column blocks, an empty inner dimension, strided blocks, and sizes on
// both sides of the kernel's limits.
#include <gtest/gtest.h>

#include <cstdlib>
#include <random>

#include "controllers/small_gemm.h"

namespace phrisim {
namespace {

Mat random_matrix(Eigen::Index r, Eigen::Index c, std::mt19937& rng) {
  std::normal_distribution<double> nd;
  Mat M(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) M(i, j) = nd(rng);
  return M;
}

TEST(SmallProduct, EqualsEigenOnEveryBlockingShape) {
  std::mt19937 rng(7);
  for (int m : {1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 16, 17, 24, 64, 65})
    for (int n : {1, 2, 3, 4, 5, 7, 12, 65})
      for (int k : {0, 1, 3, 12, 64}) {
        const Mat A = random_matrix(m, k, rng), B = random_matrix(k, n, rng);
        Mat C;
        small_product(A, B, C);
        const Mat ref = A * B;
        ASSERT_EQ(C.rows(), m);
        ASSERT_EQ(C.cols(), n);
        // Each entry is a k-term dot product: rounding differs (fused multiply-adds), by at
        // most a few ulps of the sum of |terms|.
        const Mat bound = (A.cwiseAbs() * B.cwiseAbs()).array() * (4.0 * (k + 1) * 1.1e-16);
        EXPECT_TRUE(((C - ref).cwiseAbs().array() <= bound.array()).all())
            << m << "x" << k << " * " << k << "x" << n;
      }
}

TEST(SmallProduct, ReadsStridedBlocksAndTransposes) {
  std::mt19937 rng(8);
  const Mat big = random_matrix(20, 30, rng);
  const Mat Bm = random_matrix(20, 12, rng);
  Mat C;
  small_product(big.block(3, 5, 12, 9).transpose(), Bm.middleRows(2, 12), C);
  const Mat ref = big.block(3, 5, 12, 9).transpose() * Bm.middleRows(2, 12);
  EXPECT_LE((C - ref).cwiseAbs().maxCoeff(), 1e-13);
}

// small_solve_in_place against Eigen's LU solve (a second implementation) on every register
// blocking of the Gauss-Jordan kernel (1-4 vectors of rows, and beyond 16 rows), with a row
// permutation forced (zero leading pivot) and on a singular matrix.
TEST(SmallSolve, EqualsLuSolveAndRejectsSingular) {
  std::mt19937 rng(9);
  for (int n : {1, 2, 3, 4, 5, 7, 8, 9, 12, 13, 16, 17, 24, 64})
    for (int nx : {1, 5, 24}) {
      Mat M = random_matrix(n, n, rng) + 2.0 * Mat::Identity(n, n);
      if (n > 1) M(0, 0) = 0;  // the first pivot must come from another row
      const Mat X = random_matrix(n, nx, rng);
      const Mat ref = M.partialPivLu().solve(X);
      Mat Mw = M, Xw = X;
      ASSERT_TRUE(small_solve_in_place(Mw, Xw)) << n;
      const double cond = M.norm() * M.inverse().norm();
      EXPECT_LE((Xw - ref).norm(), 1e-14 * cond * (1 + ref.norm())) << n << " x " << nx;
      EXPECT_LE((M * Xw - X).norm(), 1e-13 * M.norm() * Xw.norm() + 1e-14) << n;
    }
  Mat S = random_matrix(12, 12, rng);
  S.col(5) = S.col(2);  // exactly singular: elimination meets an exactly zero pivot
  S.col(5).setZero();
  Mat X = random_matrix(12, 3, rng);
  EXPECT_FALSE(small_solve_in_place(S, X));
}

TEST(SmallProduct, ReportsItsKernel) {
  // Not a speed check: on an x86-64 CPU with AVX2 and FMA the wide kernel must be the one used
  // (else the CARE benchmark measures the portable path without saying so).
#if defined(__x86_64__) && defined(__GNUC__)
  __builtin_cpu_init();
  const bool cpu = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  const char* off = std::getenv("PHRISIM_NO_AVX2");
  if (!(off && *off && *off != '0')) {
    EXPECT_EQ(small_product_uses_avx2(), cpu);
  }
#else
  EXPECT_FALSE(small_product_uses_avx2());
#endif
}

}  // namespace
}  // namespace phrisim
