// Time-varying alpha (schedule, force law), the arbitrated and the switching policy, and the
// factory, checked against hand computations, direct solves and properties of the contract.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "common/error.h"
#include "controllers/arbitration.h"
#include "human_models/human.h"
#include "runner/from_scenario.h"
#include "scenario/scenario.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "support/games.h"

namespace phrisim {
namespace {

using support::game_of;
using support::paper_scenario;
using support::vec;

ArbitrationSpec law(double gain, double amin, double amax, double rate) {
  ArbitrationSpec a;
  a.enabled = true;
  a.gain = gain;
  a.alpha_min = amin;
  a.alpha_max = amax;
  a.rate_limit = rate;
  return a;
}

Vec one(double x) { return Vec::Constant(1, x); }

// ---- force law -----------------------------------------------------------------------------

TEST(ForceLaw, IntegratesAsSpecifiedByHand) {
  const Game g = game_of(paper_scenario());  // ref_h = 1 > ref_r = 0.5: sign +1
  const double dt = 1e-3;
  AlphaSource s = AlphaSource::force_law(law(0.02, 0.05, 0.95, 0.5), 0.5, g, dt);
  // k = 0: the start; then alpha_k = alpha_{k-1} + dt * clamp(0.02 u_{k-1}, +-0.5).
  EXPECT_EQ(s.update(0, 0.0, one(0)), 0.5);
  EXPECT_DOUBLE_EQ(s.update(1, 1e-3, one(10)), 0.5 + 1e-3 * 0.2);               // 0.5002
  EXPECT_DOUBLE_EQ(s.update(2, 2e-3, one(-5)), 0.5 + 1e-3 * 0.2 - 1e-3 * 0.1);  // 0.5001
  EXPECT_DOUBLE_EQ(s.update(3, 3e-3, one(1000)), 0.5001 + 1e-3 * 0.5);          // rate limited
  EXPECT_DOUBLE_EQ(s.update(4, 4e-3, one(-1000)), 0.5001);
  EXPECT_DOUBLE_EQ(s.update(5, 5e-3, one(0)), 0.5001);
  // Restart at k = 0.
  EXPECT_EQ(s.update(0, 0.0, one(50)), 0.5);
}

TEST(ForceLaw, SignFollowsTheDirectionFromRobotToHumanReference) {
  Scenario sc = paper_scenario();
  sc.task.ref_h = vec({0.2, 0});  // ref_h < ref_r: pushing in +x now opposes the human's aim
  const Game g = game_of(sc);
  AlphaSource s = AlphaSource::force_law(law(0.02, 0.05, 0.95, 0.5), 0.5, g, 1e-3);
  s.update(0, 0, one(0));
  EXPECT_DOUBLE_EQ(s.update(1, 1e-3, one(10)), 0.5 - 2e-4);
}

TEST(ForceLaw, NDofProjectsOnTheReferenceDirection) {
  Scenario sc = paper_scenario();
  sc.plant = {Mat::Identity(2, 2) * 10, Mat::Identity(2, 2) * 25, Mat::Zero(2, 2)};
  sc.weights.Qhh = sc.weights.Qrr = vec({1, 1, 1e-4, 1e-4}).asDiagonal();
  sc.weights.Qhr = sc.weights.Qrh = Mat::Zero(4, 4);
  sc.weights.Rh = sc.weights.Rr = Mat::Identity(2, 2) * 5e-4;
  sc.task.ref_r = vec({1, 1, 0, 0});
  sc.task.ref_h = vec({1 + 0.3, 1 + 0.4, 0, 0});  // direction (0.6, 0.8)
  const Game g = game_of(sc);
  AlphaSource s = AlphaSource::force_law(law(0.01, 0.05, 0.95, 10), 0.5, g, 1e-2);
  s.update(0, 0, Vec::Zero(2));
  // u . e = 5 * 0.6 + 10 * 0.8 = 11 -> d alpha = 1e-2 * 0.01 * 11
  EXPECT_DOUBLE_EQ(s.update(1, 1e-2, vec({5, 10})), 0.5 + 1.1e-3);
  // Orthogonal to the direction: no change.
  EXPECT_DOUBLE_EQ(s.update(2, 2e-2, vec({8, -6})), 0.5 + 1.1e-3);
}

TEST(ForceLaw, StaysInBoundsAndObeysTheRateLimit) {
  const Game g = game_of(paper_scenario());
  const double dt = 1e-3, rate = 0.5;
  AlphaSource s = AlphaSource::force_law(law(0.05, 0.1, 0.8, rate), 0.5, g, dt);
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 20.0);
  double prev = s.update(0, 0, one(0));
  bool hit_lo = false, hit_hi = false, limited = false;
  for (long k = 1; k < 20000; ++k) {
    // Long pushes of ~60 N (0.05 * 60 = 3/s: beyond the limit) that reach both bounds, and
    // every 7th step a light touch (0.15/s: within it).
    const double push = k % 7 == 0 ? 3 : ((k / 2000) % 2 ? 60 : -60) + noise(rng);
    const double a = s.update(k, k * dt, one(push));
    ASSERT_GE(a, 0.1);
    ASSERT_LE(a, 0.8);
    ASSERT_LE(std::abs(a - prev), rate * dt * (1 + 1e-12)) << k;
    hit_lo |= a == 0.1;
    hit_hi |= a == 0.8;
    limited |= std::abs(std::abs(a - prev) - rate * dt) < 1e-15;
    prev = a;
  }
  EXPECT_TRUE(hit_lo && hit_hi && limited);
}

TEST(ForceLaw, StartsFromTheClampedAlpha) {
  const Game g = game_of(paper_scenario());
  EXPECT_EQ(AlphaSource::force_law(law(0.02, 0.1, 0.7, 0.5), 0.9, g, 1e-3).initial(), 0.7);
  EXPECT_EQ(AlphaSource::force_law(law(0.02, 0.1, 0.7, 0.5), 0.01, g, 1e-3).initial(), 0.1);
  EXPECT_THROW(AlphaSource::force_law(law(0.02, 0.7, 0.1, 0.5), 0.5, g, 1e-3), InputError);
}

TEST(Schedule, PiecewiseLinearAndHeldOutside) {
  AlphaSource s = AlphaSource::schedule({{1.0, 0.2}, {3.0, 0.6}, {4.0, 0.4}});
  EXPECT_EQ(s.update(0, 0.0, Vec()), 0.2);
  EXPECT_EQ(s.update(1, 1.0, Vec()), 0.2);
  EXPECT_DOUBLE_EQ(s.update(2, 2.0, Vec()), 0.4);
  EXPECT_DOUBLE_EQ(s.update(3, 2.5, Vec()), 0.5);
  EXPECT_DOUBLE_EQ(s.update(4, 3.5, Vec()), 0.5);
  EXPECT_EQ(s.update(5, 4.0, Vec()), 0.4);
  EXPECT_EQ(s.update(6, 9.0, Vec()), 0.4);
  EXPECT_EQ(s.lo(), 0.2);
  EXPECT_EQ(s.hi(), 0.6);
  // A bad schedule is the controller check's (check(ControllerSpec)), which alpha_source runs.
  const Game g = game_of(paper_scenario());
  ControllerSpec c;
  c.alpha_schedule = {{1.0, 0.2}, {1.0, 0.3}};
  EXPECT_THROW(alpha_source(c, g, 1e-3), InputError);
  c.alpha_schedule = {{0.0, 1.2}};
  EXPECT_THROW(alpha_source(c, g, 1e-3), InputError);
}

// ---- arbitrated policy ---------------------------------------------------------------------

struct Recorded {
  std::vector<Sample> samples;
  LoopResult result;
};

Recorded run(const Scenario& sc, const Game& g, RobotPolicy& p) {
  Human human(sc.human, g, p.gains(), sc.sim.dt);
  LinearEngine e(sc.plant, sc.task.z0, sc.sim.dt);
  Recorded r;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { r.samples.push_back(s); };
  r.result = run_stepped(sc, g, p, human, e, out);
  EXPECT_TRUE(r.result.ok) << r.result.reason;
  return r;
}

TEST(ArbitratedPolicy, ConstantScheduleEqualsTheFixedControllerExactly) {
  Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  for (ControllerType type : {ControllerType::cgt, ControllerType::ncgt}) {
    const ControllerGains direct = solve_controller(g, type, 0.37);
    ArbitratedPolicy arb(g, type, AlphaSource::schedule({{0.0, 0.37}, {5.0, 0.37}}));
    FixedPolicy fixed(direct);
    const Recorded a = run(sc, g, arb), f = run(sc, g, fixed);
    EXPECT_TRUE(arb.gains().K_h == direct.K_h && arb.gains().K_r == direct.K_r);
    EXPECT_TRUE(arb.gains().s_h == direct.s_h && arb.gains().s_r == direct.s_r);
    ASSERT_EQ(a.samples.size(), f.samples.size());
    for (size_t i = 0; i < a.samples.size(); ++i) {
      ASSERT_TRUE(a.samples[i].u_r == f.samples[i].u_r) << i;
      ASSERT_TRUE(a.samples[i].u_h == f.samples[i].u_h) << i;
      ASSERT_TRUE(a.samples[i].z == f.samples[i].z) << i;
    }
  }
  // The factory makes such a scenario a fixed policy (the closed form may then be used).
  sc.controller.alpha_schedule = {{0.0, 0.37}, {5.0, 0.37}};
  EXPECT_TRUE(make_robot_policy(sc, g)->fixed());
}

TEST(ArbitratedPolicy, GainsFollowTheScheduleWithinTheTableBound) {
  Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  ArbitratedPolicy p(g, ControllerType::cgt, AlphaSource::schedule({{0.2, 0.2}, {1.8, 0.9}}));
  const Vec z = vec({0.3, 0.1});
  for (long k : {0L, 300L, 777L, 1234L, 1999L}) {
    const double t = k * sc.sim.dt;
    p.update(k, t, z, one(0));
    const double expect_alpha = std::clamp(0.2 + 0.7 * (t - 0.2) / 1.6, 0.2, 0.9);
    EXPECT_NEAR(p.alpha(), expect_alpha, 1e-15);
    const ControllerGains d = solve_cgt(g, p.alpha());
    EXPECT_LT((p.gains().K_r - d.K_r).norm(), 1e-6 * d.K_r.norm()) << t;
    EXPECT_LT((p.gains().z_ref - d.z_ref).norm(), 1e-6 * d.z_ref.norm()) << t;
    EXPECT_LT((p.effort(z) - d.u_r(z)).norm(), 1e-6 * d.u_r(z).norm()) << t;
  }
}

TEST(ArbitratedPolicy, ForceLawInTheLoopUsesThePreviousHumanEffort) {
  Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  const ArbitrationSpec a = law(0.02, 0.05, 0.95, 0.5);
  ArbitratedPolicy p(g, ControllerType::cgt, AlphaSource::force_law(a, 0.3, g, sc.sim.dt));
  const Recorded r = run(sc, g, p);
  ASSERT_GT(r.samples.size(), 100u);
  EXPECT_EQ(r.samples[0].alpha, 0.3);
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double rate = std::clamp(a.gain * r.samples[k - 1].u_h(0), -0.5, 0.5);
    const double expect = std::clamp(r.samples[k - 1].alpha + sc.sim.dt * rate, 0.05, 0.95);
    ASSERT_DOUBLE_EQ(r.samples[k].alpha, expect) << k;
  }
  // The ideal human pushes towards ref_h > ref_r while the robot holds it back: alpha rises.
  EXPECT_GT(r.samples.back().alpha, 0.3);
}

