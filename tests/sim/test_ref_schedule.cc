// task.ref_h_schedule: a human that changes its mind within one run. Checked against the
// two-phase run it replaces (phase 2 from phase 1's final state and alpha), an independent
// RK4 integration, hand values of the CGT equilibrium and the step rule of the contract.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "controllers/arbitration.h"
#include "human_models/human.h"
#include "runner/from_scenario.h"
#include "runner/runner.h"
#include "scenario/loader.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "support/games.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;

Vec v2(double a, double b) { return (Vec(2) << a, b).finished(); }

// The mind-change task of docs/beyond-the-paper.md: the paper's 1-DOF plant and weights,
// both aim at 0.3 m, the human's target moves to 0.6 m at t = 3 s; alpha 0.2.
Scenario mind_change(const std::string& kind, double duration = 8) {
  Scenario sc;
  sc.plant = {Mat::Constant(1, 1, 10), Mat::Constant(1, 1, 25), Mat::Zero(1, 1)};
  sc.task.z0 = Vec::Zero(2);
  sc.task.ref_h = v2(0.3, 0);
  sc.task.ref_r = v2(0.3, 0);
  sc.task.ref_h_schedule = {{3.0, v2(0.6, 0)}};
  Weights& w = sc.weights;
  w.Qhh = v2(1, 1e-4).asDiagonal();
  w.Qrr = w.Qhh;
  w.Qhr = w.Qrh = Mat::Zero(2, 2);
  w.Rh = w.Rr = Mat::Constant(1, 1, 5e-4);
  w.Rhr = w.Rrh = Mat::Zero(1, 1);
  sc.controller.alpha = 0.2;
  sc.controller.type = kind == "lqr"                           ? ControllerType::lqr
                       : kind == "ncgt" || kind == "switching" ? ControllerType::ncgt
                                                               : ControllerType::cgt;
  if (kind == "arbitrated" || kind == "switching") {
    sc.controller.arbitration.enabled = true;
    sc.controller.arbitration.gain = 0.1;
  }
  sc.controller.switching = kind == "switching";
  sc.sim.duration = duration;
  sc.sim.dt = 1e-3;
  sc.sim.output_dt = 1e-3;
  sc.metrics.windows = {3, duration};
  return sc;
}

struct RunOut {
  std::vector<Sample> samples;
  LoopResult r;
  double alpha_final = 0;
};

// The run as the runner makes it, in closed form or stepped on the exact ZOH engine.
RunOut simulate(const Scenario& sc, bool closed_form) {
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  std::unique_ptr<RobotPolicy> policy = make_robot_policy(sc, g);
  Human human(sc.human, g, policy->gains(), sc.sim.dt);
  RunOut out;
  LoopOutputs o;
  o.on_output = [&](const Sample& s) { out.samples.push_back(s); };
  if (closed_form) {
    EXPECT_TRUE(policy->fixed() && human.is_ideal());
    out.r = run_closed_form(sc, g, policy->gains(), human, o);
  } else {
    LinearEngine e(sc.plant, sc.task.z0, sc.sim.dt);
    out.r = run_stepped(sc, g, *policy, human, e, o);
  }
  EXPECT_TRUE(out.r.ok) << out.r.reason;
  out.alpha_final = policy->alpha();
  return out;
}

