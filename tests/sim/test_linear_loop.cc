// The exact linear engine and the closed-form loop against independent integrators.
#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "common/error.h"
#include "human_models/human.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "support/games.h"
#include "support/loops.h"

namespace phrisim {
namespace {
using Vec2 = Eigen::Vector2d;

Scenario paper_scenario() {
  Scenario sc = support::paper_scenario();
  sc.metrics.windows = {1, 2};
  return sc;
}

// Hand-picked stabilising gains: the tests do not depend on any Riccati solver.
ControllerGains hand_gains(const Game& g) { return support::hand_lqr_gains(g); }

Game plain_game(const Scenario& sc) {
  Game g;
  const Mat Minv = sc.plant.M.inverse();
  g.A = Mat::Zero(2, 2);
  g.A(0, 1) = 1;
  g.A(1, 1) = -(Minv * sc.plant.D)(0, 0);
  g.Bh = Mat::Zero(2, 1);
  g.Bh(1, 0) = Minv(0, 0);
  g.Br = g.Bh;
  g.w = sc.weights;
  g.ref_h = sc.task.ref_h;
  g.ref_r = sc.task.ref_r;
  return g;
}

// z' = A z + B_h u_h(z) + B_r u_r(z) by RK4 in fine steps.
Vec rk4(const Game& g, const ControllerGains& k, const Vec& z, double T, int steps) {
  auto f = [&](const Vec& x) { return Vec(g.A * x + g.Bh * k.u_h(x) + g.Br * k.u_r(x)); };
  return support::rk4(f, z, T, steps);
}

TEST(ClosedFormLoop, MatchesFineRk4AtEverySample) {
  Scenario sc = paper_scenario();
  sc.sim.output_dt = 0.1;
  const Game g = plain_game(sc);
  const ControllerGains k = hand_gains(g);
  Human human(sc.human, g, k, sc.sim.dt);
  std::vector<Sample> samples;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { samples.push_back(s); };
  const LoopResult r = run_closed_form(sc, g, k, human, out);
  ASSERT_TRUE(r.ok) << r.reason;
  ASSERT_EQ(samples.size(), 21u);
  for (const Sample& s : samples) {
    const Vec ref = rk4(g, k, sc.task.z0, s.t, std::max(1, static_cast<int>(s.t * 20000)));
    EXPECT_NEAR((s.z - ref).norm(), 0, 1e-11) << "t = " << s.t;
    EXPECT_NEAR((s.u_h - k.u_h(s.z)).norm(), 0, 1e-12);
  }
  EXPECT_DOUBLE_EQ(samples.back().t, 2.0);
}

TEST(LinearEngine, ZeroOrderHoldMatchesFineRk4WithHeldEffort) {
  const Scenario sc = paper_scenario();
  LinearEngine e(sc.plant, Vec2(0.1, -0.3), 0.01);
  const Vec uh = Vec::Constant(1, 3.0), ur = Vec::Constant(1, -1.0);
  ASSERT_TRUE(e.step(uh, ur));
  // RK4 of the open-loop plant with the force held for 0.01 s.
  Vec z = Vec2(0.1, -0.3);
  const double h = 1e-6;
  auto f = [&](const Vec& x) { return Vec2(x(1), (2.0 - 25 * x(1)) / 10); };
  for (int i = 0; i < 10000; ++i) {
    const Vec k1 = f(z), k2 = f(z + 0.5 * h * k1), k3 = f(z + 0.5 * h * k2), k4 = f(z + h * k3);
    z += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  EXPECT_NEAR((e.z() - z).norm(), 0, 1e-13);
  EXPECT_DOUBLE_EQ(e.f_meas()(0), 3.0);
}

TEST(LinearEngine, ReportsDivergenceAndNaN) {
  const Scenario sc = paper_scenario();
  LinearEngine e(sc.plant, Vec2(0, 0), 1.0);
  EXPECT_FALSE(e.step(Vec::Constant(1, 1e9), Vec::Zero(1)));
  EXPECT_NE(e.failure_reason().find("diverged"), std::string::npos);
  LinearEngine n(sc.plant, Vec2(0, 0), 1e-3);
  EXPECT_FALSE(n.step(Vec::Constant(1, std::nan("")), Vec::Zero(1)));
  EXPECT_NE(n.failure_reason().find("NaN"), std::string::npos);
}

TEST(SteppedLoop, ConvergesToTheClosedFormAsTheStepShrinks) {
  // ZOH efforts are a first-order approximation of the continuous loop: the error must fall
  // roughly tenfold per tenfold smaller step.
  Scenario sc = paper_scenario();
  sc.sim.output_dt = 0.5;
  const Game g = plain_game(sc);
  const ControllerGains k = hand_gains(g);
  auto final_of = [&](double dt, bool closed) {
    return support::final_state(sc, g, k, dt, closed);
  };
  const Vec exact = final_of(1e-3, true);
  const double e1 = (final_of(1e-3, false) - exact).norm();
  const double e2 = (final_of(1e-4, false) - exact).norm();
  EXPECT_GT(e1, 0);
  EXPECT_LT(e2, e1 / 5);
}

TEST(SteppedLoop, StopsWithAReasonWhenTheLoopDiverges) {
  Scenario sc = paper_scenario();
  sc.sim.duration = 50;
  const Game g = plain_game(sc);
  ControllerGains k = hand_gains(g);
  k.K_r = (Mat(1, 2) << -100, -20).finished();  // destabilising
  Human human(sc.human, g, k, sc.sim.dt);
  LinearEngine e(sc.plant, sc.task.z0, sc.sim.dt);
  long rows = 0;
  LoopOutputs out;
  out.on_output = [&](const Sample&) { ++rows; };
  const LoopResult r = run_stepped(sc, g, k, human, e, out);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("diverged"), std::string::npos);
  EXPECT_GT(rows, 0);
  EXPECT_LT(r.t_end, 50);
}

TEST(WholeSteps, RejectsDurationsOffTheGrid) {
  EXPECT_EQ(whole_steps(10, 1e-3, "d"), 10000);
  EXPECT_EQ(whole_steps(3.5, 0.001, "d"), 3500);
  EXPECT_THROW(whole_steps(1.0005, 1e-3, "d"), InputError);
}

}  // namespace
}  // namespace phrisim
