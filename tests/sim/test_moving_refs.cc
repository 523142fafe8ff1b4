// Moving references (task.ref_h / ref_r trajectories): the profiles against their closed forms
// and finite differences, the table reader against hand-interpolated values and its errors,
// and the closed loop: a reference tracked by both players is a solution of the loop (zero
// steady error), and a start off the reference decays as the exact ZOH error dynamics
// (Phi - Gamma K)^k e0 and, to O(dt), as the continuous expm(A_cl t) e0.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "common/error.h"
#include "common/reference.h"
#include "runner/runner.h"
#include "scenario/loader.h"
#include "sim/linear_engine.h"
#include "support/errors.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

RefTrajectory min_jerk(double from, double to, double t0, double T) {
  RefTrajectory r;
  r.kind = RefTrajectory::Kind::min_jerk;
  r.from = Vec::Constant(1, from);
  r.to = Vec::Constant(1, to);
  r.t0 = t0;
  r.duration = T;
  return r;
}

TEST(MovingRefs, MinJerkIsItsClosedForm) {
  const RefTrajectory r = min_jerk(0.2, 0.7, 1.0, 2.0);
  for (double t : {0.0, 0.5, 1.0, 1.3, 2.0, 2.7, 3.0, 4.0}) {
    const double tau = std::clamp((t - 1.0) / 2.0, 0.0, 1.0);
    const double s = 10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5);
    const RefPoint q = eval_ref(r, t);
    EXPECT_NEAR(q.p(0), 0.2 + 0.5 * s, 1e-15) << t;
    // velocity and acceleration: central differences of the position's closed form
    const double h = 1e-5;
    auto p = [&](double x) { return eval_ref(r, x).p(0); };
    if (t > 1.0 && t < 3.0) {
      EXPECT_NEAR(q.v(0), (p(t + h) - p(t - h)) / (2 * h), 1e-8) << t;
      EXPECT_NEAR(q.a(0), (p(t + h) - 2 * p(t) + p(t - h)) / (h * h), 1e-4) << t;
    } else {
      EXPECT_EQ(q.v(0), 0.0);
      EXPECT_EQ(q.a(0), 0.0);
    }
  }
  // The profile's known peaks: v_max = 1.875 (to - from) / T at the midpoint.
  EXPECT_NEAR(eval_ref(r, 2.0).v(0), 1.875 * 0.5 / 2.0, 1e-15);
}

TEST(MovingRefs, SineAndMultisineDerivativesAreTheirDifferences) {
  RefTrajectory s;
  s.kind = RefTrajectory::Kind::sine;
  s.amplitude = Vec::Constant(1, 0.5);
  s.frequency = Vec::Constant(1, 0.2);
  s.phase = Vec::Constant(1, 0.3);
  s.offset = Vec::Constant(1, 0.1);
  RefTrajectory m;
  m.kind = RefTrajectory::Kind::multisine;
  for (double period : {8.0, 20.0, 37.0, 27.0})
    m.terms.push_back({Vec::Constant(1, 0.1), Vec::Constant(1, period), Vec::Zero(1)});
  for (double t : {0.0, 0.7, 3.1, 11.0}) {
    EXPECT_NEAR(eval_ref(s, t).p(0), 0.1 + 0.5 * std::sin(2 * kPi * 0.2 * t + 0.3), 1e-15);
    double ms = 0;
    for (double period : {8.0, 20.0, 37.0, 27.0}) ms += 0.1 * std::sin(2 * kPi * t / period);
    EXPECT_NEAR(eval_ref(m, t).p(0), ms, 1e-15);
    for (const RefTrajectory* r : {&s, &m}) {
      const double h = 1e-5;
      auto p = [&](double x) { return eval_ref(*r, x).p(0); };
      auto v = [&](double x) { return eval_ref(*r, x).v(0); };
      EXPECT_NEAR(eval_ref(*r, t).v(0), (p(t + h) - p(t - h)) / (2 * h), 1e-9);
      EXPECT_NEAR(eval_ref(*r, t).a(0), (v(t + h) - v(t - h)) / (2 * h), 1e-9);
    }
  }
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "phrisim_test_moving_refs";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p;
}