bool same_bits(const Vec& a, const Vec& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_identical(const RunOut& a, const RunOut& b) {
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (size_t k = 0; k < a.samples.size(); ++k) {
    const Sample &x = a.samples[k], &y = b.samples[k];
    ASSERT_TRUE(same_bits(x.z, y.z) && same_bits(x.u_h, y.u_h) && same_bits(x.u_r, y.u_r) &&
                same_bits(x.u_h_nominal, y.u_h_nominal) && same_bits(x.alpha, y.alpha))
        << "row " << k;
  }
  ASSERT_EQ(a.r.metrics.windows.size(), b.r.metrics.windows.size());
  for (size_t i = 0; i < a.r.metrics.windows.size(); ++i) {
    EXPECT_TRUE(same_bits(a.r.metrics.windows[i].J_h, b.r.metrics.windows[i].J_h));
    EXPECT_TRUE(same_bits(a.r.metrics.windows[i].J_r, b.r.metrics.windows[i].J_r));
    EXPECT_TRUE(same_bits(a.r.metrics.windows[i].E_u, b.r.metrics.windows[i].E_u));
  }
  EXPECT_TRUE(same_bits(a.r.metrics.E_u, b.r.metrics.E_u));
  EXPECT_TRUE(same_bits(a.r.metrics.final_state, b.r.metrics.final_state));
}

const char* const kAll[] = {"cgt", "lqr", "ncgt", "arbitrated", "switching"};

// ---- (a) a schedule that repeats task.ref_h changes nothing ----------------------------------

TEST(RefHSchedule, RepeatingTheTargetIsBitIdenticalToNoSchedule) {
  for (const char* kind : kAll) {
    SCOPED_TRACE(kind);
    Scenario with = mind_change(kind, 4);
    with.task.ref_h = v2(0.45, 0);  // ref_h != ref_r: the force law moves alpha
    with.task.ref_h_schedule = {{3.0, with.task.ref_h}};
    Scenario without = with;
    without.task.ref_h_schedule.clear();
    const bool fixed =
        std::string(kind) == "cgt" || std::string(kind) == "lqr" || std::string(kind) == "ncgt";
    expect_identical(simulate(with, fixed), simulate(without, fixed));
    if (fixed) expect_identical(simulate(with, false), simulate(without, false));
  }
}

// The same through the runner: summary.json (but for its machine figures) and the common
// columns of trajectory.csv (a schedule adds refh_* columns).
nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p);
  return nlohmann::json::parse(in);
}
std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(RefHSchedule, RunnerOutputWithARepeatedTargetMatchesNoSchedule) {
  const fs::path dir =
      fs::temp_directory_path() / ("phrisim_refh_" + std::to_string(std::random_device{}()));
  for (const char* kind : {"cgt", "switching"}) {
    SCOPED_TRACE(kind);
    ScenarioPoint with, without;
    with.scenario = mind_change(kind, 4);
    with.scenario.task.ref_h = v2(0.45, 0);
    with.scenario.task.ref_h_schedule = {{3.0, with.scenario.task.ref_h}};
    without.scenario = with.scenario;
    without.scenario.task.ref_h_schedule.clear();
    const PointOutcome a = run_point(with, dir / "with", {});
    const PointOutcome b = run_point(without, dir / "without", {});
    ASSERT_TRUE(a.ok && b.ok) << a.reason << b.reason;
    nlohmann::json ja = read_json(dir / "with" / "summary.json");
    nlohmann::json jb = read_json(dir / "without" / "summary.json");
    ja.erase("resources");
    jb.erase("resources");
    EXPECT_EQ(ja.dump(), jb.dump());
    const auto ta = lines_of(dir / "with" / "trajectory.csv");
    const auto tb = lines_of(dir / "without" / "trajectory.csv");
    ASSERT_EQ(ta.size(), tb.size());
    for (size_t i = 0; i < ta.size(); ++i) {
      // with: the same row followed by ",refh_1,refh_2" / ",0.45,0"
      ASSERT_EQ(ta[i].compare(0, tb[i].size(), tb[i]), 0) << "row " << i;
      EXPECT_EQ(ta[i].substr(tb[i].size()), i == 0 ? ",refh_1,refh_2" : ",0.45,0");
    }
  }
  fs::remove_all(dir);
}

// ---- (b) one run equals the two-phase run it replaces ------------------------------------

struct TwoPhase {
  RunOut one, p1, p2;
};

// Phase 1 until the change, phase 2 from its final state (and alpha: what plot_beyond.py
// carried with --set) with the new target. A force law needs no more: phase 1's last alpha
// already took in the effort of its last applied step, and the update at the change uses the
// direction of the step before (forward Euler), which phase 1 ran with.
TwoPhase two_phase(const Scenario& sc, bool closed_form) {
  const double t1 = sc.task.ref_h_schedule.at(0).first;
  TwoPhase tp;
  tp.one = simulate(sc, closed_form);
  Scenario s1 = sc;
  s1.task.ref_h_schedule.clear();
  s1.sim.duration = t1;
  s1.metrics.windows = {t1};
  tp.p1 = simulate(s1, closed_form);
  Scenario s2 = s1;
  s2.task.ref_h = sc.task.ref_h_schedule[0].second;
  s2.task.z0 = tp.p1.r.metrics.final_state;
  s2.controller.alpha = tp.p1.alpha_final;
  s2.sim.duration = sc.sim.duration - t1;
  s2.metrics.windows = {s2.sim.duration};
  tp.p2 = simulate(s2, closed_form);
  return tp;
}

