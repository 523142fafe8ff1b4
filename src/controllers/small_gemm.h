// C = A B for the small dense products of the CARE solvers (n <= 64), with an AVX2/FMA kernel
// chosen at run time. Eigen picks its SIMD width when it is compiled, and our portable build
// gives it SSE2; a -mavx2 build of Eigen code next to the portable one would break the
// one-definition rule (both instantiate the same templates), so the wide kernel is a plain
// loop over raw column-major arrays, compiled for AVX2/FMA with a function target attribute,
// and used only when the CPU reports both (__builtin_cpu_supports).
#pragma once
#include "common/types.h"

namespace phrisim {

// C = A * B (C resized; must not alias A or B). The AVX2 kernel rounds differently from
// Eigen's (fused multiply-adds), so results may differ in the last bits between machines.
void small_product(const Eigen::Ref<const Mat>& A, const Eigen::Ref<const Mat>& B, Mat& C);

// True when small_product uses the AVX2/FMA kernel on this CPU for matrices up to 64 x 64;
// PHRISIM_NO_AVX2=1 in the environment turns it off (for comparisons and benchmarks).
bool small_product_uses_avx2();

// True when the AVX2/FMA kernels (small_product, small_solve_in_place) are used for n x n
// matrices: the CPU has them, they are not turned off, and 4 <= n <= 64. Callers that want
// results bit-identical to the portable path keep their Eigen code otherwise.
bool small_kernels_apply(Eigen::Index n);

// X := M^-1 X by Gauss-Jordan elimination with partial pivoting (one pass over [M | X], no
// separate LU and inverse), M destroyed. False on an exactly zero or non-finite pivot. Without
// the kernel: Eigen's partial-pivoting LU.
bool small_solve_in_place(Eigen::Ref<Mat> M, Eigen::Ref<Mat> X);

}  // namespace phrisim
