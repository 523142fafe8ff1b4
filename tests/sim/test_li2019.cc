// scenarios/li2019 (Li et al., Nature Machine Intelligence 2019) against the numbers of issue
// 18: the Nash gains of both simulations (computed independently of phrisim), and what the
// sharing rule must show: in S1 the robot's observer learns the human's Nash gain, in S2 the
// robot's gain follows the Nash gain of each C and takes over the work when C rises.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "common/error.h"
#include "controllers/controllers.h"
#include "runner/runner.h"
#include "scenario/loader.h"

namespace phrisim {
namespace {

const std::string kDir = std::string(PHRISIM_SOURCE_DIR) + "/scenarios/li2019/";

Scenario load(const std::string& file) { return load_scenario(kDir + file).points.at(0).scenario; }

void expect_gain(const Mat& K, double k1, double k2, double rel, const std::string& what) {
  EXPECT_NEAR(K(0, 0), k1, rel * std::abs(k1)) << what;
  EXPECT_NEAR(K(0, 1), k2, rel * std::abs(k2)) << what;
}

// The gains, rounded to the digits given: within half a unit of the last one.
void expect_rounded(const Mat& K, const char* k1, const char* k2, const std::string& what) {
  for (int j = 0; j < 2; ++j) {
    const std::string text = j == 0 ? k1 : k2;
    const size_t dot = text.find('.');
    const int decimals = dot == std::string::npos ? 0 : static_cast<int>(text.size() - dot - 1);
    EXPECT_NEAR(K(0, j), std::stod(text), 0.5 * std::pow(10.0, -decimals)) << what << " " << j;
  }
}

TEST(Li2019, S1NashGainsAreThePapers) {
  const Scenario sc = load("s1.yaml");
  const ControllerGains g = solve_ncgt(scenario_game(sc), sc.controller.alpha);
  ASSERT_TRUE(g.ok()) << g.message;
  expect_rounded(g.K_h, "1.4671", "0.2551", "human");
  expect_rounded(g.K_r, "2.6744", "0.4439", "robot");
}

TEST(Li2019, S2NashGainsAtBothCAreThePapers) {
  Scenario sc = load("s2.yaml");
  const ControllerGains a = solve_ncgt(scenario_game(sc), sc.controller.alpha);
  ASSERT_TRUE(a.ok()) << a.message;
  expect_rounded(a.K_h, "9.0056", "11.494", "human, C = diag(120, 60)");
  expect_rounded(a.K_r, "1.0493", "0.929", "robot, C = diag(120, 60)");
  // C = diag(300, 150): the robot's own weight C - Q_h = diag(200, 100), i.e. Qrr = 2 of it.
  ASSERT_EQ(sc.controller.sharing.C_schedule.size(), 1u);
  const Mat c2 = sc.controller.sharing.C_schedule[0].second;
  EXPECT_EQ(c2, Mat(Vec((Vec(2) << 300, 150).finished()).asDiagonal()));
  sc.weights.Qrr = 2 * (c2 - 0.5 * sc.weights.Qhh);
  const ControllerGains b = solve_ncgt(scenario_game(sc), sc.controller.alpha);
  ASSERT_TRUE(b.ok()) << b.message;
  expect_rounded(b.K_h, "3.9332", "3.5159", "human, C = diag(300, 150)");
  expect_rounded(b.K_r, "10.7457", "11.8647", "robot, C = diag(300, 150)");
}

struct RunRows {
  std::vector<Sample> rows;
  std::vector<std::string> columns;
  size_t col(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return i;
    ADD_FAILURE() << "no column " << name;
    return 0;
  }
  double at(size_t row, const std::string& name) const { return rows[row].extras[col(name)]; }
};

RunRows run(const Scenario& sc) {
  Simulation sim(sc, RunOptions{});
  RunRows r;
  r.columns = sim.engine->extra_columns();
  for (const std::string& c : sim.policy->extra_columns()) r.columns.push_back(c);
  LoopOutputs out;
  out.on_output = [&](const Sample& s) { r.rows.push_back(s); };
  const LoopResult res = sim.run(sc, out);
  EXPECT_TRUE(res.ok) << res.reason;
  return r;
}

TEST(Li2019, S1TheObserverLearnsTheHumansNashGain) {
  const Scenario sc = load("s1.yaml");
  const RunRows r = run(sc);
  ASSERT_EQ(r.rows.size(), 12001u);
  double worst = 0;
  for (size_t k = 10000; k < r.rows.size(); ++k) {
    worst = std::max(worst, std::abs(r.at(k, "kh_est_1_1") / 1.4671 - 1));
    worst = std::max(worst, std::abs(r.at(k, "kh_est_1_2") / 0.2551 - 1));
  }
  EXPECT_LT(worst, 0.05);
  // and the robot's gain has reached its own Nash gain
  expect_gain(Mat((Mat(1, 2) << r.at(12000, "kr_1_1"), r.at(12000, "kr_1_2")).finished()), 2.6744,
              0.4439, 0.02, "robot at t = 12 s");
  EXPECT_EQ(r.at(12000, "sharing_failures"), 0.0);
}

double rms(const RunRows& r, double t0, double t1, bool human) {
  double s = 0;
  long n = 0;
  for (const Sample& x : r.rows)
    if (x.t >= t0 && x.t < t1) {
      const double u = human ? x.u_h(0) : x.u_r(0);
      s += u * u;
      ++n;
    }
  return std::sqrt(s / static_cast<double>(n));
}

TEST(Li2019, S2TheRobotFollowsEachNashGainAndTakesOverTheWork) {
  const Scenario sc = load("s2.yaml");
  const RunRows r = run(sc);
  ASSERT_EQ(r.rows.size(), 40001u);
  auto gain = [&](size_t k) {
    return Mat((Mat(1, 2) << r.at(k, "kr_1_1"), r.at(k, "kr_1_2")).finished());
  };
  expect_gain(gain(19900), 1.0493, 0.929, 0.10, "robot at t = 19.9 s");
  expect_gain(gain(39900), 10.7457, 11.8647, 0.05, "robot at t = 39.9 s");
  const double h1 = rms(r, 10, 20, true), h2 = rms(r, 30, 40, true);
  const double r1 = rms(r, 10, 20, false), r2 = rms(r, 30, 40, false);
  EXPECT_LT(h2, h1);
  EXPECT_GT(r2, r1);
  EXPECT_EQ(r.at(40000, "sharing_failures"), 0.0);
}

TEST(Li2019, SharingUpdatePeriodIsOnTheStepGrid) {
  try {
    load_scenario_text(
        "extends: " + kDir + "s1.yaml\ncontroller: {sharing: {update_period: 0.0015}}\n", "x.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(
        std::string(e.what()).find("x.yaml:2:39: error: controller.sharing.update_period must "
                                   "be a whole multiple of the time step dt"),
        std::string::npos)
        << e.what();
  }
}

TEST(Li2019, SharingNeedsANashGame) {
  try {
    load_scenario_text("extends: " + kDir + "s1.yaml\ncontroller: {type: cgt}\n", "x.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.sharing needs type: ncgt"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace phrisim