TEST(MovingRefs, TableInterpolatesLinearlyAndHoldsItsEnds) {
  const fs::path p = write_file("ok.csv", "t,x,y\n# comment\n0,0,1\n\n1, 2, 1\n3,2,-3\n");
  const RefTrajectory r = read_ref_table(p.string(), 2);
  ASSERT_EQ(r.t.size(), 3u);
  const RefPoint a = eval_ref(r, 0.25);
  EXPECT_DOUBLE_EQ(a.p(0), 0.5);
  EXPECT_DOUBLE_EQ(a.p(1), 1.0);
  EXPECT_DOUBLE_EQ(a.v(0), 2.0);
  EXPECT_DOUBLE_EQ(a.v(1), 0.0);
  const RefPoint b = eval_ref(r, 2.5);
  EXPECT_DOUBLE_EQ(b.p(0), 2.0);
  EXPECT_DOUBLE_EQ(b.p(1), -2.0);
  EXPECT_DOUBLE_EQ(b.v(1), -2.0);
  EXPECT_DOUBLE_EQ(eval_ref(r, -1).p(1), 1.0);  // held before the first row
  EXPECT_DOUBLE_EQ(eval_ref(r, 9).p(1), -3.0);  // and after the last
  EXPECT_EQ(eval_ref(r, 9).v(1), 0.0);
}

using support::error_of;

TEST(MovingRefs, BadTablesNameFileLineAndColumn) {
  const fs::path bad_num = write_file("bad_num.csv", "t,x\n0,0\n1, oops\n");
  EXPECT_NE(error_of([&] {
              read_ref_table(bad_num.string(), 1);
            }).find(bad_num.string() + ":3:4: error: expected a finite number, got 'oops'"),
            std::string::npos)
      << error_of([&] { read_ref_table(bad_num.string(), 1); });
  const fs::path order = write_file("order.csv", "t,x\n0,0\n1,1\n1,2\n");
  EXPECT_NE(error_of([&] {
              read_ref_table(order.string(), 1);
            }).find(order.string() + ":4:1: error: times must be strictly increasing"),
            std::string::npos);
  const fs::path cols = write_file("cols.csv", "t,x\n0,0,3\n");
  EXPECT_NE(error_of([&] {
              read_ref_table(cols.string(), 1);
            }).find(cols.string() + ":2:1: error: expected 2 columns"),
            std::string::npos);
  const fs::path one = write_file("one.csv", "t,x\n0,0\n");
  EXPECT_NE(error_of([&] { read_ref_table(one.string(), 1); }).find("at least two rows"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              read_ref_table("/nonexistent/refs.csv", 1);
            }).find("/nonexistent/refs.csv: error: cannot read the reference table"),
            std::string::npos);
}

// The paper's plant with a spring (K = 4 N/m, so that K p enters the feedforward) and unequal
// effort weights (so that the split is not one half).
std::string scenario(const std::string& task, const std::string& type = "ncgt",
                     double duration = 4) {
  const std::string T = std::to_string(duration);
  return "plant: {dof: 1, M: 10, D: 25, K: 4}\n"
         "weights: {Qhh: [1, 1e-4], Qrr: [1, 1e-4], Rh: 5e-4, Rr: 1e-3}\n"
         "controller: {type: " +
         type + ", alpha: 0.5}\nsim: {duration: " + T + ", dt: 0.001}\nmetrics: {windows: [" + T +
         "]}\n" + task;
}

