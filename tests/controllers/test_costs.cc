// Costs: instantaneous rates by hand, and the exact quadratic integral against closed forms.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "controllers/care.h"
#include "controllers/costs.h"
#include "test_util.h"

namespace phrisim {
namespace {

using test::random_matrix;
using test::random_spd;

TEST(Costs, RatesFollowEquationsFiveAndSix) {
  Game g = test::paper_game();
  g.w.Qhr = test::Vec2(2.0, 0.0).asDiagonal();
  g.w.Qrh = test::Vec2(0.0, 3.0).asDiagonal();
  const Vec z = test::Vec2(0.8, 0.1);
  const Vec uh = Vec::Constant(1, 2.0), ur = Vec::Constant(1, -3.0);
  // ref_h = [1, 0], ref_r = [0.5, 0].
  const double jh = (1 * 0.2 * 0.2 + 1e-4 * 0.01) + (2 * 0.3 * 0.3) + 5e-4 * 4;
  const double jr = (3 * 0.01) + (1 * 0.3 * 0.3 + 1e-4 * 0.01) + 5e-4 * 9;
  EXPECT_NEAR(cost_rate_h(g, z, uh), jh, 1e-15);
  EXPECT_NEAR(cost_rate_r(g, z, ur), jr, 1e-15);
}

TEST(Costs, QuadraticIntegralMatchesLyapunovClosedForm) {
  std::mt19937 rng(17);
  for (int n : {1, 2, 4, 12}) {
    const Mat F = random_matrix(rng, n, n) - 2.5 * std::sqrt(n) * Mat::Identity(n, n);
    const Mat S = random_spd(rng, n);
    // int_0^inf e^{F's} S e^{Fs} ds = X with F'X + XF + S = 0.
    const Mat X = solve_lyapunov(F, S).X;
    // Finite horizon: int_0^h = X - e^{F'h} X e^{Fh}.
    for (double h : {0.01, 0.3, 2.0}) {
      const Mat E = (F * h).exp();
      const Mat W_exact = X - E.transpose() * X * E;
      const Mat W = quadratic_integral(F, S, h);
      EXPECT_LE((W - W_exact).norm(), 1e-10 * W_exact.norm()) << "n=" << n << " h=" << h;
      EXPECT_EQ((W - W.transpose()).norm(), 0.0);
    }
    const Mat W_long = quadratic_integral(F, S, 40.0);
    EXPECT_LE((W_long - X).norm(), 1e-10 * X.norm()) << n;
  }
}

TEST(Costs, QuadraticIntegralMatchesFineSimpson) {
  std::mt19937 rng(23);
  const int n = 4;
  const Mat F = random_matrix(rng, n, n);  // not necessarily stable: no Lyapunov shortcut
  const Mat S = random_spd(rng, n);
  const double h = 1.5;
  const int steps = 2000;  // even
  const double dt = h / steps;
  const Mat Phi_dt = (F * dt).exp();
  Mat Phi = Mat::Identity(n, n);
  Mat sum = Mat::Zero(n, n);
  for (int k = 0; k <= steps; ++k) {
    const double wgt = (k == 0 || k == steps) ? 1 : (k % 2 ? 4 : 2);
    sum += wgt * Phi.transpose() * S * Phi;
    Phi = Phi * Phi_dt;
  }
  const Mat W_simpson = sum * dt / 3;
  const Mat W = quadratic_integral(F, S, h);
  EXPECT_LE((W - W_simpson).norm(), 1e-9 * W.norm());
  EXPECT_EQ(quadratic_integral(F, S, 0.0).norm(), 0.0);
  EXPECT_THROW(quadratic_integral(F, S, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace phrisim