// Largest deviation of a vector field over rows, relative to that field's largest magnitude.
double rel_dev(const std::vector<Sample>& a, size_t a0, const std::vector<Sample>& b, size_t b0,
               size_t count, Vec Sample::*field) {
  double dev = 0, scale = 0;
  for (size_t i = 0; i < count; ++i) {
    dev = std::max(dev, ((a[a0 + i].*field) - (b[b0 + i].*field)).cwiseAbs().maxCoeff());
    scale = std::max(scale, (b[b0 + i].*field).cwiseAbs().maxCoeff());
  }
  return dev / scale;
}

void expect_two_phase(const Scenario& sc, bool closed_form, double tol) {
  const TwoPhase tp = two_phase(sc, closed_form);
  const size_t n1 = tp.p1.samples.size() - 1;  // phase 1's last row is phase 2's first state
  ASSERT_EQ(tp.one.samples.size(), n1 + tp.p2.samples.size());
  // Before the change: the same run.
  EXPECT_EQ(rel_dev(tp.one.samples, 0, tp.p1.samples, 0, n1 + 1, &Sample::z), 0.0);
  EXPECT_EQ(rel_dev(tp.one.samples, 0, tp.p1.samples, 0, n1, &Sample::u_h), 0.0);
  // From the change on: phase 2.
  const size_t n2 = tp.p2.samples.size();
  EXPECT_LT(rel_dev(tp.one.samples, n1, tp.p2.samples, 0, n2, &Sample::z), tol);
  EXPECT_LT(rel_dev(tp.one.samples, n1, tp.p2.samples, 0, n2, &Sample::u_h), tol);
  EXPECT_LT(rel_dev(tp.one.samples, n1, tp.p2.samples, 0, n2, &Sample::u_r), tol);
  EXPECT_LT(rel_dev(tp.one.samples, n1, tp.p2.samples, 0, n2, &Sample::u_h_nominal), tol);
  for (size_t i = 0; i < n2; ++i)
    ASSERT_NEAR(tp.one.samples[n1 + i].alpha, tp.p2.samples[i].alpha, tol) << i;
  // Costs: the window ending at the change is phase 1's; the whole run is the sum.
  const WindowMetrics& w3 = tp.one.r.metrics.windows.at(0);
  const WindowMetrics& w8 = tp.one.r.metrics.windows.at(1);
  const WindowMetrics& c1 = tp.p1.r.metrics.windows.at(0);
  const WindowMetrics& c2 = tp.p2.r.metrics.windows.at(0);
  EXPECT_EQ(w3.J_h, c1.J_h);
  EXPECT_EQ(w3.J_r, c1.J_r);
  EXPECT_NEAR(w8.J_h, c1.J_h + c2.J_h, tol * (c1.J_h + c2.J_h));
  EXPECT_NEAR(w8.J_r, c1.J_r + c2.J_r, tol * (c1.J_r + c2.J_r));
  EXPECT_LT((tp.one.r.metrics.final_state - tp.p2.r.metrics.final_state).norm(),
            tol * tp.p2.r.metrics.final_state.norm());
  EXPECT_NEAR(tp.one.alpha_final, tp.p2.alpha_final, tol);
  // The change does something: phase 2 moves on from where phase 1 ended.
  EXPECT_GT(std::abs(tp.p2.r.metrics.final_state(0) - tp.p1.r.metrics.final_state(0)), 1e-3);
}

TEST(RefHSchedule, OneRunEqualsTwoPhasesInClosedForm) {
  for (const char* kind : {"cgt", "lqr", "ncgt"}) {
    SCOPED_TRACE(kind);
    expect_two_phase(mind_change(kind), true, 1e-12);
  }
}

