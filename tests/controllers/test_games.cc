// CGT, LQR, NCGT: structure of the game (math.md) checked against independent constructions.
#include <gtest/gtest.h>

#include <iostream>

#include "controllers/controllers.h"
#include "test_util.h"

namespace phrisim {
namespace {

using test::paper_game;
using test::random_matrix;
using test::random_spd;
using test::Vec2;

// Both coupled equations of math.md evaluated from scratch.
double coupled_residual(const Game& g, double alpha, const ControllerGains& c, const Mat& Rhr,
                        const Mat& Rrh) {
  const Mat Qh = alpha * g.w.Qhh + (1 - alpha) * g.w.Qrh;
  const Mat Qr = alpha * g.w.Qhr + (1 - alpha) * g.w.Qrr;
  const Mat Kh = g.w.Rh.inverse() * g.Bh.transpose() * c.P_h;
  const Mat Kr = g.w.Rr.inverse() * g.Br.transpose() * c.P_r;
  const Mat Acl = g.A - g.Bh * Kh - g.Br * Kr;
  auto rel = [&](const Mat& P, const Mat& Q, const Mat& Ko, const Mat& Ro, const Mat& Kx,
                 const Mat& Rx) {
    const Mat E =
        Acl.transpose() * P + P * Acl + Q + Ko.transpose() * Ro * Ko + Kx.transpose() * Rx * Kx;
    return E.norm() / ((Acl.transpose() * P).norm() + (P * Acl).norm() + Q.norm() +
                       (Ko.transpose() * Ro * Ko).norm() + (Kx.transpose() * Rx * Kx).norm());
  };
  EXPECT_LE((Kh - c.K_h).norm(), 1e-9 * Kh.norm());
  EXPECT_LE((Kr - c.K_r).norm(), 1e-9 * Kr.norm());
  return std::max(rel(c.P_h, Qh, Kh, g.w.Rh, Kr, Rhr), rel(c.P_r, Qr, Kr, g.w.Rr, Kh, Rrh));
}

bool hurwitz(const Mat& M) {
  return Eigen::ComplexEigenSolver<Mat>(M).eigenvalues().real().maxCoeff() < 0;
}

// Equilibrium of the affine closed loop z' = A z - B_h K_h (z - s_h) - B_r K_r (z - s_r).
Vec equilibrium(const Game& g, const ControllerGains& c) {
  const Mat Acl = g.A - g.Bh * c.K_h - g.Br * c.K_r;
  return Acl.partialPivLu().solve(-(g.Bh * c.K_h * c.s_h + g.Br * c.K_r * c.s_r));
}

void print_gains(const ControllerGains& c) {
  Eigen::IOFormat f(Eigen::FullPrecision, 0, ", ", "; ", "", "", "[", "]");
  std::cout << "paper alpha=" << c.alpha << " " << to_string(c.type)
            << ": K_h = " << c.K_h.format(f) << "  K_r = " << c.K_r.format(f);
  if (c.z_ref.size() > 0) std::cout << "  z_ref = " << c.z_ref.transpose().format(f);
  std::cout << "  eig = " << c.eig_closed_loop.transpose() << "  residual = " << c.residual
            << "  iterations = " << c.iterations << "\n";
}

TEST(Game, MakeGameBuildsThePlant) {
  Plant p{Mat::Constant(1, 1, 10.0), Mat::Constant(1, 1, 25.0), Mat::Constant(1, 1, 4.0)};
  const Game g = paper_game();
  EXPECT_DOUBLE_EQ(g.A(0, 1), 1.0);
  EXPECT_DOUBLE_EQ(g.A(1, 1), -2.5);
  EXPECT_DOUBLE_EQ(g.A(1, 0), 0.0);
  EXPECT_DOUBLE_EQ(g.Bh(1, 0), 0.1);
  EXPECT_EQ(g.Bh, g.Br);
  Weights w = g.w;
  const Game gk = make_game(p, w, g.ref_h, g.ref_r);
  EXPECT_DOUBLE_EQ(gk.A(1, 0), -0.4);
  // Empty optional weights become zeros.
  w.Qhr.resize(0, 0);
  w.Rhr.resize(0, 0);
  const Game ge = make_game(p, w, g.ref_h, g.ref_r);
  EXPECT_EQ(ge.w.Qhr, Mat::Zero(2, 2));
  EXPECT_EQ(ge.w.Rhr, Mat::Zero(1, 1));
}

TEST(Game, MakeGameNamesTheBadMatrix) {
  const Game g = paper_game();
  Plant p{Mat::Constant(1, 1, 10.0), Mat::Constant(1, 1, 25.0), Mat::Zero(1, 1)};
  auto expect_throw_naming = [](auto&& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected " << needle;
    } catch (const std::invalid_argument& e) {
      // The math object's name; the scenario's key paths are the loader's.
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(needle + " must", 0), 0u) << m;
      EXPECT_EQ(m.find("weights."), std::string::npos) << m;
      EXPECT_EQ(m.find("plant."), std::string::npos) << m;
    }
  };
  Weights w = g.w;
  w.Qrr = Mat::Identity(3, 3);
  expect_throw_naming([&] { make_game(p, w, g.ref_h, g.ref_r); }, "Qrr");
  w = g.w;
  w.Rh = Mat::Identity(2, 2);
  expect_throw_naming([&] { make_game(p, w, g.ref_h, g.ref_r); }, "Rh");
  expect_throw_naming([&] { make_game(p, g.w, Vec::Zero(3), g.ref_r); }, "ref_h");
  Plant bad = p;
  bad.D = Mat::Zero(2, 2);
  expect_throw_naming([&] { make_game(bad, g.w, g.ref_h, g.ref_r); }, "D");
  bad = p;
  bad.M(0, 0) = -1;
  expect_throw_naming([&] { make_game(bad, g.w, g.ref_h, g.ref_r); }, "M");
}

