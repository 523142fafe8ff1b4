// The synthetic human: each imperfection against its closed form or its statistics, the order
// of the pipeline, belief mismatch and the IOC-fitted law.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>

#include "closed_loop.h"
#include "common/error.h"
#include "human_models/human.h"
#include "runner/from_scenario.h"

namespace phrisim {
namespace {

constexpr double kDt = 1e-3;

struct World {
  Game g = test::identifiable_game_1dof();
  ControllerGains robot = solve_cgt(g, 0.5);
};

Human make(const HumanSpec& spec, const World& s = World{}) {
  return Human(spec, s.g, s.robot, kDt, fitted_weights(spec));
}

// A state at which the law is `u` (1 DOF): z = s + [u / -K(0), 0].
Vec state_for_effort(const Human& h, double u) {
  Vec z = h.law_setpoint();
  z(0) += -u / h.law_gain()(0, 0);
  return z;
}

TEST(Human, IdealIsTheNominal) {
  const World s;
  Human h = make({}, s);
  EXPECT_TRUE(h.is_ideal());
  EXPECT_TRUE((h.law_gain().array() == s.robot.K_h.array()).all());
  for (int k = 0; k < 50; ++k) {
    const Vec z = test::v2(std::sin(0.3 * k), std::cos(0.7 * k));
    const Vec u = h.effort(z), un = h.nominal(z);
    EXPECT_EQ(u(0), un(0));
    EXPECT_DOUBLE_EQ(un(0), (-s.robot.K_h * (z - s.robot.z_ref))(0));
  }
}

TEST(Human, AnyImperfectionMakesItNonIdeal) {
  auto with = [](auto edit) {
    HumanSpec sp;
    edit(sp);
    return make(sp).is_ideal();
  };
  EXPECT_FALSE(with([](HumanSpec& s) { s.noise.std = 0.1; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.delay = 0.002; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.lag = 0.01; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.saturation = 100; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.rate_limit = 1000; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.belief.type = ControllerType::lqr; }));
  EXPECT_FALSE(with([](HumanSpec& s) { s.belief.alpha = 0.9; }));
  // A belief equal to the robot's game, and a delay that rounds to 0 steps, are no mismatch.
  EXPECT_TRUE(with([](HumanSpec& s) {
    s.belief.type = ControllerType::cgt;
    s.belief.alpha = 0.5;
  }));
  EXPECT_TRUE(with([](HumanSpec& s) { s.delay = 0.00049; }));
  HumanSpec sp;
  sp.delay = 0.0126;
  EXPECT_EQ(make(sp).delay_steps(), 13);
}

TEST(Human, DelayShiftsTheResponseByExactlyTheDelay) {
  HumanSpec delayed;
  delayed.delay = 0.0126;  // 13 steps
  Human h = make(delayed), ref = make({});
  std::vector<Vec> states, ref_u;
  for (int k = 0; k < 400; ++k) {
    states.push_back(test::v2(std::sin(0.01 * k) + 0.3, std::cos(0.013 * k)));
    ref_u.push_back(ref.effort(states.back()));
  }
  for (int k = 0; k < 400; ++k) {
    const Vec u = h.effort(states[k]);
    const Vec expect = ref_u[k >= 13 ? k - 13 : 0];  // the initial state before the delay
    EXPECT_EQ(u(0), expect(0)) << k;
  }
}

TEST(Human, LagIsFirstOrderWithTheStatedTimeConstant) {
  const double tau = 0.05, c = 7.0;
  HumanSpec sp;
  sp.lag = tau;
  Human h = make(sp);
  const Vec z = state_for_effort(h, c);  // a step of the command to c at t = 0
  int cross = -1;
  for (int k = 0; k < 300; ++k) {
    const double u = h.effort(z)(0);
    // The exact lag response at the end of step k to the held command (ZOH).
    EXPECT_NEAR(u, c * (1 - std::exp(-(k + 1) * kDt / tau)), 1e-12) << k;
    if (cross < 0 && u >= c * (1 - std::exp(-1.0))) cross = k;
  }
  EXPECT_LE(std::abs(cross * kDt - tau), kDt + 1e-12);  // 63.2 % at tau within a step

  // Sinusoidal command: steady-state gain 1 / sqrt(1 + (w tau)^2).
  Human hs = make(sp);
  const double w = 2 * std::numbers::pi * 5;
  double peak = 0;
  for (int k = 0; k < 4000; ++k) {
    const double u = hs.effort(state_for_effort(hs, std::sin(w * k * kDt)))(0);
    if (k > 2000) peak = std::max(peak, std::abs(u));
  }
  EXPECT_NEAR(peak, 1 / std::sqrt(1 + w * w * tau * tau), 0.01);
}

TEST(Human, SaturationAfterLag) {
  HumanSpec sp;
  sp.lag = 0.05;
  sp.saturation = 10;
  Human h = make(sp);
  const Vec z = state_for_effort(h, 100);
  for (int k = 0; k < 300; ++k)
    EXPECT_NEAR(h.effort(z)(0), std::min(10.0, 100 * (1 - std::exp(-(k + 1) * kDt / 0.05))), 1e-10);
}

TEST(Human, SaturationNeverExceedsTheBound) {
  HumanSpec sp;
  sp.noise.std = 50;
  sp.saturation = 10;
  Human h = make(sp);
  double peak = 0;
  for (int k = 0; k < 5000; ++k) {
    const Vec z = test::v2(std::sin(0.002 * k), 0);
    const double u = h.effort(z)(0);
    ASSERT_LE(std::abs(u), 10.0);
    peak = std::max(peak, std::abs(u));
  }
  EXPECT_EQ(peak, 10.0);
}

TEST(Human, RateLimitIsObeyedFromZero) {
  HumanSpec sp;
  sp.noise.std = 50;
  sp.rate_limit = 200;  // N/s: 0.2 N per step
  Human h = make(sp);
  double prev = 0, max_step = 0;
  for (int k = 0; k < 5000; ++k) {
    const double u = h.effort(test::v2(0.1, 0))(0);
    ASSERT_LE(std::abs(u - prev), 0.2 + 1e-12) << k;
    max_step = std::max(max_step, std::abs(u - prev));
    prev = u;
  }
  EXPECT_NEAR(max_step, 0.2, 1e-12);
}

struct Stats {
  double mean = 0, std = 0;
};
Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v / x.size();
  for (double v : x) s.std += (v - s.mean) * (v - s.mean) / (x.size() - 1);
  s.std = std::sqrt(s.std);
  return s;
}
double autocorr(const std::vector<double>& x, int lag) {
  const Stats s = stats(x);
  double c = 0;
  for (size_t i = 0; i + lag < x.size(); ++i) c += (x[i] - s.mean) * (x[i + lag] - s.mean);
  return c / ((x.size() - lag) * s.std * s.std);
}

std::vector<double> noise_samples(const HumanSpec& sp, int steps) {
  Human h = make(sp);
  const Vec z = h.law_setpoint();  // the law is exactly 0 here: u = noise
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) out.push_back(h.effort(z)(0));
  return out;
}