// ---- switching -----------------------------------------------------------------------------

SwitchingSpec switching(double threshold, double hysteresis, double blend) {
  SwitchingSpec s;
  s.human_leads = ControllerType::cgt;
  s.robot_leads = ControllerType::ncgt;
  s.threshold = threshold;
  s.hysteresis = hysteresis;
  s.blend = blend;
  return s;
}

TEST(SwitchingPolicy, HysteresisDecidesTheSwitchTimes) {
  const Game g = game_of(paper_scenario());
  const double dt = 1e-3;
  // alpha: 0.5 (human leads at t = 0, alpha >= threshold) -> 0.46 at t = 1 (inside the band:
  // no switch) -> 0.3 at t = 2 (below 0.45: robot) -> 0.54 at t = 3 (inside) -> 0.7 at t = 4.
  SwitchingPolicy p(g, switching(0.5, 0.05, 0.1),
                    AlphaSource::schedule({{0, 0.5}, {1, 0.46}, {2, 0.3}, {3, 0.54}, {4, 0.7}}));
  std::vector<ControllerType> active;
  for (long k = 0; k <= 5000; ++k) {
    p.update(k, k * dt, vec({0, 0}), one(0));
    active.push_back(p.active());
  }
  const auto sw = p.switches();
  ASSERT_EQ(sw.size(), 2u);
  // First samples with alpha <= 0.45 (between t = 1 and 2: 0.46 - 0.16 (t - 1)) and with
  // alpha >= 0.55 (between t = 3 and 4: 0.54 + 0.16 (t - 3)), on the 1 ms grid.
  long k_down = 0, k_up = 0;
  AlphaSource s = AlphaSource::schedule({{0, 0.5}, {1, 0.46}, {2, 0.3}, {3, 0.54}, {4, 0.7}});
  for (long k = 0; k <= 5000; ++k) {
    const double a = s.update(k, k * dt, Vec());
    if (!k_down && a <= 0.45) k_down = k;
    if (k_down && !k_up && a >= 0.55) k_up = k;
  }
  EXPECT_NEAR(k_down * dt, 1 + 0.01 / 0.16, 1.5e-3);
  EXPECT_NEAR(k_up * dt, 3 + 0.01 / 0.16, 1.5e-3);
  EXPECT_EQ(sw[0].t, k_down * dt);
  EXPECT_EQ(sw[0].from, ControllerType::cgt);
  EXPECT_EQ(sw[0].to, ControllerType::ncgt);
  EXPECT_EQ(sw[1].t, k_up * dt);
  EXPECT_EQ(sw[1].to, ControllerType::cgt);
  EXPECT_EQ(active[k_down - 1], ControllerType::cgt);
  EXPECT_EQ(active[k_down], ControllerType::ncgt);
  EXPECT_EQ(active[k_up - 1], ControllerType::ncgt);
  EXPECT_EQ(active[k_up], ControllerType::cgt);
}