TEST(Game, CombineWeightsAppendixForm) {
  Weights w;
  w.Qhh = Mat::Constant(2, 2, 1.0);
  w.Qhr = Mat::Constant(2, 2, 2.0);
  w.Qrh = Mat::Constant(2, 2, 3.0);
  w.Qrr = Mat::Constant(2, 2, 5.0);
  const CombinedWeights c = combine_weights(w, 0.25);
  EXPECT_DOUBLE_EQ(c.Q_h(0, 0), 0.25 * 1 + 0.75 * 3);
  EXPECT_DOUBLE_EQ(c.Q_r(0, 0), 0.25 * 2 + 0.75 * 5);
  EXPECT_DOUBLE_EQ(c.Q_gt(1, 0), 0.25 * 3 + 0.75 * 8);
  EXPECT_STREQ(to_string(ControllerType::ncgt), "ncgt");
  EXPECT_STREQ(to_string(SolveStatus::not_stabilising), "not_stabilising");
}

TEST(Game, AlphaOutsideOpenIntervalIsInvalid) {
  const Game g = paper_game();
  for (double a : {0.0, 1.0, -0.1, 1.5, std::nan("")}) {
    for (ControllerType t : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
      const ControllerGains c = solve_controller(g, t, a);
      EXPECT_EQ(c.status, SolveStatus::invalid_input) << to_string(t) << " alpha " << a;
      EXPECT_NE(c.message.find("alpha"), std::string::npos);
    }
  }
}