TEST(MovingRefs, BadTrajectoriesAreInputErrorsAtTheirNode) {
  auto err = [](const std::string& task) {
    return error_of([&] { load_scenario_text(scenario(task), "s.yaml"); });
  };
  EXPECT_NE(err("task: {ref_h: {kind: spiral}}\n").find("s.yaml:6:22: error: task.ref_h.kind"),
            std::string::npos)
      << err("task: {ref_h: {kind: spiral}}\n");
  EXPECT_NE(err("task: {ref_h: {kind: sine, frequency: 1}}\n").find("`amplitude` is required"),
            std::string::npos);
  EXPECT_NE(err("task: {ref_h: {kind: sine, amplitude: 1, frequency: 1, f: 2}}\n")
                .find("s.yaml:6:56: error: unknown key 'f'"),
            std::string::npos)
      << err("task: {ref_h: {kind: sine, amplitude: 1, frequency: 1, f: 2}}\n");
  EXPECT_NE(err("task: {ref_h: {kind: sine, amplitude: [1, 2], frequency: 1}}\n")
                .find("task.ref_h.amplitude has 2 entries"),
            std::string::npos);
  EXPECT_NE(err("task: {ref_h: {kind: min_jerk, from: 0, to: 1, duration: 0}}\n")
                .find("task.ref_h.duration must be > 0"),
            std::string::npos);
  EXPECT_NE(err("task: {ref_h: {kind: multisine, terms: [{amplitude: 1, period: -2}]}}\n")
                .find("task.ref_h.terms[0].period must be > 0"),
            std::string::npos);
  EXPECT_NE(err("task: {ref_h: {kind: table, file: nope.csv}}\n").find("nope.csv: error: cannot"),
            std::string::npos);
  EXPECT_NE(err("task: {ref_h: {kind: sine, amplitude: 1, frequency: 1}, ref_h_schedule: [[1, "
                "[0, 0]]]}\n")
                .find("cannot be combined"),
            std::string::npos);
}

TEST(MovingRefs, ResolvedYamlLoadsBackBitForBit) {
  const fs::path table = write_file("rt.csv", "t,x\n0,0\n2,0.3\n4,0.1\n");
  for (const std::string& task :
       {std::string("task: {ref_h: {kind: sine, amplitude: 0.5, frequency: 0.2, phase: 0.1}, "
                    "ref_r: {kind: min_jerk, from: 0, to: 0.4, t0: 0.5, duration: 2}, "
                    "feedforward: 0.5}\n"),
        std::string("task: {ref_h: {kind: multisine, terms: [{amplitude: 0.1, period: 8}, "
                    "{amplitude: 0.2, period: 3, phase: 1}]}, ref_r: {kind: table, file: ") +
            table.string() + "}}\n"}) {
    const Scenario a = load_scenario_text(scenario(task), "s.yaml").points.at(0).scenario;
    const std::string yaml = scenario_to_yaml(a);
    const Scenario b = load_scenario_text(yaml, "r.yaml").points.at(0).scenario;
    EXPECT_EQ(scenario_difference(a, b), "") << yaml;
    ASSERT_TRUE(a.task.ref_h_traj.has_value());
  }
}

// The stepped run of a scenario text, every sample.
std::vector<Sample> run_text(const std::string& text, Simulation** keep = nullptr) {
  const Scenario sc = load_scenario_text(text, "s.yaml").points.at(0).scenario;
  static std::unique_ptr<Simulation> sim;
  sim = std::make_unique<Simulation>(sc, RunOptions{});
  EXPECT_FALSE(sim->closed_form);  // moving references always step
  std::vector<Sample> rows;
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { rows.push_back(s); };
  const LoopResult r = sim->run(sc, out);
  EXPECT_TRUE(r.ok) << r.reason;
  if (keep) *keep = sim.get();
  return rows;
}

TEST(MovingRefs, ASineTrackedByBothPlayersIsASolutionOfTheLoop) {
  // z0 = r(0) = [0, 2 pi 0.2 0.5]: with the feedforward the reference solves the closed loop,
  // so the error stays at the hold's O(dt^2) for every controller.
  const double w = 2 * kPi * 0.2;
  for (const char* type : {"ncgt", "lqr", "cgt"}) {
    const std::string text =
        scenario("task: {z0: [0, " + std::to_string(0.5 * w) +
                     "], ref_h: {kind: sine, amplitude: 0.5, frequency: 0.2}, ref_r: {kind: sine, "
                     "amplitude: 0.5, frequency: 0.2}}\n",
                 type);
    const std::vector<Sample> rows = run_text(text);
    ASSERT_EQ(rows.size(), 4001u);
    double worst = 0;
    for (const Sample& s : rows) {
      const double r = 0.5 * std::sin(w * s.t);
      worst = std::max(worst, std::abs(s.z(0) - r));
      EXPECT_NEAR(s.ref_h(0), r, 1e-15);
    }
    EXPECT_LT(worst, 1e-7) << type;  // 0.5 m amplitude; 1e-3 s step
    // The feedforward is shared by the effort weights (R_h = 5e-4, R_r = 1e-3: 2/3 human) and
    // sums to M a + D v + K p at the step's midpoint.
    const Sample& s = rows[1234];
    const double tm = s.t + 0.0005;
    const double f = 10 * (-0.5 * w * w * std::sin(w * tm)) + 25 * (0.5 * w * std::cos(w * tm)) +
                     4 * 0.5 * std::sin(w * tm);
    EXPECT_NEAR(s.u_h(0) + s.u_r(0), f, 1e-3) << type;
    EXPECT_NEAR(s.u_h(0) / (s.u_h(0) + s.u_r(0)), 2.0 / 3.0, 1e-3) << type;
  }
}