TEST(RefHSchedule, OneRunEqualsTwoPhasesInTheSteppedLoop) {
  for (const char* kind : kAll) {
    SCOPED_TRACE(kind);
    expect_two_phase(mind_change(kind), false, 1e-12);
  }
}

// Alpha moves before the change too (the human already pulls away from the robot), so phase 2
// starts from an alpha the force law reached. Phase 2's first row then uses a direct solve at
// that alpha where the single run interpolates its table (relative error < 2e-8 for one step,
// docs/beyond-the-paper.md); everything else is the same.
TEST(RefHSchedule, OneRunEqualsTwoPhasesWhenAlphaMovesBeforeTheChange) {
  // (The switching one pulls less, so that it does not switch before the change: a restarted
  // phase 2 could not carry a blend or the hysteresis state.)
  for (const auto& [kind, pull] : {std::pair{"arbitrated", 0.45}, std::pair{"switching", 0.32}}) {
    SCOPED_TRACE(kind);
    Scenario sc = mind_change(kind);
    sc.task.ref_h = v2(pull, 0);
    const TwoPhase tp = two_phase(sc, false);
    EXPECT_GT(tp.p1.alpha_final, 0.21);  // it moved
    if (std::string(kind) == "switching") {
      EXPECT_LT(tp.p1.alpha_final, 0.5);  // the robot still leads
    }
    expect_two_phase(sc, false, 1e-9);
  }
}

// ---- (c) exactness of the closed form across a change -------------------------------------

// Hand gains (no Riccati solver involved): an LQR pair, whose set-points are the references.
ControllerGains hand_gains(const Game& g) { return support::hand_lqr_gains(g); }

