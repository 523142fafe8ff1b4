// Runs with controller.human_model: estimated, against the complete-information runs and the
// synthetic human's truth (issue 15's "Must show").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include <map>
#include <memory>
#include <vector>

#include "common/error.h"
#include "controllers/controllers.h"
#include "human_models/ioc.h"
#include "runner/runner.h"
#include "scenario/loader.h"
#include "sim/trajectory_table.h"

namespace phrisim {
namespace {

Game paper_game(double alpha_unused = 0) {
  (void)alpha_unused;
  Plant p{Mat::Constant(1, 1, 10.0), Mat::Constant(1, 1, 25.0), Mat::Zero(1, 1)};
  Weights w;
  w.Qhh = Vec(Vec::Zero(2)).asDiagonal();
  w.Qhh(0, 0) = 1;
  w.Qhh(1, 1) = 1e-4;
  w.Qrr = w.Qhh;
  w.Qhr = Mat::Zero(2, 2);
  w.Qrh = Mat::Zero(2, 2);
  w.Rh = Mat::Constant(1, 1, 5e-4);
  w.Rr = Mat::Constant(1, 1, 5e-4);
  Vec rh(2), rr(2);
  rh << 1, 0;
  rr << 0.5, 0;
  return make_game(p, w, rh, rr);
}

TEST(EstimatedCgt, InverseStepRecoversTheWeightsFromTheHumanGainAlone) {
  // The policy's CGT step: R_h assumed (= R_r here, as in the paper), K_r of the same joint
  // solution from K_h, then IOC's weight fit; the truth is the scenario's Qhh.
  const Game g = paper_game();
  for (double a : {0.2, 0.5, 0.9}) {
    const ControllerGains c = solve_cgt(g, a);
    ASSERT_TRUE(c.ok());
    const Mat K_r = (a / (1 - a)) * g.w.Rr.llt().solve(g.w.Rh * c.K_h);
    EXPECT_LT((K_r - c.K_r).norm() / c.K_r.norm(), 1e-9) << a;
    const WeightFit w = fit_weights(g, ControllerType::cgt, a, c.K_h, K_r);
    EXPECT_LT((w.Qhh - g.w.Qhh).norm() / g.w.Qhh.norm(), 1e-6) << a << "\n" << w.Qhh;
    EXPECT_NEAR(w.Rh(0, 0), g.w.Rh(0, 0), 1e-9) << a;
  }
}

// One point run in memory: summary and trajectory columns by name.
struct RunOut {
  nlohmann::ordered_json summary;
  std::map<std::string, std::vector<double>> col;
  double at(const std::string& c, double t) const {  // the sample at time t (output grid)
    const std::vector<double>& ts = col.at("t");
    size_t i = 0;
    while (i + 1 < ts.size() && ts[i] < t - 1e-9) ++i;
    return col.at(c)[i];
  }
};

RunOut run_text(const std::string& yaml, const std::vector<std::string>& set = {}) {
  const LoadedScenario ls = load_scenario_text(
      yaml, std::string(PHRISIM_SOURCE_DIR) + "/scenarios/estimation/t.yaml", set);
  // simulate_point owns the sink: it forwards to a table that outlives the run.
  struct Forward : TrajectorySink {
    TrajectoryTable* to;
    explicit Forward(TrajectoryTable* t) : to(t) {}
    void write(const Sample& s) override { to->write(s); }
  };
  std::unique_ptr<TrajectoryTable> table;
  RunOptions opt;
  PointOutcome o = simulate_point(ls.points.at(0), opt,
                                  [&](const TrajectoryColumns& cols) {
                                    table = std::make_unique<TrajectoryTable>(cols);
                                    return std::make_unique<Forward>(table.get());
                                  },
                                  {});
  EXPECT_TRUE(o.ok) << o.reason;
  RunOut r;
  r.summary = o.summary;
  if (table)
    for (size_t j = 0; j < table->header().size(); ++j)
      r.col[table->header()[j]] = table->column(j);
  return r;
}

// The paper's Sim 1 base; `estimated` adds the robot that estimates (rls, prior ref_h = ref_r).
std::string sim1(bool estimated, const std::string& extra = "") {
  std::string y = "extends: ../paper/base.yaml\nname: t\n";
  if (estimated) y += "controller:\n  human_model: {source: estimated, estimator: {kind: rls}}\n";
  return y + extra;
}

double rel(double a, double b) { return std::abs(a - b) / std::abs(b); }

TEST(EstimatedRun, CgtWrongPriorReachesTheCompleteInformationRun) {
  const RunOut known = run_text(sim1(false));
  const RunOut est = run_text(sim1(true));
  // By t = 3 s: the set-point within 1 mm, K_h within 1 % (the truth: the complete-information
  // CGT gain the synthetic human plays).
  EXPECT_NEAR(est.at("refh_est_1", 3.0), 1.0, 1e-3);
  const double kx = known.summary["controller"]["K_h"][0][0],
               kv = known.summary["controller"]["K_h"][0][1];
  const double ex = est.at("kh_est_1_1", 3.0) - kx, ev = est.at("kh_est_1_2", 3.0) - kv;
  EXPECT_LT(std::hypot(ex, ev) / std::hypot(kx, kv), 0.01);
  // The final state within 1 mm, J_h and J_r on [0, 10] within 5 %.
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(est.summary["final_state"][i].get<double>(),
                known.summary["final_state"][i].get<double>(), 1e-3);
  const auto& ck = known.summary["costs"]["10"];
  const auto& ce = est.summary["costs"]["10"];
  EXPECT_LT(rel(ce["J_h"], ck["J_h"]), 0.05);
  EXPECT_LT(rel(ce["J_r"], ck["J_r"]), 0.05);
  // The summary block against the truth.
  const auto& e = est.summary["estimation"];
  EXPECT_LT(std::abs(e["ref_h_error"][0].get<double>()), 1e-3);
  EXPECT_LT(e["gain_rel_error"].get<double>(), 0.01);
  EXPECT_TRUE(e["identifiable"].get<bool>());
  // re-solved while the estimate moves (min_change 1e-6), at most every 10 ms over 10 s
  EXPECT_GE(e["updates"].get<long>(), 1);
  EXPECT_LE(e["updates"].get<long>(), 1000);
  EXPECT_LE(e["t_converged"].get<double>(), 3.0);
  // The robot starts from its prior: the shared reference of ref_h = 0.5, K_r of the prior.
  EXPECT_EQ(est.col.at("refh_est_1")[0], 0.5);
}

TEST(EstimatedRun, NcgtFinalGainIsTheNashGain) {
  const RunOut known = run_text(sim1(false), {"controller.type=ncgt"});
  const RunOut est = run_text(sim1(true), {"controller.type=ncgt"});
  const double kx = known.summary["controller"]["K_r"][0][0],
               kv = known.summary["controller"]["K_r"][0][1];
  const double ex = est.col.at("kr_1_1").back() - kx, ev = est.col.at("kr_1_2").back() - kv;
  EXPECT_LT(std::hypot(ex, ev) / std::hypot(kx, kv), 1e-3);
  EXPECT_NEAR(est.col.at("refh_est_1").back(), 1.0, 1e-3);
}

TEST(EstimatedRun, NoisyEffortSetPointWithinFivePercent) {
  // White effort noise of 5 % of the human's initial effort (33.5 N).
  const RunOut est = run_text(sim1(true), {"human.noise.std=1.68", "human.noise.seed=7"});
  const double err = std::abs(est.summary["estimation"]["ref_h_error"][0].get<double>());
  EXPECT_LT(err, 0.05 * 1.0);
  EXPECT_LT(std::abs(est.at("refh_est_1", 3.0) - 1.0), 0.05);
}

TEST(EstimatedRun, AtRestNothingIsIdentifiedAndThePriorIsKept) {
  // Both targets at the start: nothing moves, the data never excite the law.
  for (const char* kind : {"rls", "observer"}) {
    const RunOut est =
        run_text(sim1(true), {"task.ref_h=[0, 0]", "task.ref_r=[0, 0]",
                              std::string("controller.human_model.estimator.kind=") + kind});
    const auto& e = est.summary["estimation"];
    EXPECT_FALSE(e["identifiable"].get<bool>()) << kind;
    EXPECT_EQ(e["updates"].get<long>(), 0) << kind;
    for (const char* c : {"refh_est_1", "kh_est_1_1", "kh_est_1_2", "kr_1_1", "kr_1_2"}) {
      const std::vector<double>& v = est.col.at(c);
      for (double x : v) ASSERT_EQ(x, v.front()) << kind << " " << c;  // bounded: unchanged
    }
  }
}

TEST(EstimatedRun, RlsFollowsAMindChangeWithinTwoSeconds) {
  // scenarios/beyond/mind_change_base.yaml (CGT alpha 0.2): the human's target moves from 0.3
  // to 0.6 m at t = 3 s; the robot is not told.
  const std::string y =
      "extends: ../beyond/mind_change_base.yaml\nname: t\ncontroller:\n  human_model: {source: "
      "estimated, estimator: {kind: rls}}\n";
  const RunOut est = run_text(y);
  EXPECT_NEAR(est.at("refh_est_1", 2.99), 0.3, 1e-3);
  for (double t = 5.0; t <= 8.0; t += 0.5)
    EXPECT_NEAR(est.at("refh_est_1", t), 0.6, 0.05 * 0.3) << t;
  const double tc = est.summary["estimation"]["t_converged"].get<double>();
  EXPECT_GE(tc, 3.0);
  EXPECT_LE(tc, 5.0);
  // The final state: the complete-information run's (the mind change known at once).
  const RunOut known = run_text("extends: ../beyond/mind_change_base.yaml\nname: t\n");
  EXPECT_NEAR(est.summary["final_state"][0].get<double>(),
              known.summary["final_state"][0].get<double>(), 1e-3);
}

TEST(EstimatedRun, ObserverFollowsAMindChangeWithinTwoSeconds) {
  // The same task with the observer (scenarios/estimation/mind_change_observer.yaml, its
  // default least-squares update): the estimated target inside the 5 % band of
  // estimation_summary.cc (5 % of |ref_h - ref_r| = 15 mm) from 5 s on, and K_h the synthetic
  // human's CGT gain (solved here from its weights, independent of the estimator).
  const RunOut est = run_text("extends: mind_change_observer.yaml\nname: t\n");
  EXPECT_NEAR(est.at("refh_est_1", 2.99), 0.3, 0.05 * 0.3);
  for (double t = 5.0; t <= 8.0; t += 0.5)
    EXPECT_NEAR(est.at("refh_est_1", t), 0.6, 0.05 * 0.3) << t;
  const double tc = est.summary["estimation"]["t_converged"].get<double>();
  EXPECT_GE(tc, 3.0);
  EXPECT_LE(tc, 5.0);
  Game g = paper_game();
  g.ref_h << 0.3, 0;
  g.ref_r << 0.3, 0;
  const ControllerGains cgt = solve_cgt(g, 0.2);
  ASSERT_TRUE(cgt.ok());
  Mat K(1, 2);
  K << est.col.at("kh_est_1_1").back(), est.col.at("kh_est_1_2").back();
  EXPECT_LT((K - cgt.K_h).norm() / cgt.K_h.norm(), 0.01) << K << " against " << cgt.K_h;
  const RunOut known = run_text("extends: ../beyond/mind_change_base.yaml\nname: t\n");
  EXPECT_NEAR(est.summary["final_state"][0].get<double>(),
              known.summary["final_state"][0].get<double>(), 1e-3);
}

TEST(EstimatedRun, EstimationPassesThroughAnEnergyTank) {
  // RobotPolicy::estimation() through the tank: a tank that never limits (far more energy
  // than the run uses) gives the run without one, estimation block included.
  const RunOut plain = run_text(sim1(true));
  const RunOut tank =
      run_text(sim1(true, "  energy_tank: {enabled: true, initial: 1e9, max: 2e9, min: 0.01}\n"));
  ASSERT_TRUE(tank.summary.contains("estimation"));
  EXPECT_EQ(tank.summary["estimation"], plain.summary["estimation"]);
  EXPECT_EQ(tank.col.at("refh_est_1"), plain.col.at("refh_est_1"));
}

TEST(EstimatedRun, UnwrittenPriorGainIsTheLqrGainOfTheRobotsWeights) {
  // Absent from the resolved scenario, computed when the policy is built: the same run as the
  // LQR gain of Qrr, Rr written out (the CARE solved here, printed to round-trip).
  const std::string file = std::string(PHRISIM_SOURCE_DIR) + "/scenarios/estimation/t.yaml";
  const LoadedScenario ls = load_scenario_text(sim1(true), file);
  EXPECT_TRUE(ls.points.at(0).scenario.controller.human_model.prior_gain.empty());
  const std::string yaml = ls.points.at(0).resolved_yaml();
  EXPECT_NE(yaml.find("prior: {ref_h: [0.5, 0]}"), std::string::npos) << yaml;  // no gain key
  EXPECT_EQ(yaml.find(", gain:"), std::string::npos) << yaml;
  const Game g = paper_game();
  const CareResult c = solve_care(g.A, g.Bh, g.w.Qrr, g.w.Rr);
  ASSERT_TRUE(c.ok());
  char buf[96];
  std::snprintf(buf, sizeof buf, "controller.human_model.prior.gain=[[%.17g, %.17g]]", c.K(0, 0),
                c.K(0, 1));
  const RunOut absent = run_text(sim1(true));
  const RunOut written = run_text(sim1(true), {buf});
  EXPECT_EQ(absent.col.at("kh_est_1_1"), written.col.at("kh_est_1_1"));
  EXPECT_EQ(absent.col.at("x_1"), written.col.at("x_1"));
}

// Nash gains of the paper's game under NCGT at alpha 0.5, solved here as a mutual best
// response (the coupled Riccati equations by iteration), independent of the runner.
void nash_gains(Mat& K_h, Mat& K_r) {
  const Game g = paper_game();
  const CombinedWeights cw = combine_weights(g.w, 0.5);
  K_h = solve_care(g.A, g.Bh, cw.Q_h, g.w.Rh).K;
  K_r = solve_care(g.A, g.Br, cw.Q_r, g.w.Rr).K;
  for (int it = 0; it < 500; ++it) {
    K_h = solve_care(g.A - g.Br * K_r, g.Bh, cw.Q_h, g.w.Rh).K;
    K_r = solve_care(g.A - g.Bh * K_h, g.Br, cw.Q_r, g.w.Rr).K;
  }
}

Mat row_of(const nlohmann::ordered_json& rows) {
  Mat K(1, 2);
  K << rows[0][0].get<double>(), rows[0][1].get<double>();
  return K;
}

TEST(EstimatedRun, HumanEstimatesTheRobotsGain) {
  // human.belief.source: estimated against a robot that plays the Nash gain it knows: the
  // human's estimate ends at the robot's true gain, and its best response at the Nash K_h.
  Mat Kh, Kr;
  nash_gains(Kh, Kr);
  const RunOut r =
      run_text(sim1(false, "human:\n  belief: {source: estimated}\n"), {"controller.type=ncgt"});
  const auto& e = r.summary.at("human_estimation");
  EXPECT_LT((row_of(e["K_r_est"]) - Kr).norm() / Kr.norm(), 1e-3) << e.dump();
  EXPECT_LT(e["gain_rel_error"].get<double>(), 1e-3);
  EXPECT_LT((row_of(e["K_h"]) - Kh).norm() / Kh.norm(), 1e-3) << e.dump();
  EXPECT_TRUE(e["identifiable"].get<bool>());
  EXPECT_GE(e["updates"].get<long>(), 1);
}

TEST(EstimatedRun, BothEstimatingInATrackingTaskReachTheNashGains) {
  // scenarios/estimation/both_estimating_tracking.yaml (Li et al. 2019's Sim 1 task): neither
  // player is told the other's law; the robot's estimate of K_h, its own K_r, the human's
  // estimate of K_r and its own K_h end at the Nash gains, solved here as a mutual best
  // response by iterating the two CAREs (independent of the estimators and of the loop).
  const Mat A = (Mat(2, 2) << 0, 1, 0, -10).finished();  // M 0.05 kg, D 0.5 N s/m
  const Mat B = (Mat(2, 1) << 0, 20).finished();
  const Mat Qh = Vec((Vec(2) << 10, 0.4).finished()).asDiagonal();
  const Mat Qr = Vec((Vec(2) << 15, 0.6).finished()).asDiagonal();
  const Mat R = Mat::Identity(1, 1);
  Mat Kh = solve_care(A, B, Qh, R).K, Kr = solve_care(A, B, Qr, R).K;
  for (int it = 0; it < 500; ++it) {
    Kh = solve_care(A - B * Kr, B, Qh, R).K;
    Kr = solve_care(A - B * Kh, B, Qr, R).K;
  }
  const RunOut r = run_text("extends: both_estimating_tracking.yaml\nname: t\n");
  auto last = [&](const char* a, const char* b) {
    Mat K(1, 2);
    K << r.col.at(a).back(), r.col.at(b).back();
    return K;
  };
  const Mat kh_est = last("kh_est_1_1", "kh_est_1_2"), kr = last("kr_1_1", "kr_1_2");
  EXPECT_LT((kh_est - Kh).norm() / Kh.norm(), 1e-3) << kh_est << " against " << Kh;
  EXPECT_LT((kr - Kr).norm() / Kr.norm(), 1e-3) << kr << " against " << Kr;
  const auto& he = r.summary.at("human_estimation");
  EXPECT_LT((row_of(he["K_r_est"]) - Kr).norm() / Kr.norm(), 1e-3) << he.dump();
  EXPECT_LT((row_of(he["K_h"]) - Kh).norm() / Kh.norm(), 1e-3) << he.dump();
  // The prior (t = 0) is far off: the test sees the convergence, not the prior.
  const Mat k0 = r.col.at("kh_est_1_1").front() * Mat::Ones(1, 1);
  EXPECT_GT(std::abs(k0(0, 0) - Kh(0, 0)) / Kh(0, 0), 0.5);
}

TEST(EstimatedRun, Ur5SetPointWithinFiveMillimetresByThreeSeconds) {
  // scenarios/estimation/ur5.yaml: MuJoCo, the wrist sensor's force, prior ref_h = ref_r.
  const RunOut est = run_text("extends: ur5.yaml\nname: t\n");
  for (double t = 3.0; t <= 10.0; t += 0.5) EXPECT_NEAR(est.at("refh_est_1", t), 0.6, 5e-3) << t;
  EXPECT_EQ(est.col.at("refh_est_1")[0], 0.3);
  EXPECT_TRUE(est.summary["estimation"]["identifiable"].get<bool>());
}

TEST(EstimatedRun, PriorGainReadsRowsAsTheContractWritesThem) {
  // interface.md: prior: {gain: [[...]]} (n rows of 2n); one flat list, row by row, is the same.
  const std::string base = sim1(true);
  const std::string file = std::string(PHRISIM_SOURCE_DIR) + "/scenarios/estimation/t.yaml";
  const Scenario rows =
      load_scenario_text(base, file, {"controller.human_model.prior.gain=[[30, 4.5]]"})
          .points.at(0)
          .scenario;
  const Scenario flat =
      load_scenario_text(base, file, {"controller.human_model.prior.gain=[30, 4.5]"})
          .points.at(0)
          .scenario;
  EXPECT_EQ(rows.controller.human_model.prior_gain, (std::vector<double>{30, 4.5}));
  EXPECT_EQ(flat.controller.human_model.prior_gain, rows.controller.human_model.prior_gain);
}

TEST(EstimatedRun, BadKeysNameTheirPlace) {
  const std::string base = sim1(true);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"controller.human_model.update_period=0.0015", "update_period"},
      {"controller.human_model.estimator.forgetting=1.5", "forgetting"},
      {"controller.human_model.prior.gain=[1, 2, 3]", "prior.gain"},
      {"controller.human_model.prior.gain=[[1, 2], [3]]", "prior.gain[1]"},
      {"controller.human_model.prior.gain=[[1, 2], [3, 4]]", "1 x 2"},
      {"controller.human_model.estimator.kind=kalman", "kind"},
      {"controller.type=switching", "fixed game"},
      {"human.belief={source: estimated, update_period: 0.0015}", "human.belief.update_period"},
      {"human.belief={source: estimated, prior: {gain: [1]}}", "human.belief.prior.gain"},
      {"human.belief={source: guessed}", "source"},
  };
  for (const auto& [set, what] : bad) {
    try {
      load_scenario_text(base, std::string(PHRISIM_SOURCE_DIR) + "/scenarios/estimation/t.yaml",
                         {set});
      ADD_FAILURE() << set << " was accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(what), std::string::npos) << m;
      EXPECT_NE(m.find(":"), std::string::npos) << m;
    }
  }
}

TEST(EstimatedRun, KnownIsTheDefault) {
  // source: known (written) is the run without the section, bit for bit.
  const RunOut a = run_text(sim1(false));
  const RunOut b = run_text(sim1(false, "controller:\n  human_model: {source: known}\n"));
  EXPECT_EQ(a.col.at("x_1"), b.col.at("x_1"));
  EXPECT_EQ(a.summary["costs"], b.summary["costs"]);
  EXPECT_EQ(b.col.count("refh_est_1"), 0u);
}

}  // namespace
}  // namespace phrisim