TEST(MovingRefs, AStartOffTheReferenceDecaysAsTheClosedLoopErrorDynamics) {
  const double w = 2 * kPi * 0.2;
  const std::string text = scenario(
      "task: {z0: [0.1, 0], ref_h: {kind: sine, amplitude: 0.5, frequency: 0.2}, ref_r: {kind: "
      "sine, amplitude: 0.5, frequency: 0.2}}\n");
  Simulation* sim = nullptr;
  const std::vector<Sample> rows = run_text(text, &sim);
  const Game& g = sim->game;
  const ControllerGains& k = sim->robot;
  const Mat K = k.K_h + k.K_r;
  const Mat Acl = g.A - g.Bh * K;
  // The exact ZOH map of the sampled loop: [z; u] held -> Phi, Gamma.
  Mat F = Mat::Zero(3, 3);
  F.topLeftCorner(2, 2) = g.A;
  F.topRightCorner(2, 1) = g.Bh;
  const Mat E = expm(F, 1e-3);
  const Mat Phi_cl = E.topLeftCorner(2, 2) - E.topRightCorner(2, 1) * K;
  Vec e0(2);
  e0 << 0.1, -0.5 * w;
  Vec e = e0;
  double worst_zoh = 0, worst_cont = 0;
  for (size_t j = 0; j < rows.size(); ++j) {
    const Sample& s = rows[j];
    Vec r(2);
    r << 0.5 * std::sin(w * s.t), 0.5 * w * std::cos(w * s.t);
    worst_zoh = std::max(worst_zoh, (s.z - r - e).norm());
    worst_cont = std::max(worst_cont, (s.z - r - expm(Acl, s.t) * e0).norm());
    e = Phi_cl * e;
  }
  EXPECT_LT(worst_zoh, 5e-7);   // the hold's O(dt^2) on a 0.33 error
  EXPECT_LT(worst_cont, 5e-3);  // sampled vs continuous feedback: O(dt)
  EXPECT_LT(
      (rows.back().z - Vec((Vec(2) << 0.5 * std::sin(w * 4), 0.5 * w * std::cos(w * 4)).finished()))
          .norm(),
      0.01 * e0.norm());  // the error dies out
}

TEST(MovingRefs, FeedforwardZeroIsFeedbackOnTheErrorOnly) {
  const std::string text = scenario(
      "task: {z0: [0, 0], ref_h: {kind: min_jerk, from: 0, to: 0.3, t0: 0.5, duration: 1}, "
      "ref_r: {kind: min_jerk, from: 0, to: 0.3, t0: 0.5, duration: 1}, feedforward: 0}\n",
      "ncgt", 14);
  Simulation* sim = nullptr;
  const std::vector<Sample> rows = run_text(text, &sim);
  const ControllerGains& k = sim->robot;
  for (size_t j : {0ul, 700ul, 1500ul, 3000ul}) {
    const Sample& s = rows[j];
    EXPECT_NEAR(s.u_r(0), (-k.K_r * (s.z - s.ref_r))(0), 1e-12);
    EXPECT_NEAR(s.u_h(0), (-k.K_h * (s.z - s.ref_h))(0), 1e-12);
  }
  // K = 4 N/m: without feedforward the end holds the stiffness's steady offset, which the
  // feedback (not a model of K) cannot remove: x_ss = (K_p,h + K_p,r) 0.3 / (K + K_p,h + K_p,r).
  const double kp = k.K_h(0, 0) + k.K_r(0, 0);
  EXPECT_NEAR(rows.back().z(0), kp * 0.3 / (4 + kp), 1e-5);
}

}  // namespace
}  // namespace phrisim