// RK4 of [z; J_h; J_r] with the human's reference switching at t_sw, per step of h.
struct Rk4Out {
  Vec z;
  double J_h, J_r;
};
Rk4Out rk4(const Game& g, const ControllerGains& k, const Vec& ref2, double t_sw, double T,
           long steps) {
  const double h = T / static_cast<double>(steps);
  Vec y = Vec::Zero(4);
  for (long i = 0; i < steps; ++i) {
    // t_sw is on the RK4 grid: each step sees one target, the one in force at its start.
    const Vec rh = static_cast<double>(i) * h < t_sw - 0.5 * h ? g.ref_h : ref2;
    auto f = [&](const Vec& x) {
      const Vec z = x.head(2);
      const Vec uh = -k.K_h * (z - rh), ur = -k.K_r * (z - g.ref_r);
      Vec d(4);
      d.head(2) = g.A * z + g.Bh * uh + g.Br * ur;
      d(2) = (z - rh).dot(g.w.Qhh * (z - rh)) + (z - g.ref_r).dot(g.w.Qhr * (z - g.ref_r)) +
             uh.dot(g.w.Rh * uh);
      d(3) = (z - rh).dot(g.w.Qrh * (z - rh)) + (z - g.ref_r).dot(g.w.Qrr * (z - g.ref_r)) +
             ur.dot(g.w.Rr * ur);
      return d;
    };
    const Vec k1 = f(y), k2 = f(y + 0.5 * h * k1), k3 = f(y + 0.5 * h * k2), k4 = f(y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return {y.head(2), y(2), y(3)};
}

TEST(RefHSchedule, ClosedFormAcrossAChangeMatchesRk4AtEveryWindow) {
  Scenario sc = mind_change("lqr", 2);
  sc.task.ref_h = v2(1, 0);
  sc.task.ref_r = v2(0.5, 0);
  sc.task.ref_h_schedule = {{0.7, v2(-0.4, 0.1)}};
  sc.sim.output_dt = 0.1;
  sc.metrics.windows = {0.5, 0.7, 1.25, 2};  // before, at, inside after the change, the end
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  const ControllerGains k = hand_gains(g);
  Human human(sc.human, g, k, sc.sim.dt);
  std::vector<Sample> rows;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { rows.push_back(s); };
  const LoopResult r = run_closed_form(sc, g, k, human, out);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(rows.size(), 21u);
  for (size_t w = 0; w < sc.metrics.windows.size(); ++w) {
    const double T = sc.metrics.windows[w];
    const Rk4Out ref = rk4(g, k, sc.task.ref_h_schedule[0].second, 0.7, T, std::lround(T / 1e-4));
    SCOPED_TRACE(T);
    EXPECT_NEAR(r.metrics.windows[w].J_h, ref.J_h, 1e-9 * ref.J_h);
    EXPECT_NEAR(r.metrics.windows[w].J_r, ref.J_r, 1e-9 * ref.J_r);
    const size_t row = static_cast<size_t>(std::lround(T / 0.1));
    if (std::abs(static_cast<double>(row) * 0.1 - T) < 1e-12) {
      EXPECT_LT((rows[row].z - ref.z).norm(), 1e-10 * ref.z.norm());
    }
  }
  // The efforts aim at the new target from the change on.
  EXPECT_DOUBLE_EQ(rows[6].u_h(0), -(k.K_h * (rows[6].z - g.ref_h))(0));
  EXPECT_DOUBLE_EQ(rows[7].u_h(0), -(k.K_h * (rows[7].z - v2(-0.4, 0.1)))(0));
}

// A change between two output samples is evaluated exactly at its step: the coarse output
// grid shows the same states as the fine one.
TEST(RefHSchedule, ChangeOffTheOutputGridIsExact) {
  Scenario fine = mind_change("cgt", 5);
  fine.task.ref_h_schedule = {{3.037, v2(0.6, 0)}};
  Scenario coarse = fine;
  coarse.sim.output_dt = 0.1;
  coarse.metrics.windows = {3, 3.05, 5};
  fine.metrics.windows = coarse.metrics.windows;
  const RunOut a = simulate(fine, true), b = simulate(coarse, true);
  ASSERT_EQ(b.samples.size(), 51u);
  for (size_t j = 0; j < b.samples.size(); ++j)
    ASSERT_LT((b.samples[j].z - a.samples[j * 100].z).norm(), 1e-13) << j;
  for (size_t w = 0; w < 3; ++w) {
    EXPECT_NEAR(a.r.metrics.windows[w].J_h, b.r.metrics.windows[w].J_h,
                1e-13 * a.r.metrics.windows[w].J_h);
    EXPECT_NEAR(a.r.metrics.windows[w].J_r, b.r.metrics.windows[w].J_r,
                1e-13 * a.r.metrics.windows[w].J_r);
  }
}

// The ZOH stepped run converges to the closed form at first order, costs included.
TEST(RefHSchedule, SteppedRunConvergesToTheClosedFormAcrossTheChange) {
  for (const char* kind : {"cgt", "ncgt"}) {
    SCOPED_TRACE(kind);
    Scenario sc = mind_change(kind, 6);
    sc.task.ref_h_schedule = {{2.5, v2(0.6, 0)}};
    sc.sim.output_dt = 0.5;
    sc.metrics.windows = {2.5, 4.25, 6};
    const RunOut exact = simulate(sc, true);
    auto err = [&](double dt) {
      Scenario s = sc;
      s.sim.dt = dt;
      const RunOut r = simulate(s, false);
      double e = 0;
      for (size_t j = 0; j < r.samples.size(); ++j)
        e = std::max(e, (r.samples[j].z - exact.samples[j].z).norm());
      for (size_t w = 0; w < 3; ++w)
        e = std::max(e, std::abs(r.r.metrics.windows[w].J_h - exact.r.metrics.windows[w].J_h) /
                            exact.r.metrics.windows[w].J_h);
      return e;
    };
    const double e3 = err(1e-3), e4 = err(1e-4);
    EXPECT_GT(e3, 0);
    EXPECT_LT(e3, 1e-2);
    EXPECT_LT(e4, e3 / 7);  // first order: ~10x per decade
    EXPECT_GT(e4, e3 / 14);
  }
}

// ---- the step rule --------------------------------------------------------------------------

TEST(RefHSchedule, TakesEffectAtTheFirstSampleAtOrAfterT) {
  EXPECT_EQ(ref_h_schedule_step(3.0, 1e-3), 3000);  // 3.0 / 0.001 = 2999.9999999999995
  EXPECT_EQ(ref_h_schedule_step(0.3, 0.1), 3);      // 2.9999999999999996
  EXPECT_EQ(ref_h_schedule_step(3.0004, 1e-3), 3001);
  EXPECT_EQ(ref_h_schedule_step(3.0001, 1e-3), 3001);
  for (const double t : {3.0, 3.0004}) {
    Scenario sc = mind_change("arbitrated", 4);
    sc.task.ref_h_schedule = {{t, v2(0.6, 0)}};
    const RunOut r = simulate(sc, false);
    const size_t k = static_cast<size_t>(ref_h_schedule_step(t, 1e-3));
    EXPECT_EQ(r.samples[k - 1].ref_h(0), 0.3) << t;
    EXPECT_EQ(r.samples[k].ref_h(0), 0.6) << t;
    // Row k's efforts already aim at the new target (the human pushes towards it) ...
    EXPECT_LT(std::abs(r.samples[k - 1].u_h(0)), 0.05);
    EXPECT_GT(r.samples[k].u_h(0), 1.0);
    // ... and alpha starts to follow one step later (forward Euler on row k's effort).
    EXPECT_EQ(r.samples[k].alpha, 0.2);
    EXPECT_GT(r.samples[k + 1].alpha, 0.2);
  }
}

// ---- (d) CGT: both efforts vanish at the new shared reference -----------------------------

TEST(RefHSchedule, CgtEffortsVanishAtTheNewEquilibrium) {
  // Q_h = alpha Q_hh, Q_r = (1 - alpha) Q_rr with Q_hh = Q_rr diagonal: the position of z_ref
  // is alpha * 0.6 + (1 - alpha) * 0.3 (0.36 m at alpha 0.2).
  Scenario sc = mind_change("cgt", 40);
  sc.metrics.windows = {40};
  const RunOut r = simulate(sc, true);
  const Sample& last = r.samples.back();
  EXPECT_NEAR(last.z(0), 0.2 * 0.6 + 0.8 * 0.3, 1e-9);
  double peak = 0;
  for (const Sample& s : r.samples) peak = std::max(peak, std::abs(s.u_h(0)));
  EXPECT_GT(peak, 1.0);
  EXPECT_LT(std::abs(last.u_h(0)), 1e-9 * peak);
  EXPECT_LT(std::abs(last.u_r(0)), 1e-9 * peak);
  // Mid-way (t = 3.5 s) they do not vanish: the robot resists the new target.
  EXPECT_GT(std::abs(r.samples[3500].u_r(0)), 0.1);
  // With the force law alpha stalls where the pushing stops; the end point is that alpha's.
  Scenario arb = mind_change("arbitrated", 40);
  arb.metrics.windows = {40};
  const RunOut a = simulate(arb, false);
  EXPECT_GT(a.alpha_final, 0.3);
  EXPECT_NEAR(a.samples.back().z(0), a.alpha_final * 0.6 + (1 - a.alpha_final) * 0.3, 1e-6);
  EXPECT_LT(std::abs(a.samples.back().u_h(0)), 1e-6 * peak);
  EXPECT_LT(std::abs(a.samples.back().u_r(0)), 1e-6 * peak);
}

// ---- the pieces ----------------------------------------------------------------------------

TEST(RefHSchedule, GainTableSetPointsFollowTheReferencesWithoutASolve) {
  Scenario sc = mind_change("cgt");
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  Game g2 = g;
  g2.ref_h = v2(0.6, 0.05);
  for (const ControllerType type : {ControllerType::cgt, ControllerType::lqr}) {
    GainTable t(g, type, 0.05, 0.95, {0.2});
    t.set_references(g2.ref_h, g2.ref_r);
    // Between nodes: the table of the new references, within the table's bound.
    const TableError e = table_error(t, g2, {0.137, 0.5321, 0.8777});
    EXPECT_LT(e.max_rel, 2e-8) << e.worst;
    // At an exact alpha: the direct solve's gains bitwise, its set-point to rounding.
    InterpolatedGains ig;
    EXPECT_TRUE(t.eval(0.2, ig));
    const ControllerGains d = solve_controller(g2, type, 0.2);
    EXPECT_TRUE(same_bits(Vec(ig.K_h.reshaped()), Vec(d.K_h.reshaped())));
    EXPECT_LT((ig.s_h - d.s_h).norm(), 1e-15);
  }
}

TEST(RefHSchedule, DelayedHumanKnowsItsNewTargetAtOnce) {
  // delay 2 steps: u_k = -K (z_{k-2} - s_k); the set-point changes at the step of the change
  // while the perceived state stays two steps old.
  Scenario sc = mind_change("lqr");
  sc.human.delay = 2e-3;
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  ControllerGains robot = solve_controller(g, ControllerType::lqr, 0.2);
  Human h(sc.human, g, robot, 1e-3);
  const Vec z[] = {v2(0.1, 0), v2(0.2, 0.1), v2(0.25, 0.3), v2(0.27, 0.2)};
  const Mat K = robot.K_h;
  EXPECT_NEAR(h.effort(z[0])(0), (-K * (z[0] - sc.task.ref_h))(0), 1e-12);
  EXPECT_NEAR(h.effort(z[1])(0), (-K * (z[0] - sc.task.ref_h))(0), 1e-12);
  robot.set_references(v2(0.6, 0), sc.task.ref_r);
  h.set_references(v2(0.6, 0), robot);
  EXPECT_NEAR(h.effort(z[2])(0), (-K * (z[0] - v2(0.6, 0)))(0), 1e-12);
  EXPECT_NEAR(h.effort(z[3])(0), (-K * (z[1] - v2(0.6, 0)))(0), 1e-12);
  EXPECT_NEAR(h.nominal(z[3])(0), (-K * (z[3] - v2(0.6, 0)))(0), 1e-12);
}

TEST(RefHSchedule, HumanWithItsOwnBeliefMovesItsSetPoint) {
  // A human that believes in LQR while the robot runs CGT: its own LQR set-point is ref_h.
  Scenario sc = mind_change("cgt");
  sc.human.belief.type = ControllerType::lqr;
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  ControllerGains robot = solve_controller(g, ControllerType::cgt, 0.2);
  Human h(sc.human, g, robot, 1e-3);
  EXPECT_EQ(h.law_setpoint()(0), 0.3);
  robot.set_references(v2(0.6, 0), sc.task.ref_r);
  h.set_references(v2(0.6, 0), robot);
  EXPECT_EQ(h.law_setpoint()(0), 0.6);
  EXPECT_NEAR(h.nominal(v2(0.3, 0))(0), (-robot.K_h * (v2(0.3, 0) - robot.z_ref))(0), 1e-12);
  EXPECT_NEAR(robot.z_ref(0), 0.2 * 0.6 + 0.8 * 0.3, 1e-15);
}

TEST(RefHSchedule, ForceLawCanMoveOnceTheTargetsDiffer) {
  // ref_h = ref_r at first: without a schedule the law is a constant (a fixed policy), with
  // a later target that differs it is not.
  Scenario sc = mind_change("arbitrated");
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  EXPECT_FALSE(make_robot_policy(sc, g)->fixed());
  Scenario none = sc;
  none.task.ref_h_schedule.clear();
  EXPECT_TRUE(make_robot_policy(none, g)->fixed());
}

TEST(RefHSchedule, BadSchedulesAreInputErrors) {
  Scenario sc = mind_change("cgt");
  sc.task.ref_h_schedule = {{2.995, v2(0.6, 0)}, {3.0, v2(0.7, 0)}};
  sc.sim.dt = 0.01;  // both on step 300
  EXPECT_THROW(ref_h_changes(sc), InputError);
  sc.sim.dt = 1e-3;
  sc.task.ref_h_schedule = {{8.0, v2(0.6, 0)}};
  EXPECT_THROW(ref_h_changes(sc), InputError);
  sc.task.ref_h_schedule = {{1.0, Vec::Zero(3)}};
  EXPECT_THROW(ref_h_changes(sc), InputError);
  sc.task.ref_h_schedule = {{1.0, v2(std::nan(""), 0)}};
  EXPECT_THROW(ref_h_changes(sc), InputError);
  // An entry that repeats the target in force is no change.
  sc.task.ref_h_schedule = {{1.0, v2(0.3, 0)}, {2.0, v2(0.6, 0)}, {3.0, v2(0.6, 0)}};
  const std::vector<RefChange> c = ref_h_changes(sc);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].step, 2000);
}

}  // namespace
}  // namespace phrisim
