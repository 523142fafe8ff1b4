// Interaction safety (issue 16, docs/safety.md): the energy balance against physics, E_h
// against trapezoid integration of the trajectory, the analytic gain-scale boundary against
// simulation, the spectral radius against a loop matrix built here by hand in another layout,
// the math.md worked example, the energy tank's bounds, and the positive-real check against a
// dense sweep of a closed-form transfer function.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "runner/runner.h"
#include "runner/safety.h"
#include "scenario/loader.h"
#include "sim/linear_engine.h"
#include "sim/stability.h"
#include "sim/trajectory_table.h"

namespace phrisim {
namespace {

const std::string kBase =
    std::string("extends: ") + PHRISIM_SOURCE_DIR + "/scenarios/paper/base.yaml\n";

struct Outcome {
  nlohmann::ordered_json summary;
  std::unique_ptr<TrajectoryTable> table;
  const std::vector<double>& col(const std::string& name) const {
    const auto& h = table->header();
    for (size_t j = 0; j < h.size(); ++j)
      if (h[j] == name) return table->column(j);
    throw std::runtime_error("no column " + name);
  }
};

// Forwards to a table the caller keeps (simulate_point destroys its sink).
class Forward : public TrajectorySink {
 public:
  explicit Forward(TrajectoryTable* t) : t_(t) {}
  void write(const Sample& s) override { t_->write(s); }

