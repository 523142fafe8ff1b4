// The admittance law against closed forms and an independent fine integration.
#include <gtest/gtest.h>

#include <cmath>

#include "common/error.h"
#include "sim/admittance.h"

namespace phrisim {
namespace {

TEST(Admittance, OneDofDampedMassMatchesClosedForm) {
  // M a + D v = f (K = 0): v(t) = f/D + (v0 - f/D) e^{-D t / M}, x from its integral.
  const double M = 10, D = 25, h = 0.001;
  Admittance adm(Mat::Constant(1, 1, M), Mat::Constant(1, 1, D), Mat::Zero(1, 1), h);
  const double x0 = 0.1, v0 = -0.2;
  adm.reset(Vec::Constant(1, x0), Vec::Constant(1, v0));
  const Vec f = Vec::Constant(1, 7.5);
  const int steps = 1234;
  for (int k = 0; k < steps; ++k) adm.update(f);
  const double t = steps * h, vs = 7.5 / D, tc = M / D;
  const double v = vs + (v0 - vs) * std::exp(-t / tc);
  const double x = x0 + vs * t + (v0 - vs) * tc * (1 - std::exp(-t / tc));
  EXPECT_NEAR(adm.position()(0), x, 1e-13);
  EXPECT_NEAR(adm.velocity()(0), v, 1e-13);
}

TEST(Admittance, FullMatricesMatchFineRungeKutta) {
  const int n = 3;
  Mat L = Mat::Random(n, n);
  const Mat M = L * L.transpose() + Mat::Identity(n, n);
  const Mat D = Mat::Random(n, n) + 4 * Mat::Identity(n, n);
  const Mat K = Mat::Random(n, n) + 2 * Mat::Identity(n, n);
  const double h = 0.01;
  Admittance adm(M, D, K, h);
  const Vec f = Vec::Random(n);
  adm.update(f);
  // RK4 with 1000 substeps on s' = A s + B f.
  const Mat Minv = M.inverse();
  auto rhs = [&](const Vec& s) {
    Vec ds(2 * n);
    ds << s.tail(n), Minv * (f - D * s.tail(n) - K * s.head(n));
    return ds;
  };
  Vec s = Vec::Zero(2 * n);
  const int sub = 1000;
  const double dh = h / sub;
  for (int i = 0; i < sub; ++i) {
    const Vec k1 = rhs(s), k2 = rhs(s + 0.5 * dh * k1), k3 = rhs(s + 0.5 * dh * k2),
              k4 = rhs(s + dh * k3);
    s += dh / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_LT((adm.state() - s).norm(), 1e-14 * (1 + s.norm()) + 1e-15);
}

TEST(Admittance, RejectsBadInput) {
  const Mat I = Mat::Identity(1, 1);
  EXPECT_THROW(Admittance(-I, I, I, 0.001), InputError);
  EXPECT_THROW(Admittance(I, I, I, 0.0), InputError);
  EXPECT_THROW(Admittance(I, Mat::Identity(2, 2), I, 0.001), InputError);
  EXPECT_THROW(Admittance(Mat::Identity(7, 7), Mat::Identity(7, 7), Mat::Identity(7, 7), 0.001),
               InputError);
}

}  // namespace
}  // namespace phrisim