TEST(SwitchingPolicy, StartsWithTheHumanLeadingIffAlphaAtLeastThreshold) {
  const Game g = game_of(paper_scenario());
  SwitchingPolicy at(g, switching(0.5, 0.05, 0.1), AlphaSource::schedule({{0, 0.5}, {1, 0.8}}));
  SwitchingPolicy below(g, switching(0.5, 0.05, 0.1), AlphaSource::schedule({{0, 0.49}, {1, 0.2}}));
  EXPECT_EQ(at.active(), ControllerType::cgt);
  EXPECT_EQ(below.active(), ControllerType::ncgt);
  at.update(0, 0, vec({0, 0}), one(0));
  below.update(0, 0, vec({0, 0}), one(0));
  EXPECT_EQ(at.gains().type, ControllerType::cgt);
  EXPECT_EQ(below.gains().type, ControllerType::ncgt);
  EXPECT_TRUE(at.switches().empty());
}

// Largest change of the robot's effort from one step to the next over rows [a, b).
double max_step_change(const std::vector<Sample>& s, size_t a, size_t b) {
  double m = 0;
  for (size_t k = std::max<size_t>(a, 1); k < b; ++k)
    m = std::max(m, (s[k].u_r - s[k - 1].u_r).norm());
  return m;
}

TEST(SwitchingPolicy, BumplessAcrossASwitch) {
  Scenario sc = paper_scenario();
  sc.sim.duration = 2;
  const Game g = game_of(sc);
  // alpha falls from 0.8 to 0.2 over [0.3, 0.9] s: the robot takes the lead (NCGT) at 0.45.
  const auto sched = AlphaSource::schedule({{0.3, 0.8}, {0.9, 0.2}});
  const double blend = 0.1, dt = sc.sim.dt;
  SwitchingPolicy smooth(g, switching(0.5, 0.05, blend), sched);
  SwitchingPolicy abrupt(g, switching(0.5, 0.05, 0.0), sched);
  const Recorded r = run(sc, g, smooth), q = run(sc, g, abrupt);
  ASSERT_EQ(smooth.switches().size(), 1u);
  const size_t ks = static_cast<size_t>(std::lround(smooth.switches()[0].t / dt));
  // Without a blend the effort jumps by the gap between the two controllers' efforts.
  const double jump = (q.samples[ks].u_r - q.samples[ks - 1].u_r).norm();
  // The gap, from direct solves (not the tables) on the blended run's states.
  double gap = 0;
  for (size_t k = ks; k < ks + 100; ++k) {
    const Sample& s = r.samples[k];
    gap = std::max(gap, (solve_cgt(g, s.alpha).u_r(s.z) - solve_ncgt(g, s.alpha).u_r(s.z)).norm());
  }
  // Stated bound per step across the switch: the effort's own change away from the switch
  // plus the blend's share of the gap, dt / blend * gap (20 % margin for the states' drift).
  const double smooth_change = max_step_change(r.samples, ks - 150, ks - 1);
  const double bound = 1.2 * (smooth_change + dt / blend * gap);
  const double across = max_step_change(r.samples, ks - 1, ks + 110);
  EXPECT_LT(across, bound) << "jump without blend " << jump << ", gap " << gap;
  EXPECT_GT(jump, 10 * bound) << "the switch must matter for the test to mean anything";
  // At the switch sample the robot still applies the old controller's effort.
  EXPECT_EQ(r.samples[ks].active, ControllerType::ncgt);
  EXPECT_NEAR((r.samples[ks].u_r - solve_cgt(g, r.samples[ks].alpha).u_r(r.samples[ks].z)).norm(),
              0, 1e-6 * r.samples[ks].u_r.norm());
  // Once blended, the new controller's effort alone.
  const Sample& after = r.samples[ks + 120];
  EXPECT_NEAR((after.u_r - solve_ncgt(g, after.alpha).u_r(after.z)).norm(), 0,
              1e-6 * after.u_r.norm());
}