 private:
  TrajectoryTable* t_;
};

Outcome run(const std::vector<std::string>& sets, bool stepped = false) {
  const LoadedScenario l =
      load_scenario_text(kBase, std::string(PHRISIM_SOURCE_DIR) + "/tests/inline.yaml", sets);
  RunOptions opt;
  opt.stepped = stepped;
  Outcome r;
  const PointOutcome o = simulate_point(l.points.at(0), opt,
                                        [&](const TrajectoryColumns& c) {
                                          r.table = std::make_unique<TrajectoryTable>(c);
                                          return std::make_unique<Forward>(r.table.get());
                                        },
                                        {});
  r.summary = o.summary;
  return r;
}

Scenario load(const std::vector<std::string>& sets) {
  return load_scenario_text(kBase, std::string(PHRISIM_SOURCE_DIR) + "/tests/inline.yaml", sets)
      .points.at(0)
      .scenario;
}

double trapezoid(const std::vector<double>& t, const std::vector<double>& a,
                 const std::vector<double>& b) {
  double s = 0;
  for (size_t i = 1; i < t.size(); ++i)
    s += 0.5 * (t[i] - t[i - 1]) * (a[i] * b[i] + a[i - 1] * b[i - 1]);
  return s;
}

TEST(Energy, ClosedFormBalanceAndTrapezoid) {
  const Outcome r = run({"metrics.energy=true"});
  ASSERT_EQ(r.summary["status"], "ok");
  ASSERT_EQ(r.summary["solution"], "closed_form");
  const auto& e = r.summary["energy"];
  const double Eh = e["E_h"], Er = e["E_r"], Ed = e["E_dissipated"], dK = e["dE_kinetic"];
  // Physics: the work of both efforts is stored or dissipated by the damper (K = 0 here).
  EXPECT_LT(std::abs(Eh + Er - dK - Ed), 1e-9 * (std::abs(Eh) + std::abs(Er)));
  EXPECT_LT(std::abs(e["balance_error"].get<double>()), 1e-9);
  EXPECT_GT(Ed, 0);
  // E_h is the integral of uh_1 * v_1 (trapezoid of the 1 ms rows).
  const double trap = trapezoid(r.col("t"), r.col("uh_1"), r.col("v_1"));
  EXPECT_NEAR(Eh, trap, 1e-4 * std::abs(Eh));
  EXPECT_NEAR(Er, trapezoid(r.col("t"), r.col("ur_1"), r.col("v_1")), 1e-4 * std::abs(Er));
  // The power columns are the products.
  for (size_t i = 0; i < r.table->rows(); i += 997)
    EXPECT_EQ(r.col("P_h")[i], r.col("uh_1")[i] * r.col("v_1")[i]);
}

TEST(Energy, SteppedBalanceWithDelayArmMassAndStiffness) {
  const Outcome r = run({"metrics.energy=true", "human.delay=0.02", "human.arm_mass=2",
                         "plant.K=30", "human.noise.std=1", "human.lag=0.01"});
  ASSERT_EQ(r.summary["status"], "ok");
  ASSERT_EQ(r.summary["solution"], "stepped");
  const auto& e = r.summary["energy"];
  EXPECT_LT(std::abs(e["balance_error"].get<double>()), 1e-6);
  // Independent: the work of the held efforts is u_k (x_{k+1} - x_k), summed from the rows.
  const auto &x = r.col("x_1"), &uh = r.col("uh_1"), &v = r.col("v_1");
  double W = 0;
  for (size_t k = 0; k + 1 < x.size(); ++k) W += uh[k] * (x[k + 1] - x[k]);
  EXPECT_NEAR(e["E_h"].get<double>(), W, 1e-9 * std::abs(W));
  // Stored energy with the arm's mass: (10 + 2) v^2 / 2 + 30 x^2 / 2.
  const double xe = x.back(), ve = v.back();
  EXPECT_NEAR(e["dE_kinetic"].get<double>(), 0.5 * 12 * ve * ve, 1e-12);
  EXPECT_NEAR(e["dE_potential"].get<double>(), 0.5 * 30 * xe * xe, 1e-9);
  // The sensor measures u_h - m_a a: with a = (v_{k+1} - v_k) / dt.
  const auto& f = r.col("f_meas_1");
  for (size_t k = 1; k < 2000; k += 111)
    EXPECT_NEAR(f[k], uh[k - 1] - 2 * (v[k] - v[k - 1]) / 1e-3, 1e-9 * (1 + std::abs(f[k])));
}

TEST(GainScale, ScheduleMultipliesTheLawPiecewiseLinearly) {
  // [[0, 1], [5, 3]]: 2 at t = 2.5 s, 3 from 5 s on; the same state, the unscaled human's law.
  const Scenario sc = load({"human.gain_scale=[[0, 1], [5, 3]]"}), plain = load({});
  const Game g = scenario_game(sc);
  const ControllerGains robot = solve_scenario_gains(sc, g);
  Human scaled(sc.human, g, robot, 1e-3), unscaled(plain.human, g, robot, 1e-3);
  EXPECT_FALSE(scaled.is_ideal());
  const Vec z = (Vec(2) << 0.3, -0.2).finished();
  for (long k = 0; k <= 6000; ++k) {
    const Vec a = scaled.effort(z), b = unscaled.effort(z);
    const double want = k <= 5000 ? 1 + 2 * (k * 1e-3) / 5 : 3.0;
    if (k % 1250 == 0) {
      EXPECT_NEAR(a(0), want * b(0), 1e-12 * std::abs(b(0))) << k;
    }
  }
}

TEST(Energy, OffByDefaultLeavesOutputsAlone) {
  const Outcome a = run({}), b = run({"metrics.energy=false"});
  EXPECT_EQ(a.table->header(), b.table->header());
  EXPECT_FALSE(a.summary.contains("energy"));
  EXPECT_FALSE(a.summary.contains("stability"));
}

// The stacked loop built here in the state-delay layout [z_k; z_{k-1}; ...; z_{k-d}; y_{k-1};
// p_k] (math.md), for a 1-DOF plant: the lag y_k = a y_{k-1} + (1 - a) (-K_h z_{k-d}), the
// sensor p_{k+1} = p_k + g (u_k - p_k) with the plant driven by p_k when `sensor`.
double hand_radius(const Mat& Phi, const Mat& Gam, const Mat& Kh, const Mat& Kr, int d, double a,
                   bool sensor, double g) {
  const int iz = 2 * (d + 1), iy = iz, ip = iy + 1, N = ip + 1;
  Mat T = Mat::Zero(N, N);
  // u_k as a row over the state.
  Mat U = Mat::Zero(1, N);
  U.block(0, 2 * d, 1, 2) = -(1 - a) * Kh;
  U(0, iy) = a;
  T.topLeftCorner(2, 2) = Phi - Gam * Kr;
  if (sensor)
    T.block(0, ip, 2, 1) += Gam;
  else
    T.topRows(2) += Gam * U;
  for (int i = 1; i <= d; ++i) T.block(2 * i, 2 * (i - 1), 2, 2).setIdentity();
  T.row(iy) = U;
  T.row(ip) = g * U;
  T(ip, ip) += 1 - g;
  Eigen::EigenSolver<Mat> es(T, false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

TEST(Stability, SpectralRadiusMatchesHandBuiltStateDelayLoop) {
  for (const char* type : {"cgt", "lqr", "ncgt"})
    for (int d : {0, 1, 7, 50})
      for (int variant = 0; variant < 3; ++variant) {  // plain, lag 20 ms, UR5 sensor filter
        std::vector<std::string> sets = {std::string("controller.type=") + type,
                                         "human.delay=" + std::to_string(d * 1e-3)};
        if (variant == 1) sets.push_back("human.lag=0.02");
        if (variant == 2) {
          sets.push_back("sim.engine=mujoco");
          sets.push_back("sim.sensor.filter_tau=0.005");
        }
        const Scenario sc = load(sets);
        const Game g = scenario_game(sc);
        const ControllerGains robot = solve_scenario_gains(sc, g);
        const Human human(sc.human, g, robot, sc.sim.dt);
        const SampledLoop L = scenario_sampled_loop(sc, robot.K_r, human);
        const ZohSystem z = zoh_discretise(L.A, L.B, 1e-3);
        const double a = variant == 1 ? std::exp(-1e-3 / 0.02) : 0.0;
        const double gs = variant == 2 ? 1 - std::exp(-1e-3 / 0.005) : 1.0;
        for (double s : {1.0, 10.0, 40.0}) {
          const double mine = sampled_spectral_radius(L, s);
          const double hand =
              hand_radius(z.Ad, z.Bd, s * human.law_gain(), robot.K_r, d, a, variant == 2, gs);
          EXPECT_NEAR(mine, hand, 1e-9) << type << " d=" << d << " s=" << s << " v=" << variant;
        }
      }
}

// A random 1-DOF loop: mass-damper-spring, a stabilising robot PD, a human PD (its damping may
// be negative), a 1 or 2 ms step; lag and sensor filter by variant.
SampledLoop random_loop(std::mt19937& rng, int d, int variant) {
  std::uniform_real_distribution<double> U(0, 1);
  const double m = 0.5 + 20 * U(rng), damp = 50 * U(rng), k = U(rng) < 0.5 ? 0 : 100 * U(rng);
  SampledLoop L;
  L.A = (Mat(2, 2) << 0, 1, -k / m, -damp / m).finished();
  L.B = (Mat(2, 1) << 0, 1 / m).finished();
  L.K_r = (Mat(1, 2) << 500 * U(rng), 100 * U(rng)).finished();
  L.K_h = (Mat(1, 2) << 1 + 100 * U(rng), -5 + 35 * U(rng)).finished();
  L.dt = U(rng) < 0.5 ? 1e-3 : 2e-3;
  L.delay_steps = d;
  if (variant == 1) L.lag_pole = std::exp(-L.dt / (0.005 + 0.05 * U(rng)));
  if (variant == 2) {
    L.sensor_lag = true;
    L.sensor_gain = U(rng) < 0.3 ? 1.0 : -std::expm1(-L.dt / (0.001 + 0.01 * U(rng)));
  }
  return L;
}

// The spectral radius of the stacked matrix by long-double eigenvalues.
long double radius_ld(const SampledLoop& L, double s) {
  using LD = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::EigenSolver<LD> es(LD(sampled_loop_matrix(L, s).cast<long double>()), false);
  return es.eigenvalues().cwiseAbs().maxCoeff();
}

// The fast max_gain_scale (the first zero of 1 + s g on the unit circle) against the dense
// search (double eigenvalues of the whole stacked matrix, bisection) over random loops, and
// against long-double eigenvalues of the stacked matrix 1e-8 either side of it.
TEST(Stability, FastMaxGainScaleMatchesDenseEigenvalues) {
  std::mt19937 rng(16);
  int checked = 0, bounded = 0;
  for (int d : {0, 1, 5, 50})
    for (int variant = 0; variant < 3; ++variant)
      for (int rep = 0; rep < 12; ++rep) {
        const SampledLoop L = random_loop(rng, d, variant);
        const auto fast = max_gain_scale_sampled(L), dense = max_gain_scale_sampled_dense(L);
        const std::string what = "d=" + std::to_string(d) + " v=" + std::to_string(variant) +
                                 " rep=" + std::to_string(rep);
        ASSERT_EQ(fast.has_value(), dense.has_value()) << what;
        ++checked;
        if (!fast) continue;
        // Double-precision eigenvalues of these non-normal matrices (clusters near z = 1) carry
        // errors up to ~1e-8 in the radius near the boundary, so the dense search lands within
        // ~3e-6 of the crossing (the long-double check below is the tight one).
        EXPECT_NEAR(*fast, *dense, 1e-5 * *dense) << what;
        if (*fast == 0) continue;
        ++bounded;
        // In long double the stacked matrix is stable 1e-8 below the fast value, unstable above.
        EXPECT_LT(radius_ld(L, *fast * (1 - 1e-8)), 1.0L) << what;
        EXPECT_GT(radius_ld(L, *fast * (1 + 1e-8)), 1.0L) << what;
      }
  EXPECT_EQ(checked, 144);
  EXPECT_GT(bounded, 100);  // most random loops have a finite boundary
}

// A 6-DOF diagonal task is six 1-DOF loops (two distinct), a coupled 2-DOF one goes the dense
// way: both equal the dense search on the whole loop.
TEST(Stability, FastMaxGainScaleOnGroups) {
  std::mt19937 rng(7);
  for (int d : {0, 5, 50}) {
    const SampledLoop a = random_loop(rng, d, 2);
    SampledLoop b = random_loop(rng, d, 2);
    b.dt = a.dt;
    b.sensor_gain = a.sensor_gain;
    SampledLoop L = a;
    const int n = 6;
    L.A = Mat::Zero(2 * n, 2 * n);
    L.B = Mat::Zero(2 * n, n);
    L.K_h = Mat::Zero(n, 2 * n);
    L.K_r = Mat::Zero(n, 2 * n);
    for (int i = 0; i < n; ++i) {
      const SampledLoop& q = i < 3 ? a : b;
      for (int r : {0, 1}) {
        for (int c : {0, 1}) L.A(r * n + i, c * n + i) = q.A(r, c);
        L.B(r * n + i, i) = q.B(r, 0);
        L.K_h(i, r * n + i) = q.K_h(0, r);
        L.K_r(i, r * n + i) = q.K_r(0, r);
      }
    }
    const auto fast = max_gain_scale_sampled(L), dense = max_gain_scale_sampled_dense(L);
    ASSERT_TRUE(fast && dense) << d;
    EXPECT_NEAR(*fast, *dense, 1e-5 * *dense) << d;
    EXPECT_LT(radius_ld(L, *fast * (1 - 1e-8)), 1.0L) << d;
    EXPECT_GT(radius_ld(L, *fast * (1 + 1e-8)), 1.0L) << d;
    // Coupled: a position coupling between DOF 1 and 2.
    L.A(n + 0, 1) = 0.3 * L.A(n + 0, 0) - 1.0;
    L.A(n + 1, 0) = 0.3 * L.A(n + 1, 1) - 1.0;
    const auto fc = max_gain_scale_sampled(L), dc = max_gain_scale_sampled_dense(L);
    ASSERT_EQ(fc.has_value(), dc.has_value()) << d;
    if (fc) {
      EXPECT_NEAR(*fc, *dc, 1e-5 * *dc) << d;  // the dense search per group and on the whole
    }
  }
}

// The positive-real check on the DOF groups equals the one on the whole G(jw).
TEST(PositiveReal, GroupsEqualTheWholeTransferMatrix) {
  std::mt19937 rng(3);
  for (int rep = 0; rep < 5; ++rep) {
    const SampledLoop a = random_loop(rng, 0, 0), b = random_loop(rng, 0, 0);
    Mat A = Mat::Zero(4, 4), B = Mat::Zero(4, 2), Kr = Mat::Zero(2, 4);
    for (int i = 0; i < 2; ++i) {
      const SampledLoop& q = i == 0 ? a : b;
      for (int r : {0, 1}) {
        for (int c : {0, 1}) A(r * 2 + i, c * 2 + i) = q.A(r, c);
        B(r * 2 + i, i) = q.B(r, 0);
        Kr(i, r * 2 + i) = q.K_r(0, r);
      }
    }
    const PositiveRealResult f = positive_real_check(A, B, Kr, 1e-3, 3e3),
                             g = positive_real_check_dense(A, B, Kr, 1e-3, 3e3);
    EXPECT_NEAR(f.min_re, g.min_re, 1e-12 * (1 + std::abs(g.min_re))) << rep;
    EXPECT_NEAR(f.omega, g.omega, 1e-6 * g.omega) << rep;
    EXPECT_EQ(f.passive(), g.passive());
  }
}

TEST(Stability, WorkedExampleOfMathMd) {
  // Paper plant, LQR for both (alpha 0.5), dt 1 ms, 50 ms delay: the boundary is s ~ 30.0.
  const Scenario sc = load({"controller.type=lqr", "human.delay=0.05"});
  const nlohmann::ordered_json r = stability_report(sc);
  ASSERT_TRUE(r["max_gain_scale"].is_number());
  EXPECT_NEAR(r["max_gain_scale"].get<double>(), 30.0, 0.05);
  EXPECT_TRUE(r["max_gain_scale_continuous"].is_null());  // no delay: any stiffness is stable
}

// The analytic boundary is the simulated one: 0.95 s* stays bounded for 60 s, 1.05 s* diverges
// (status diverged, exit 1 in the CLI). Growth at 1.05 s* is slow without a delay (the
// boundary then comes from the 1 ms sampling), so the run is long enough to leave 1e6.
TEST(Stability, MaxGainScaleIsTheSimulatedBoundary) {
  for (const char* type : {"cgt", "lqr", "ncgt"})
    for (const char* delay : {"0", "0.05"}) {
      const std::vector<std::string> base = {std::string("controller.type=") + type,
                                             std::string("human.delay=") + delay, "sim.duration=60",
                                             "metrics.windows=[60]", "sim.output_dt=0.1"};
      const nlohmann::ordered_json rep = stability_report(load(base));
      ASSERT_TRUE(rep["max_gain_scale"].is_number()) << type << " " << delay;
      const double s = rep["max_gain_scale"];
      for (double f : {0.95, 1.05}) {
        std::vector<std::string> sets = base;
        sets.push_back("human.gain_scale=" + std::to_string(f * s));
        const Outcome r = run(sets);
        if (f < 1) {
          EXPECT_EQ(r.summary["status"], "ok") << type << " " << delay << " s=" << f * s;
          EXPECT_LT(std::abs(r.col("x_1").back()), 10.0);  // bounded
        } else {
          EXPECT_EQ(r.summary["status"], "diverged") << type << " " << delay << " s=" << f * s;
          EXPECT_TRUE(r.summary.contains("t_diverged"));
        }
      }
    }
}

TEST(Stability, GrowthRateOfALongRunIsTheSpectralRadius) {
  // Unstable at 1.02 s*: the envelope of |v| grows like rho^k.
  const std::vector<std::string> base = {"controller.type=lqr", "human.delay=0.05",
                                         "sim.duration=20", "metrics.windows=[20]"};
  const Scenario sc0 = load(base);
  const double s = stability_report(sc0)["max_gain_scale"].get<double>() * 1.02;
  std::vector<std::string> sets = base;
  sets.push_back("human.gain_scale=" + std::to_string(s));
  const Outcome r = run(sets, true);
  const Scenario sc = load(sets);
  const Game g = scenario_game(sc);
  const ControllerGains robot = solve_scenario_gains(sc, g);
  const Human human(sc.human, g, robot, sc.sim.dt);
  const double rho = sampled_spectral_radius(scenario_sampled_loop(sc, robot.K_r, human), s);
  ASSERT_GT(rho, 1);
  // Peaks of |v| over two windows of 2 s, 10 s apart (after the start-up transient).
  const auto& v = r.col("v_1");
  auto peak = [&](size_t from) {
    double m = 0;
    for (size_t i = from; i < from + 2000 && i < v.size(); ++i) m = std::max(m, std::abs(v[i]));
    return m;
  };
  ASSERT_GE(v.size(), 18001u);
  const double measured = std::log(peak(16000) / peak(6000)) / 10000.0;
  EXPECT_NEAR(measured, std::log(rho), 0.02 * std::log(rho));
}

// On the UR5 (MuJoCo, one-step sensor lag in the analysis) within 10 %: bounded for 30 s at
// 0.9 s*, stopped by the growing oscillation at 1.1 s* (the arm's limits end it before |z|
// reaches 1e6: torque saturation or lost tracking, status failed). The human and the robot aim
// at the start pose, which is displaced by 2 cm, so the efforts start small.
TEST(Stability, Ur5BoundaryWithinTenPercent) {
  const std::vector<std::string> base = {
      "sweep={}",          "controller.type=cgt", "controller.alpha=0.2",
      "human.delay=0.05",  "task.ref_h=[0, 0]",   "task.ref_r=[0, 0]",
      "task.z0=[0.02, 0]", "sim.duration=30",     "metrics.windows=[30]",
      "sim.output_dt=0.01"};
  const std::string file = std::string(PHRISIM_SOURCE_DIR) + "/scenarios/ur5/experiment.yaml";
  const nlohmann::ordered_json rep =
      stability_report(load_scenario(file, base).points.at(0).scenario);
  ASSERT_TRUE(rep["sensor_lag"].get<bool>());
  const double s = rep["max_gain_scale"];
  for (double f : {0.9, 1.1}) {
    std::vector<std::string> sets = base;
    sets.push_back("human.gain_scale=" + std::to_string(f * s));
    const PointOutcome o = simulate_point(
        load_scenario(file, sets).points.at(0), {},
        [](const TrajectoryColumns& c) { return std::make_unique<TrajectoryTable>(c); }, {});
    if (f < 1)
      EXPECT_TRUE(o.ok) << o.reason;
    else
      EXPECT_FALSE(o.ok) << "bounded at 1.1 s* = " << f * s;
  }
}

TEST(Tank, LargeTankEqualsNoTankBitForBit) {
  const std::vector<std::string> base = {"human.delay=0.02", "metrics.energy=true",
                                         "human.gain_scale=[[0, 1], [5, 3]]"};
  std::vector<std::string> tank = base;
  tank.push_back("controller.energy_tank={enabled: true, initial: 1e6, max: 2e6, min: 0}");
  const Outcome a = run(base, true), b = run(tank, true);
  ASSERT_EQ(b.summary["energy"]["tank_limited_steps"], 0);
  for (const char* c : {"x_1", "v_1", "uh_1", "ur_1", "P_h", "P_r", "E_obs"})
    EXPECT_EQ(a.col(c), b.col(c)) << c;
  EXPECT_EQ(a.summary["costs"], b.summary["costs"]);
}

TEST(Tank, StaysAboveMinAndBoundsTheRobotsInjection) {
  const std::vector<std::string> sets = {
      "controller.type=lqr",
      "human.delay=0.05",
      "metrics.energy=true",
      "human.gain_scale=[[0, 1], [10, 60]]",
      "sim.duration=30",
      "metrics.windows=[30]",
      "controller.energy_tank={enabled: true, initial: 0.5, max: 1, min: 0.01}"};
  const Outcome r = run(sets);
  const auto& T = r.col("E_tank");
  for (double x : T) ASSERT_GE(x, 0.01);
  // Above max by at most one step's inflow.
  double inflow = 0;
  const auto& P = r.col("P_r");
  for (double p : P) inflow = std::max(inflow, -p * 1e-3);
  for (double x : T) ASSERT_LE(x, 1 + inflow + 1e-12);
}

// The largest s of the stable interval that contains s = 1 (a free mass without the robot's
// spring is marginal at s = 0): doubling, then bisection on the spectral radius.
double stable_up_to(const SampledLoop& L) {
  EXPECT_LT(sampled_spectral_radius(L, 1.0), 1.0);
  double lo = 1, hi = 2;
  while (sampled_spectral_radius(L, hi) < 1) lo = hi, hi *= 2;
  while (hi - lo > 1e-9 * hi) {
    const double mid = 0.5 * (lo + hi);
    (sampled_spectral_radius(L, mid) < 1 ? lo : hi) = mid;
  }
  return lo;
}

// Why the tank cannot bound the stiffening run (docs/safety.md): the robot side is passive at
// the human port and the robot's effort raises the boundary. Removing it entirely (K_r = 0,
// the most a tank could hold back) or keeping only its damper lowers the gain scale the loop
// survives, so no gain scale is unstable only because of the robot's effort.
TEST(Tank, TheRobotsEffortRaisesTheBoundary) {
  for (const char* type : {"cgt", "lqr", "ncgt"}) {
    const Scenario sc = load({std::string("controller.type=") + type, "human.delay=0.05"});
    const Game g = scenario_game(sc);
    const ControllerGains robot = solve_scenario_gains(sc, g);
    const Human human(sc.human, g, robot, sc.sim.dt);
    SampledLoop L = scenario_sampled_loop(sc, robot.K_r, human);
    const double with = max_gain_scale_sampled(L).value();
    EXPECT_NEAR(stable_up_to(L), with, 1e-6 * with) << type;
    EXPECT_TRUE(positive_real_check(L.A, L.B, L.K_r, 1e-3, 3e3).passive()) << type;
    EXPECT_GT(robot.K_r(0, 0), 0) << type;  // a spring and a damper
    EXPECT_GT(robot.K_r(0, 1), 0) << type;
    SampledLoop damper = L;
    damper.K_r(0, 0) = 0;
    L.K_r.setZero();
    const double without = stable_up_to(L), damper_only = stable_up_to(damper);
    EXPECT_LT(without, with) << type;
    EXPECT_LT(without, damper_only) << type;
    std::printf(
        "%s: stable up to s = %.4f with the robot, %.4f damper only, %.4f without "
        "(K_r %g %g)\n",
        type, with, damper_only, without, robot.K_r(0, 0), robot.K_r(0, 1));
  }
}

Outcome run_file(const std::string& rel) {
  const LoadedScenario l = load_scenario(std::string(PHRISIM_SOURCE_DIR) + "/" + rel);
  Outcome r;
  const PointOutcome o = simulate_point(l.points.at(0), RunOptions{},
                                        [&](const TrajectoryColumns& c) {
                                          r.table = std::make_unique<TrajectoryTable>(c);
                                          return std::make_unique<Forward>(r.table.get());
                                        },
                                        {});
  r.summary = o.summary;
  return r;
}

// Gain changes draw from the tank (docs/safety.md, "Gain changes: pumping"): the stiffening
// human of scenarios/safety/pumping.yaml is below its own limit for every frozen robot gain of
// the schedule, and for no robot effort at all (what an empty tank leaves), yet the robot's
// alpha switching at about twice the loop's mode makes the robot side active at the human port
// (E_obs < 0) and the run diverges; with the tank it stays bounded for the whole 40 s.
TEST(Tank, BoundsTheRobotsGainPumping) {
  const double s_final = 24.8;
  for (const char* alpha : {"controller.alpha=0.05", "controller.alpha=0.999"}) {
    const Scenario sc =
        load_scenario(std::string(PHRISIM_SOURCE_DIR) + "/scenarios/safety/pumping.yaml", {alpha})
            .points.at(0)
            .scenario;
    const Game g = scenario_game(sc);
    const ControllerGains robot = solve_scenario_gains(sc, g);
    const Human human(sc.human, g, robot, sc.sim.dt);
    SampledLoop L = scenario_sampled_loop(sc, robot.K_r, human);
    EXPECT_GT(stable_up_to(L), s_final) << alpha;
    L.K_r.setZero();
    EXPECT_GT(stable_up_to(L), s_final) << alpha << ", K_r = 0";
  }
  const Outcome off = run_file("scenarios/safety/pumping.yaml");
  const Outcome on = run_file("scenarios/safety/pumping_tank.yaml");
  EXPECT_EQ(off.summary["status"], "diverged");
  EXPECT_LT(off.summary["energy"]["E_obs_min"].get<double>(), -1.0);
  ASSERT_EQ(on.summary["status"], "ok");
  EXPECT_EQ(on.summary["t_end"].get<double>(), 40.0);
  const auto& t = on.col("t");
  EXPECT_NEAR(t.back(), 40.0, 1e-9);
  const auto& T = on.col("E_tank");
  for (double x : T) ASSERT_GE(x, 0.01);
  // Bounded: the speed of the last 20 s no larger than that of the first 20 s (no growth).
  double early = 0, late = 0;
  const auto& v = on.col("v_1");
  for (size_t i = 0; i < v.size(); ++i) {
    double& m = t[i] < 20 ? early : late;
    m = std::max(m, std::abs(v[i]));
  }
  EXPECT_LT(late, early);
  EXPECT_LT(late, 2.0);
  EXPECT_GT(on.summary["energy"]["tank_limited_steps"].get<long>(), 0);
}

TEST(PositiveReal, MatchesADenseSweepOfTheClosedForm) {
  // 1-DOF: G(jw) = jw / (k + kp - m w^2 + jw (d + kd)) and Re G = w^2 (d + kd) / |.|^2.
  const Scenario sc = load({"controller.type=lqr", "plant.K=20"});
  const Game g = scenario_game(sc);
  const ControllerGains robot = solve_scenario_gains(sc, g);
  const double m = 10, d = 25, k = 20, kp = robot.K_r(0, 0), kd = robot.K_r(0, 1);
  const PositiveRealResult pr = positive_real_check(g.A, g.Br, robot.K_r, 1e-2, 1e3);
  double dense = INFINITY, at = 0;
  for (int i = 0; i <= 200000; ++i) {
    const double w = std::exp(std::log(1e-2) + (std::log(1e3) - std::log(1e-2)) * i / 200000.0);
    const std::complex<double> G =
        std::complex<double>(0, w) / std::complex<double>(k + kp - m * w * w, w * (d + kd));
    if (G.real() < dense) {
      dense = G.real();
      at = w;
    }
  }
  EXPECT_TRUE(pr.passive());
  EXPECT_NEAR(pr.min_re, dense, 1e-9 * std::abs(dense) + 1e-15);
  EXPECT_NEAR(pr.omega, at, 1e-3 * at);
}

TEST(PositiveReal, CirculatoryStiffnessIsNotPassive) {
  // 2-DOF unit masses, damping 1, a skew-symmetric position coupling: Re G < 0 somewhere.
  Mat A = Mat::Zero(4, 4), B = Mat::Zero(4, 2), Kr(2, 4);
  A.topRightCorner(2, 2).setIdentity();
  A.bottomRightCorner(2, 2) = -Mat::Identity(2, 2);
  B.bottomRows(2).setIdentity();
  Kr << 10, 6, 0, 0, -6, 10, 0, 0;
  const PositiveRealResult pr = positive_real_check(A, B, Kr, 1e-2, 1e3);
  // A dense sweep of the smallest eigenvalue of the Hermitian part, by explicit inverse.
  double dense = INFINITY;
  for (int i = 0; i <= 20000; ++i) {
    const double w = std::exp(std::log(1e-2) + (std::log(1e3) - std::log(1e-2)) * i / 20000.0);
    Eigen::MatrixXcd M = (std::complex<double>(0, w) * Eigen::MatrixXcd::Identity(4, 4) -
                          (A - B * Kr).cast<std::complex<double>>())
                             .inverse();
    const Eigen::MatrixXcd G = M.bottomRows(2) * B.cast<std::complex<double>>();
    const Eigen::Matrix2cd H = 0.5 * (G + G.adjoint());
    dense = std::min(dense, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2cd>(H).eigenvalues()(0));
  }
  EXPECT_LT(dense, 0);
  EXPECT_FALSE(pr.passive());
  EXPECT_LE(pr.min_re, dense + 1e-12);
  EXPECT_NEAR(pr.min_re, dense, 1e-6 * std::abs(dense));
}

}  // namespace
}  // namespace phrisim