TEST(Cgt, EqualsLqrOfTheJointSystemBuiltByHand) {
  std::mt19937 rng(11);
  for (int n = 1; n <= 6; ++n) {
    Plant p{random_spd(rng, n, 1.0), random_spd(rng, n, 0.5), random_spd(rng, n, 0.0)};
    Weights w;
    const Mat C1 = random_matrix(rng, 2 * n, 2 * n), C2 = random_matrix(rng, 2 * n, 2 * n);
    w.Qhh = C1 * C1.transpose();
    w.Qrr = C2 * C2.transpose();
    w.Qhr = 0.1 * Mat::Identity(2 * n, 2 * n);
    w.Qrh = Mat::Zero(2 * n, 2 * n);
    w.Rh = random_spd(rng, n, 0.1);
    w.Rr = random_spd(rng, n, 0.1);
    const Game g = make_game(p, w, random_matrix(rng, 2 * n, 1), random_matrix(rng, 2 * n, 1));
    const double alpha = 0.3;
    const ControllerGains c = solve_cgt(g, alpha);
    ASSERT_TRUE(c.ok()) << c.message;

    // By hand: B = [Bh Br], R_gt = blkdiag(alpha Rh, (1-alpha) Rr), solved with SLICOT only.
    const Mat Minv = p.M.inverse();
    Mat B = Mat::Zero(2 * n, 2 * n);
    B.bottomLeftCorner(n, n) = Minv;
    B.bottomRightCorner(n, n) = Minv;
    Mat Rgt = Mat::Zero(2 * n, 2 * n);
    Rgt.topLeftCorner(n, n) = alpha * w.Rh;
    Rgt.bottomRightCorner(n, n) = (1 - alpha) * w.Rr;
    const Mat Qgt = alpha * (w.Qhh + w.Qhr) + (1 - alpha) * (w.Qrh + w.Qrr);
    CareOptions slicot;
    slicot.method = CareMethod::slicot;
    const CareResult ref = solve_care(g.A, B, Qgt, Rgt, slicot);
    ASSERT_TRUE(ref.ok()) << ref.message;
    const Mat K = Rgt.inverse() * B.transpose() * ref.P;
    EXPECT_LE((c.K_h - K.topRows(n)).norm(), 1e-8 * K.norm()) << n;
    EXPECT_LE((c.K_r - K.bottomRows(n)).norm(), 1e-8 * K.norm()) << n;
    // Full blocks: off-diagonal entries are not dropped.
    if (n > 1) {
      EXPECT_GT(c.K_h.block(0, 1, 1, n - 1).norm(), 1e-6);
    }
    // z_ref solves Q_gt z = Q_h ref_h + Q_r ref_r (Q_gt non-singular here).
    const Mat Qh = alpha * w.Qhh + (1 - alpha) * w.Qrh, Qr = alpha * w.Qhr + (1 - alpha) * w.Qrr;
    EXPECT_LE((Qgt * c.z_ref - (Qh * g.ref_h + Qr * g.ref_r)).norm(),
              1e-9 * (Qh * g.ref_h + Qr * g.ref_r).norm());
    EXPECT_TRUE(c.z_ref_undetermined.empty());
    EXPECT_TRUE(hurwitz(c.A_cl));
    EXPECT_EQ(c.eig_closed_loop.size(), 2 * n);
  }
}

TEST(Cgt, EffortsVanishAtEquilibriumWhileLqrAndNcgtKeepPushing) {
  const Game g = paper_game();
  for (double alpha : {0.2, 0.5, 0.9}) {
    const ControllerGains cgt = solve_cgt(g, alpha);
    ASSERT_TRUE(cgt.ok()) << cgt.message;
    const Vec z_cgt = equilibrium(g, cgt);
    EXPECT_LE((z_cgt - cgt.z_ref).norm(), 1e-12);
    EXPECT_LE(cgt.u_h(z_cgt).norm(), 1e-10);
    EXPECT_LE(cgt.u_r(z_cgt).norm(), 1e-10);
    for (const ControllerGains& c : {solve_lqr(g, alpha), solve_ncgt(g, alpha)}) {
      ASSERT_TRUE(c.ok()) << to_string(c.type) << ": " << c.message;
      const Vec z = equilibrium(g, c);
      EXPECT_LE(std::abs(z(1)), 1e-12);  // at rest
      // No spring: the efforts balance each other, and neither is zero.
      EXPECT_NEAR(c.u_h(z)(0) + c.u_r(z)(0), 0.0, 1e-9);
      EXPECT_GT(std::abs(c.u_h(z)(0)), 1.0) << to_string(c.type) << " alpha " << alpha;
      // Equilibrium strictly between the two references.
      EXPECT_GT(z(0), 0.5);
      EXPECT_LT(z(0), 1.0);
    }
  }
}

TEST(Cgt, EquilibriumIndependentOfRobotEffortWeight) {
  Vec z_first;
  for (double Rr : {5e-5, 1e-4, 5e-4, 1e-3}) {
    const Game g = paper_game(Rr);
    const ControllerGains c = solve_cgt(g, 0.5);
    ASSERT_TRUE(c.ok());
    const Vec z = equilibrium(g, c);
    if (z_first.size() == 0) z_first = z;
    EXPECT_LE((z - z_first).norm(), 1e-12) << Rr;
    EXPECT_NEAR(z(0), 0.75, 1e-12);
  }
}