TEST(HumanNoise, WhiteHasTheStatedStdAndIsReproducible) {
  HumanSpec sp;
  sp.noise.std = 2.5;
  sp.noise.seed = 42;
  const int N = 40000;
  const std::vector<double> x = noise_samples(sp, N);
  const Stats s = stats(x);
  EXPECT_NEAR(s.std / 2.5, 1.0, 4 / std::sqrt(2.0 * N));
  EXPECT_NEAR(s.mean, 0.0, 4 * 2.5 / std::sqrt(N));
  EXPECT_NEAR(autocorr(x, 1), 0.0, 4 / std::sqrt(N));
  EXPECT_EQ(noise_samples(sp, 1000), std::vector<double>(x.begin(), x.begin() + 1000));
  sp.noise.seed = 43;
  EXPECT_NE(noise_samples(sp, 1000), std::vector<double>(x.begin(), x.begin() + 1000));
}

TEST(HumanNoise, OuHasStationaryStdAndCorrelationTime) {
  HumanSpec sp;
  sp.noise.std = 1.5;
  sp.noise.kind = NoiseSpec::Kind::ou;
  sp.noise.tau = 0.02;  // 20 steps
  sp.noise.seed = 9;
  const std::vector<double> x = noise_samples(sp, 400000);  // 20000 correlation times
  EXPECT_NEAR(stats(x).std / 1.5, 1.0, 0.03);
  EXPECT_NEAR(autocorr(x, 20), std::exp(-1.0), 0.03);
  EXPECT_NEAR(autocorr(x, 1), std::exp(-1.0 / 20), 0.01);
  EXPECT_EQ(noise_samples(sp, 500), std::vector<double>(x.begin(), x.begin() + 500));
  // The first sample is already stationary: over many seeds, N(0, std^2).
  std::vector<double> first;
  for (uint64_t seed = 1; seed <= 4000; ++seed) {
    sp.noise.seed = seed;
    first.push_back(noise_samples(sp, 1)[0]);
  }
  EXPECT_NEAR(stats(first).std / 1.5, 1.0, 0.05);
}

