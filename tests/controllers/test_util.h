// Helpers shared by the controller tests: seeded random matrices and the paper's game.
#pragma once
#include <random>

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

// Section III-A of the paper (math.md "Paper parameters").
inline Game paper_game(double Rr = 5e-4, double qrr_pos = 1.0) {
  Plant p{Mat::Constant(1, 1, 10.0), Mat::Constant(1, 1, 25.0), Mat::Zero(1, 1)};
  Weights w;
  w.Qhh = Vec2(1.0, 1e-4).asDiagonal();
  w.Qhr = Mat::Zero(2, 2);
  w.Qrh = Mat::Zero(2, 2);
  w.Qrr = Vec2(qrr_pos, 1e-4).asDiagonal();
  w.Rh = Mat::Constant(1, 1, 5e-4);
  w.Rr = Mat::Constant(1, 1, Rr);
  return make_game(p, w, Vec2(1.0, 0.0), Vec2(0.5, 0.0));
}

}  // namespace phrisim::test