TEST(Cgt, SingularQgtGivesUndeterminedComponents) {
  Game g = paper_game();
  g.w.Qhh = Vec2(1, 0).asDiagonal();  // velocity-free weights
  g.w.Qrr = Vec2(3, 0).asDiagonal();
  const ControllerGains c = solve_cgt(g, 0.5);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR(c.z_ref(0), (0.5 * 1 * 1.0 + 0.5 * 3 * 0.5) / (0.5 * 1 + 0.5 * 3), 1e-14);
  EXPECT_EQ(c.z_ref(1), 0.0);
  ASSERT_EQ(c.z_ref_undetermined.size(), 1u);
  EXPECT_EQ(c.z_ref_undetermined[0], 1);
}

TEST(Paper, GainsAtAlphaHalf) {
  const Game g = paper_game();
  const ControllerGains cgt = solve_cgt(g, 0.5), lqr = solve_lqr(g, 0.5), ncgt = solve_ncgt(g, 0.5);
  for (const ControllerGains* c : {&cgt, &lqr, &ncgt}) {
    ASSERT_TRUE(c->ok()) << c->message;
    print_gains(*c);
    EXPECT_LE(c->residual, 1e-10);
    EXPECT_TRUE(hurwitz(c->A_cl));
  }
  EXPECT_NEAR(cgt.z_ref(0), 0.75, 1e-14);
  EXPECT_NEAR(cgt.z_ref(1), 0.0, 1e-14);
  // Symmetric weights: both players get the same CGT gain, and the same LQR gain.
  EXPECT_LE((cgt.K_h - cgt.K_r).norm(), 1e-10 * cgt.K_h.norm());
  EXPECT_LE((lqr.K_h - lqr.K_r).norm(), 1e-10 * lqr.K_h.norm());
  EXPECT_LE((ncgt.K_h - ncgt.K_r).norm(), 1e-10 * ncgt.K_h.norm());
  // LQR gain of the 1-DOF plant in closed form: K = r^-1 b [p2 p3] (see test_care.cc).
  const double m = 10, d = 25, q1 = 0.5, q2 = 0.5e-4, r = 5e-4, b = 1 / m, c0 = d / m;
  const double p2 = std::sqrt(q1 * r) / b;
  const double p3 = (2 * p2 + q2) / (c0 + std::sqrt(c0 * c0 + b * b / r * (2 * p2 + q2)));
  EXPECT_NEAR(lqr.K_h(0, 0), b / r * p2, 1e-10 * b / r * p2);
  EXPECT_NEAR(lqr.K_h(0, 1), b / r * p3, 1e-10 * b / r * p3);
}

TEST(Ncgt, CoupledResidualsAndHurwitzOnPaperParameters) {
  for (double qrr : {1.0, 0.1}) {
    const Game g = paper_game(5e-4, qrr);
    for (double alpha : {0.01, 0.05, 0.1, 0.2, 0.5, 0.9}) {
      const ControllerGains c = solve_ncgt(g, alpha);
      ASSERT_TRUE(c.ok()) << c.message;
      EXPECT_LE(coupled_residual(g, alpha, c, Mat::Zero(1, 1), Mat::Zero(1, 1)), 1e-10);
      EXPECT_TRUE(hurwitz(c.A_cl));
      EXPECT_GT(c.iterations, 0);
      EXPECT_LE(ncgt_residuals(g, alpha, c.P_h, c.P_r).max(), 1e-10);
    }
  }
}

