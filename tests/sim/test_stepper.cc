// The step loop one step at a time (Stepper) with an effort from outside: the plant it steps
// against an independent integrator, and the robot's step cost against quadrature.
#include <gtest/gtest.h>

#include "human_models/human.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "support/games.h"
#include "support/loops.h"

namespace phrisim {
namespace {

// M a + D v = u (K = 0, the paper plant) with u held, by RK4 in fine steps.
Vec rk4_held(const Vec& z, double u, double T) {
  auto f = [&](const Vec& x) { return Vec((Vec(2) << x(1), (u - 25 * x(1)) / 10).finished()); };
  return support::rk4(f, z, T, 200);
}

TEST(Stepper, ExternalEffortsDriveThePlantAndCostWhatEq6Integrates) {
  Scenario sc = support::paper_scenario();
  sc.sim.duration = 0.05;
  sc.human.noise.std = 0.5;  // a stepping human with memory
  const Game g = support::game_of(sc);
  const ControllerGains k = support::hand_lqr_gains(g);
  Human human(sc.human, g, k, sc.sim.dt);
  LinearEngine engine(sc.plant, sc.task.z0, sc.sim.dt);
  std::vector<Sample> rows;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { rows.push_back(s); };
  FixedPolicy robot(k);
  Stepper stepper(sc, g, robot, human, engine, out);
  ASSERT_EQ(stepper.steps(), 50);
  double J_r = 0;
  for (long step = 0; !stepper.done(); ++step) {
    const Sample before = stepper.current();
    EXPECT_EQ(before.t, static_cast<double>(step) * sc.sim.dt);
    EXPECT_NEAR((before.u_r - k.u_r(before.z)).norm(), 0, 1e-12);        // the controller's own
    const Vec u_r = Vec::Constant(1, std::sin(30.0 * before.t) * 40.0);  // not the controller's
    if (!stepper.advance(u_r)) break;
    const double u = before.u_h(0) + u_r(0);
    const Vec expected = rk4_held(before.z, u, sc.sim.dt);
    EXPECT_NEAR((stepper.current().z - expected).norm(), 0, 1e-12);
    // Robot's cost over the step, Simpson on a fine grid of the held-effort trajectory.
    const int m = 100;
    double q = 0;
    for (int i = 0; i <= m; ++i) {
      const double tau = sc.sim.dt * i / m;
      const Vec z = rk4_held(before.z, u, tau);
      const Vec d = z - g.ref_r;
      const double f = d.dot(g.w.Qrr * d) + u_r.dot(g.w.Rr * u_r);
      q += f * (i == 0 || i == m ? 1 : i % 2 ? 4 : 2);
    }
    q *= sc.sim.dt / m / 3;
    EXPECT_NEAR(stepper.last_robot_cost(), q, 1e-12 * std::max(1.0, q));
    J_r += stepper.last_robot_cost();
  }
  const LoopResult r = stepper.result();
  ASSERT_TRUE(r.ok) << r.reason;
  EXPECT_EQ(rows.size(), 51u);  // t = 0 .. duration, the last row recorded too
  EXPECT_EQ(r.t_end, 0.05);
  EXPECT_DOUBLE_EQ(r.metrics.windows.at(0).J_r, J_r);
  for (const Sample& s : rows) EXPECT_TRUE(s.u_r.allFinite());
}

TEST(Stepper, ANonFiniteEffortStopsTheRunWithTheReason) {
  Scenario sc = support::paper_scenario();
  sc.human.noise.std = 0.1;
  const Game g = support::game_of(sc);
  const ControllerGains k = support::hand_lqr_gains(g);
  Human human(sc.human, g, k, sc.sim.dt);
  LinearEngine engine(sc.plant, sc.task.z0, sc.sim.dt);
  FixedPolicy robot(k);
  LoopOutputs out;
  Stepper stepper(sc, g, robot, human, engine, out);
  EXPECT_TRUE(stepper.advance(stepper.current().u_r));
  EXPECT_FALSE(stepper.advance(Vec::Constant(1, std::nan(""))));
  EXPECT_TRUE(stepper.done());
  const LoopResult r = stepper.result();
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("NaN"), std::string::npos) << r.reason;
  EXPECT_EQ(r.t_end, 0.001);
}

}  // namespace
}  // namespace phrisim