namespace phrisim {
namespace {

TEST(MovingRefs, TheUr5TracksASineToUnderAMillimetre) {
  // The paper's UR5 experiment (admittance along x), both partners on a 5 cm, 0.2 Hz sine with
  // the feedforward: the engine's joint-space dynamics and controller are not the linear plant,
  // yet the end effector stays within 1 mm of the reference.
  const double w = 2 * kPi * 0.2;
  const std::string text = std::string("extends: ") + PHRISIM_SOURCE_DIR +
                           "/scenarios/ur5/experiment.yaml\n"
                           "task: {z0: [0, " +
                           std::to_string(0.05 * w) +
                           "], ref_h: {kind: sine, amplitude: 0.05, frequency: 0.2}, ref_r: "
                           "{kind: sine, amplitude: 0.05, frequency: 0.2}}\n"
                           "sim: {duration: 5}\nmetrics: {windows: [5]}\n"
                           "sweep: {controller.type: [cgt, ncgt], controller.alpha: [0.5]}\n";
  const LoadedScenario l = load_scenario_text(text, "ur5_sine.yaml");
  ASSERT_EQ(l.points.size(), 2u);
  for (const ScenarioPoint& p : l.points) {
    Simulation sim(p.scenario, RunOptions{});
    double worst = 0;
    size_t n = 0;
    LoopOutputs out;
    out.on_output = [&](const Sample& s) {
      worst = std::max(worst, std::abs(s.z(0) - 0.05 * std::sin(w * s.t)));
      ++n;
    };
    const LoopResult r = sim.run(p.scenario, out);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(n, 5001u);
    EXPECT_LT(worst, 1e-3) << p.folder;
  }
}

}  // namespace
}  // namespace phrisim

namespace phrisim {
namespace {

TEST(MovingRefs, CgtSharedReferenceIsTheWeightedMeanOfTheMovingTargets) {
  // Different targets (the human's a sine, the robot's a min-jerk move), alpha 0.3, unequal
  // weights: both CGT efforts act on z - z_ref(t) with z_ref(t) = pinv(Q_gt) (alpha Q_hh r_h(t)
  // + (1 - alpha) Q_rr r_r(t)), written out here from the weights.
  const std::string text = std::string(
      "plant: {dof: 1, M: 10, D: 25, K: 0}\n"
      "weights: {Qhh: [1, 1e-3], Qrr: [3, 2e-3], Rh: 5e-4, Rr: 1e-3}\n"
      "controller: {type: cgt, alpha: 0.3}\n"
      "sim: {duration: 3, dt: 0.001}\nmetrics: {windows: [3]}\n"
      "task: {ref_h: {kind: sine, amplitude: 0.4, frequency: 0.5}, ref_r: {kind: min_jerk, "
      "from: 0, to: 0.2, t0: 0.5, duration: 1.5}, feedforward: 0}\n");
  Simulation* sim = nullptr;
  const std::vector<Sample> rows = run_text(text, &sim);
  const ControllerGains& k = sim->robot;
  const Mat Qh = 0.3 * Vec((Vec(2) << 1, 1e-3).finished()).asDiagonal().toDenseMatrix();
  const Mat Qr = 0.7 * Vec((Vec(2) << 3, 2e-3).finished()).asDiagonal().toDenseMatrix();
  const Mat Qgt_inv = (Qh + Qr).inverse();
  const double w = 2 * kPi * 0.5;
  for (size_t j : {0ul, 400ul, 900ul, 1600ul, 2999ul}) {
    const Sample& s = rows[j];
    Vec rh(2), rr(2);
    rh << 0.4 * std::sin(w * s.t), 0.4 * w * std::cos(w * s.t);
    const double tau = std::clamp((s.t - 0.5) / 1.5, 0.0, 1.0);
    rr << 0.2 * (10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5)),
        0.2 * 30 * tau * tau * (1 - tau) * (1 - tau) / 1.5;
    const Vec z_ref = Qgt_inv * (Qh * rh + Qr * rr);
    EXPECT_NEAR(s.u_r(0), (-k.K_r * (s.z - z_ref))(0), 1e-9) << s.t;
    EXPECT_NEAR(s.u_h(0), (-k.K_h * (s.z - z_ref))(0), 1e-9) << s.t;
    EXPECT_NEAR((s.ref_r - rr).norm(), 0, 1e-12) << s.t;
  }
}

}  // namespace
}  // namespace phrisim
