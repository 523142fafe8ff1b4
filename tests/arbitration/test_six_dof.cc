// The 6-DOF Cartesian game (x = [p; phi], full coupled 6x6 M, D, K and weights) on the linear
// engine: the stepped loop converges to the exact closed form as the 1-DOF one does, CGT's
// efforts vanish at its equilibrium while LQR's and NCGT's do not, and arbitration works
// with the force projected on the reference direction.
#include <gtest/gtest.h>

#include <algorithm>

#include "controllers/arbitration.h"
#include "human_models/human.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "support/games.h"
#include "support/loops.h"

namespace phrisim {
namespace {

using support::cartesian6_scenario;
using support::game_of;

using support::final_state;

TEST(SixDof, SteppedLoopConvergesToTheClosedFormForEveryController) {
  Scenario sc = cartesian6_scenario();
  sc.sim.duration = 1;
  sc.sim.output_dt = 0.5;
  const Game g = game_of(sc);
  for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
    const ControllerGains k = solve_controller(g, type, 0.5);
    ASSERT_TRUE(k.ok()) << to_string(type) << ": " << k.message;
    ASSERT_EQ(k.K_r.rows(), 6);
    ASSERT_EQ(k.K_r.cols(), 12);
    const Vec exact = final_state(sc, g, k, 1e-3, true);
    const double e1 = (final_state(sc, g, k, 1e-3, false) - exact).norm();
    const double e2 = (final_state(sc, g, k, 1e-4, false) - exact).norm();
    // ZOH efforts: first order in dt, as in 1 DOF.
    EXPECT_GT(e1, 0) << to_string(type);
    EXPECT_LT(e2, e1 / 5) << to_string(type);
    EXPECT_LT(e2, 1e-3 * exact.norm()) << to_string(type);
    // Every position and orientation component moved (the game is genuinely 6-DOF).
    for (int i = 0; i < 6; ++i) EXPECT_GT(std::abs(exact(i)), 1e-4) << to_string(type) << i;
  }
}

// With K = 0 a shared reference at rest is an equilibrium of the plant with zero effort.
TEST(SixDof, CgtEffortsVanishAtEquilibriumLqrAndNcgtKeepPushing) {
  Scenario sc = cartesian6_scenario();
  sc.plant.K = Mat::Zero(6, 6);
  const Game g = game_of(sc);
  for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
    const ControllerGains k = solve_controller(g, type, 0.4);
    ASSERT_TRUE(k.ok()) << k.message;
    // z' = A_cl z + b = 0 at the equilibrium.
    const Mat Acl = g.A - g.Bh * k.K_h - g.Br * k.K_r;
    const Vec b = g.Bh * k.K_h * k.s_h + g.Br * k.K_r * k.s_r;
    const Vec z_eq = Acl.partialPivLu().solve(-b);
    const double scale = k.u_h(sc.task.z0).norm() + k.u_r(sc.task.z0).norm();
    const double at_eq = k.u_h(z_eq).norm() + k.u_r(z_eq).norm();
    if (type == ControllerType::cgt) {
      // (Not necessarily at z_ref: with position-velocity cross weights z_ref has a velocity
      // part, and [K_h; K_r] has rank n, so the efforts vanish on a whole affine set.)
      EXPECT_LT(at_eq, 1e-9 * scale);
    } else {
      EXPECT_GT(at_eq, 1e-2 * scale) << to_string(type);
    }
  }
}

TEST(SixDof, ForceLawProjectsTheHumanEffortOnTheReferenceDirection) {
  Scenario sc = cartesian6_scenario();
  sc.sim.duration = 0.5;
  const Game g = game_of(sc);
  ArbitrationSpec a;
  a.enabled = true;
  a.gain = 0.05;
  ArbitratedPolicy p(g, ControllerType::cgt, AlphaSource::force_law(a, 0.4, g, sc.sim.dt));
  Human human(sc.human, g, p.gains(), sc.sim.dt);
  LinearEngine e(sc.plant, sc.task.z0, sc.sim.dt);
  std::vector<Sample> rows;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { rows.push_back(s); };
  ASSERT_TRUE(run_stepped(sc, g, p, human, e, out).ok);
  const Vec d = sc.task.ref_h.head(6) - sc.task.ref_r.head(6);
  const Vec dir = d / d.norm();
  for (size_t k = 1; k < rows.size(); ++k) {
    const double rate = std::clamp(a.gain * dir.dot(rows[k - 1].u_h), -a.rate_limit, a.rate_limit);
    ASSERT_NEAR(rows[k].alpha, std::clamp(rows[k - 1].alpha + sc.sim.dt * rate, 0.05, 0.95), 1e-15)
        << k;
  }
  EXPECT_NE(rows.back().alpha, 0.4);
  // The gains in force are those of a direct 6-DOF solve at the final alpha (table bound).
  const ControllerGains direct = solve_cgt(g, p.alpha());
  EXPECT_LT((p.gains().K_r - direct.K_r).norm(), 1e-6 * direct.K_r.norm());
}

}  // namespace
}  // namespace phrisim
