// Costs against closed forms: a Lyapunov integral for the LTI loop, fine quadrature for held
// efforts; settling time and overshoot against the step responses' formulas.
#include <gtest/gtest.h>

#include <cmath>
#include <unsupported/Eigen/MatrixFunctions>

#include "sim/metrics.h"

namespace phrisim {
namespace {

Game test_game(const Vec& ref) {
  Game g;
  g.A = (Mat(2, 2) << 0, 1, 0, -2.5).finished();
  g.Bh = (Mat(2, 1) << 0, 0.1).finished();
  g.Br = g.Bh;
  g.w.Qhh = Eigen::Vector2d(1, 1e-4).asDiagonal();
  g.w.Qrr = Eigen::Vector2d(2, 3e-4).asDiagonal();
  g.w.Qhr = Eigen::Vector2d(0.5, 0).asDiagonal();
  g.w.Qrh = Eigen::Vector2d(0.25, 1e-3).asDiagonal();
  g.w.Rh = Mat::Constant(1, 1, 5e-4);
  g.w.Rr = Mat::Constant(1, 1, 2e-3);
  g.ref_h = ref;
  g.ref_r = ref;
  return g;
}

// Lyapunov solution A'X + X A + Q = 0 by the Kronecker form (independent of the code).
Mat lyap(const Mat& A, const Mat& Q) {
  const int n = static_cast<int>(A.rows());
  const Mat I = Mat::Identity(n, n);
  Mat L = Mat::Zero(n * n, n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      L.block(i * n, j * n, n, n) += A(j, i) * I;  // (I kron A' + A' kron I)
      L.block(i * n, j * n, n, n) += (i == j ? 1.0 : 0.0) * A.transpose();
    }
  const Vec x = L.fullPivLu().solve(-Eigen::Map<const Vec>(Q.data(), n * n));
  return Eigen::Map<const Mat>(x.data(), n, n);
}

TEST(ClosedFormCosts, EqualTheLyapunovIntegralOnEveryWindow) {
  // Both players share the reference r and the gains drive z to r: with e = z - r the costs are
  // integrals of e'(Q + K'RK)e along e' = A_cl e.
  const Vec r = Eigen::Vector2d(0.7, 0);
  const Game g = test_game(r);
  ControllerGains k;
  k.K_r = (Mat(1, 2) << 30, 5).finished();
  k.s_r = r;
  const Mat K_h = (Mat(1, 2) << 40, 8).finished();
  const Mat Acl = g.A - g.Bh * K_h - g.Br * k.K_r;
  const Vec z0 = Eigen::Vector2d(-0.2, 0.4), e0 = z0 - r;
  const Mat Xh = lyap(Acl, g.w.Qhh + g.w.Qhr + K_h.transpose() * g.w.Rh * K_h);
  const Mat Xr = lyap(Acl, g.w.Qrh + g.w.Qrr + k.K_r.transpose() * g.w.Rr * k.K_r);
  const std::vector<double> T = {0.3, 1.7, 40};
  const auto costs = closed_form_costs(g, k, K_h, r, z0, T);
  ASSERT_EQ(costs.size(), 3u);
  for (size_t i = 0; i < T.size(); ++i) {
    const Mat E = (Acl * T[i]).exp();
    const double jh = e0.dot((Xh - E.transpose() * Xh * E) * e0);
    const double jr = e0.dot((Xr - E.transpose() * Xr * E) * e0);
    EXPECT_NEAR(costs[i].J_h / jh, 1.0, 1e-10) << "T = " << T[i];
    EXPECT_NEAR(costs[i].J_r / jr, 1.0, 1e-10) << "T = " << T[i];
  }
}

// Composite Simpson of the cost rate along the exact ZOH trajectory.
double simpson_cost(const Game& g, const Vec& z0, const Vec& uh, const Vec& ur, double h,
                    bool human) {
  const int N = 2000;
  double sum = 0;
  for (int i = 0; i <= N; ++i) {
    const double s = h * i / N;
    // z(s) = e^{As} z0 + int e^{A(s-x)} B u dx via the augmented exponential.
    Mat F = Mat::Zero(3, 3);
    F.topLeftCorner(2, 2) = g.A;
    F.topRightCorner(2, 1) = g.Bh * (uh + ur);
    Vec w(3);
    w << z0, 1;
    const Vec z = ((F * s).exp() * w).head(2);
    const Vec dzh = z - g.ref_h, dzr = z - g.ref_r;
    const double rate = human
                            ? dzh.dot(g.w.Qhh * dzh) + dzr.dot(g.w.Qhr * dzr) + uh.dot(g.w.Rh * uh)
                            : dzh.dot(g.w.Qrh * dzh) + dzr.dot(g.w.Qrr * dzr) + ur.dot(g.w.Rr * ur);
    sum += rate * (i == 0 || i == N ? 1 : (i % 2 ? 4 : 2));
  }
  return sum * h / N / 3;
}

TEST(StepCostIntegrator, IsExactForHeldEfforts) {
  Game g = test_game(Eigen::Vector2d(1, 0));
  g.ref_r = Eigen::Vector2d(0.5, 0);
  const double dt = 0.05;
  // Window 0.12 = two full steps and a partial one of 0.02 s.
  StepCostIntegrator integ(g, dt, {0.05, 0.12});
  const Vec z0 = Eigen::Vector2d(0.1, 0.2), uh = Vec::Constant(1, 4), ur = Vec::Constant(1, -1);
  integ.add_step(0, z0, uh, ur, uh);
  const auto w = integ.windows();
  EXPECT_NEAR(w[0].J_h / simpson_cost(g, z0, uh, ur, dt, true), 1, 1e-10);
  EXPECT_NEAR(w[0].J_r / simpson_cost(g, z0, uh, ur, dt, false), 1, 1e-10);
  EXPECT_DOUBLE_EQ(w[0].E_u, 0.0);
  // Steps 1 and 2 (partial: 0.02 s) of the second window, each from a new state.
  StepCostIntegrator part(g, dt, {0.12});
  part.add_step(2, z0, uh, ur, uh);
  EXPECT_NEAR(part.windows()[0].J_h / simpson_cost(g, z0, uh, ur, 0.02, true), 1, 1e-10);
  part.add_step(3, z0, uh, ur, uh);  // beyond the window: ignored
  EXPECT_NEAR(part.windows()[0].J_h / simpson_cost(g, z0, uh, ur, 0.02, true), 1, 1e-10);
}

TEST(StepCostIntegrator, EffortErrorIsNormalisedByThePeakNominal) {
  const Game g = test_game(Eigen::Vector2d(1, 0));
  StepCostIntegrator integ(g, 0.1, {0.2});
  const Vec z = Vec::Zero(2);
  integ.add_step(0, z, Vec::Constant(1, 3), Vec::Zero(1), Vec::Constant(1, 2));  // |du| = 1
  integ.add_step(1, z, Vec::Constant(1, 4), Vec::Zero(1), Vec::Constant(1, 4));  // |du| = 0
  // (1 * 0.1) / max|u_n| = 0.1 / 4
  EXPECT_DOUBLE_EQ(integ.windows()[0].E_u, 0.025);
  EXPECT_DOUBLE_EQ(integ.E_u_total(), 0.025);
}

TEST(SettlingAndOvershoot, FirstOrderStep) {
  // x = 1 - e^{-t}: leaves the 2 % band for the last time at t = ln 50 (final value ~1).
  const double dt = 1e-4;
  std::vector<double> x;
  for (int i = 0; i <= 400000; ++i) x.push_back(1 - std::exp(-i * dt));
  double ts, os;
  settling_and_overshoot(x, 1, dt, ts, os);
  EXPECT_NEAR(ts, std::log(50.0), 2e-4);
  EXPECT_DOUBLE_EQ(os, 0.0);
}

TEST(SettlingAndOvershoot, UnderdampedStepOvershoot) {
  const double zeta = 0.3, wn = 5, wd = wn * std::sqrt(1 - zeta * zeta), dt = 1e-4;
  std::vector<double> x;
  for (int i = 0; i <= 300000; ++i) {
    const double t = i * dt;
    x.push_back(1 - std::exp(-zeta * wn * t) *
                        (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
  }
  double ts, os;
  settling_and_overshoot(x, 1, dt, ts, os);
  EXPECT_NEAR(os, 100 * std::exp(-zeta * M_PI / std::sqrt(1 - zeta * zeta)), 1e-4);
  EXPECT_GT(ts, 0.5);
  EXPECT_LT(ts, 4.0 / (zeta * wn) + 0.5);
}

}  // namespace
}  // namespace phrisim