// Different starting points (Riccati iteration from other gains, Newton from random P's) all
// reach the same stabilising Nash solution on the 1-DOF plant.
TEST(Ncgt, UniqueStabilisingSolutionOnOneDofPlant) {
  std::mt19937 rng(5);
  for (double alpha : {0.2, 0.5, 0.9}) {
    const Game g = paper_game(5e-4, 0.1);
    const ControllerGains ref = solve_ncgt(g, alpha);
    ASSERT_TRUE(ref.ok()) << ref.message;
    int stabilising_found = 0;
    for (int start = 0; start < 30; ++start) {
      NcgtOptions opt;
      const double scale = std::pow(10.0, -3.0 + 5.0 * (start % 6) / 5.0);
      opt.initial_Ph = scale * random_spd(rng, 2, 0.01);
      opt.initial_Pr = scale * random_spd(rng, 2, 0.01);
      opt.newton_only = start % 2 == 0;
      const ControllerGains c = solve_ncgt(g, alpha, opt);
      if (!c.ok()) continue;  // a non-stabilising solution or no convergence from that start
      ++stabilising_found;
      EXPECT_LE((c.K_h - ref.K_h).norm(), 1e-8 * ref.K_h.norm()) << "start " << start;
      EXPECT_LE((c.K_r - ref.K_r).norm(), 1e-8 * ref.K_r.norm()) << "start " << start;
    }
    EXPECT_GT(stabilising_found, 10) << alpha;
  }
}

TEST(Ncgt, CrossEffortWeights) {
  const Game g0 = paper_game();
  Game g = g0;
  g.w.Rhr = Mat::Constant(1, 1, 2e-4);
  g.w.Rrh = Mat::Constant(1, 1, 1e-3);
  const ControllerGains c0 = solve_ncgt(g0, 0.5), c = solve_ncgt(g, 0.5);
  ASSERT_TRUE(c.ok()) << c.message;
  EXPECT_LE(coupled_residual(g, 0.5, c, g.w.Rhr, g.w.Rrh), 1e-10);
  EXPECT_TRUE(hurwitz(c.A_cl));
  EXPECT_GT((c.K_h - c0.K_h).norm(), 1e-3 * c0.K_h.norm());  // the cross weights matter
  // Indefinite cross weights are refused.
  g.w.Rhr = Mat::Constant(1, 1, -1.0);
  EXPECT_EQ(solve_ncgt(g, 0.5).status, SolveStatus::invalid_input);
}

TEST(Games, SixDofFullMatricesSolve) {
  std::mt19937 rng(42);
  const int n = 6;
  Plant p{random_spd(rng, n, 2.0), random_spd(rng, n, 5.0), random_spd(rng, n, 1.0)};
  Weights w;
  w.Qhh = random_spd(rng, 2 * n, 0.1);
  w.Qhr = 0.1 * random_spd(rng, 2 * n, 0.0);
  w.Qrh = 0.1 * random_spd(rng, 2 * n, 0.0);
  w.Qrr = random_spd(rng, 2 * n, 0.1);
  w.Rh = 1e-2 * random_spd(rng, n, 0.1);
  w.Rr = 1e-2 * random_spd(rng, n, 0.1);
  w.Rhr = 1e-3 * random_spd(rng, n, 0.0);
  w.Rrh = Mat::Zero(n, n);
  const Game g = make_game(p, w, random_matrix(rng, 2 * n, 1), random_matrix(rng, 2 * n, 1));
  for (double alpha : {0.2, 0.5, 0.8}) {
    const ControllerGains cgt = solve_cgt(g, alpha), lqr = solve_lqr(g, alpha);
    const ControllerGains ncgt = solve_ncgt(g, alpha);
    for (const ControllerGains* c : {&cgt, &lqr, &ncgt}) {
      ASSERT_TRUE(c->ok()) << to_string(c->type) << ": " << c->message;
      EXPECT_LE(c->residual, 1e-10);
      EXPECT_TRUE(hurwitz(c->A_cl));
      EXPECT_EQ(c->K_h.rows(), n);
      EXPECT_EQ(c->K_h.cols(), 2 * n);
    }
    EXPECT_LE(coupled_residual(g, alpha, ncgt, w.Rhr, w.Rrh), 1e-10);
    // LQR: each player's own CARE, checked here.
    const Mat Qh = alpha * w.Qhh + (1 - alpha) * w.Qrh;
    const Mat E = g.A.transpose() * lqr.P_h + lqr.P_h * g.A -
                  lqr.P_h * g.Bh * w.Rh.inverse() * g.Bh.transpose() * lqr.P_h + Qh;
    EXPECT_LE(E.norm(), 1e-10 * (2 * (g.A.transpose() * lqr.P_h).norm() + Qh.norm()));
  }
}

}  // namespace
}  // namespace phrisim