TEST(SwitchingPolicy, SwitchBackMidBlendStaysContinuous) {
  Scenario sc = paper_scenario();
  sc.sim.duration = 1;
  const Game g = game_of(sc);
  // Down through 0.45 at ~0.28 s, back up through 0.55 ~0.1 s later, within a 0.5 s blend.
  const auto sched = AlphaSource::schedule({{0.2, 0.6}, {0.3, 0.4}, {0.4, 0.6}});
  SwitchingPolicy p(g, switching(0.5, 0.05, 0.5), sched);
  SwitchingPolicy abrupt(g, switching(0.5, 0.05, 0.0), sched);
  const Recorded r = run(sc, g, p), q = run(sc, g, abrupt);
  ASSERT_EQ(p.switches().size(), 2u);
  const size_t k1 = static_cast<size_t>(std::lround(p.switches()[0].t / sc.sim.dt));
  const size_t k2 = static_cast<size_t>(std::lround(p.switches()[1].t / sc.sim.dt));
  const double jump = (q.samples[k2].u_r - q.samples[k2 - 1].u_r).norm();
  // Every step from the first switch to well past the second changes the effort by a small
  // fraction of the abrupt switch's jump.
  EXPECT_LT(max_step_change(r.samples, k1 - 1, k2 + 200), jump / 10);
}

