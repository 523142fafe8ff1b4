// Helpers shared by the controller tests: seeded random matrices and the paper's game.
#pragma once
#include <random>
#include "support/games.h"

#include "controllers/game.h"

namespace phrisim::test {

// A 2-vector.
inline Vec Vec2(double a, double b) {
  Vec v(2);
  v << a, b;
  return v;
}

inline Mat random_matrix(std::mt19937& rng, Eigen::Index r, Eigen::Index c) {
  std::normal_distribution<double> nd(0.0, 1.0);
  Mat M(r, c);
  for (Eigen::Index j = 0; j < c; ++j)
    for (Eigen::Index i = 0; i < r; ++i) M(i, j) = nd(rng);
  return M;
}

// Full symmetric positive definite with eigenvalues spread over [lo, lo + spread].
inline Mat random_spd(std::mt19937& rng, Eigen::Index n, double lo = 0.5) {
  const Mat X = random_matrix(rng, n, n);
  return X * X.transpose() / static_cast<double>(n) + lo * Mat::Identity(n, n);
}

using support::paper_game;  // one copy, in tests/support/games.h

}  // namespace phrisim::test