TEST(HumanBelief, MismatchPlaysTheBelievedGame) {
  const World s;
  struct Case {
    std::optional<ControllerType> type;
    std::optional<double> alpha;
    ControllerGains expect;
  } cases[] = {
      {ControllerType::lqr, std::nullopt, solve_lqr(s.g, 0.5)},
      {std::nullopt, 0.9, solve_cgt(s.g, 0.9)},
      {ControllerType::ncgt, 0.2, solve_ncgt(s.g, 0.2)},
  };
  for (const Case& c : cases) {
    ASSERT_TRUE(c.expect.ok());
    HumanSpec sp;
    sp.belief.type = c.type;
    sp.belief.alpha = c.alpha;
    Human h = make(sp, s);
    EXPECT_FALSE(h.is_ideal());
    EXPECT_LT(test::rel(h.law_gain(), c.expect.K_h), 1e-12);
    EXPECT_LT((h.law_setpoint() - c.expect.s_h).norm(), 1e-12);
    const Vec z = test::v2(0.2, -0.1);
    EXPECT_NEAR(h.effort(z)(0), c.expect.u_h(z)(0), 1e-9);
    EXPECT_EQ(h.nominal(z)(0), s.robot.u_h(z)(0));  // the nominal stays the robot's game
  }
  // An LQR belief aims at ref_h with Q_h = alpha Qhh + (1 - alpha) Qrh.
  HumanSpec sp;
  sp.belief.type = ControllerType::lqr;
  EXPECT_EQ(make(sp, s).law_setpoint(), s.g.ref_h);
}

TEST(HumanBelief, FollowsTheRobotWhenNotFixed) {
  const World s;
  Human ideal = make({}, s);
  const ControllerGains lqr = solve_lqr(s.g, 0.5);
  ideal.set_robot_gains(lqr);
  EXPECT_TRUE(ideal.is_ideal());
  EXPECT_TRUE((ideal.law_gain().array() == lqr.K_h.array()).all());

  HumanSpec sp;
  sp.belief.type = ControllerType::lqr;  // alpha follows the robot
  Human h = make(sp, s);
  h.set_robot_gains(solve_cgt(s.g, 0.9));
  EXPECT_LT(test::rel(h.law_gain(), solve_lqr(s.g, 0.9).K_h), 1e-12);
}

std::filesystem::path write_fit(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::path(::testing::TempDir()) / name;
  std::ofstream(p) << text;
  return p;
}

TEST(HumanIoc, PlaysTheBeliefGameWithTheFittedWeights) {
  const World s;
  HumanSpec sp;
  sp.model = "ioc";
  sp.fit = write_fit("human_fit.yaml",
                     "ioc:\n  game: cgt\n  weights: {Qhh: [[2, 0], [0, 0.5]], Rh: [[0.05]]}\n")
               .string();
  Human h = make(sp, s);
  Game fitted = s.g;
  fitted.w.Qhh = test::v2(2, 0.5).asDiagonal();
  fitted.w.Rh = Mat::Constant(1, 1, 0.05);
  const ControllerGains expect = solve_cgt(fitted, 0.5);
  EXPECT_FALSE(h.is_ideal());
  EXPECT_LT(test::rel(h.law_gain(), expect.K_h), 1e-12);
  EXPECT_LT((h.law_setpoint() - expect.z_ref).norm(), 1e-12);
  EXPECT_GT(test::rel(h.law_gain(), s.robot.K_h), 0.01);
  // The robot's own weights in the fit: the same law as the ideal human.
  sp.fit = write_fit("same_fit.yaml", "ioc:\n  weights: {Qhh: [1, 0.5], Rh: 0.05}\n").string();
  EXPECT_LT(test::rel(make(sp, s).law_gain(), s.robot.K_h), 1e-10);
}

TEST(HumanIoc, BadFitOrSpecIsAnInputError) {
  HumanSpec sp;
  sp.model = "ioc";
  EXPECT_THROW(make(sp), InputError);  // no fit path
  sp.fit = "/nonexistent/fit.yaml";
  EXPECT_THROW(make(sp), InputError);
  sp.fit = write_fit("fit_2dof.yaml", "ioc:\n  weights: {Qhh: [1, 1, 1, 1], Rh: 1}\n").string();
  try {
    make(sp);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("2 DOF, the scenario 1"), std::string::npos) << e.what();
  }
  HumanSpec bad;
  bad.model = "robot";
  EXPECT_THROW(make(bad), InputError);
  bad = {};
  bad.noise.std = -1;
  EXPECT_THROW(make(bad), InputError);
  bad = {};
  bad.saturation = 0;
  EXPECT_THROW(make(bad), InputError);
}

}  // namespace
}  // namespace phrisim