TEST(SwitchingPolicy, HumanPlaysTheActiveGame) {
  Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  SwitchingPolicy p(g, switching(0.5, 0.05, 0.1), AlphaSource::schedule({{0.3, 0.8}, {0.9, 0.2}}));
  const Recorded r = run(sc, g, p);
  // Row k: the human's effort is the active game's K_h (z - s_h) (direct solve, off-table).
  for (size_t k : {100u, 1500u}) {
    const Sample& s = r.samples[k];
    const ControllerGains d =
        s.active == ControllerType::cgt ? solve_cgt(g, s.alpha) : solve_ncgt(g, s.alpha);
    EXPECT_NEAR((s.u_h - d.u_h(s.z)).norm(), 0, 1e-6 * d.u_h(s.z).norm() + 1e-12) << k;
  }
  EXPECT_EQ(r.samples[100].active, ControllerType::cgt);
  EXPECT_EQ(r.samples[1500].active, ControllerType::ncgt);
}

TEST(SwitchingPolicy, RejectsEqualGames) {
  const Game g = game_of(paper_scenario());
  SwitchingSpec s = switching(0.5, 0.05, 0.1);
  s.robot_leads = ControllerType::cgt;
  EXPECT_THROW(SwitchingPolicy(g, s, AlphaSource::schedule({{0, 0.5}, {1, 0.2}})), InputError);
}

// ---- factory -------------------------------------------------------------------------------

TEST(MakeRobotPolicy, FixedForConstantAlphaElseArbitratedOrSwitching) {
  Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  sc.controller.type = ControllerType::ncgt;
  sc.controller.alpha = 0.3;
  auto p = make_robot_policy(sc, g);
  EXPECT_TRUE(p->fixed());
  EXPECT_TRUE(p->gains().K_r == solve_ncgt(g, 0.3).K_r);

  sc.controller.switching = true;  // constant alpha 0.3 < threshold: the robot leads, fixed
  p = make_robot_policy(sc, g);
  EXPECT_TRUE(p->fixed());
  EXPECT_EQ(p->active(), ControllerType::ncgt);

  sc.controller.arbitration = law(0.02, 0.05, 0.95, 0.5);
  p = make_robot_policy(sc, g);
  EXPECT_FALSE(p->fixed());
  EXPECT_NE(dynamic_cast<SwitchingPolicy*>(p.get()), nullptr);
  EXPECT_EQ(p->alpha(), 0.3);

  sc.controller.switching = false;
  sc.controller.type = ControllerType::cgt;
  p = make_robot_policy(sc, g);
  EXPECT_NE(dynamic_cast<ArbitratedPolicy*>(p.get()), nullptr);
  EXPECT_TRUE(p->gains().K_r == solve_cgt(g, 0.3).K_r);  // the start is a direct solve
  EXPECT_EQ(p->gains().eig_closed_loop.size(), 2);

  sc.controller.arbitration.gain = 0;  // a law that cannot move alpha
  EXPECT_TRUE(make_robot_policy(sc, g)->fixed());

  sc.controller.arbitration.law = "pressure";
  EXPECT_THROW(make_robot_policy(sc, g), InputError);
}

}  // namespace
}  // namespace phrisim
