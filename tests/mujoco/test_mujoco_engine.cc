// The MuJoCo engine in closed loop: agreement with the exact linear model, what the sensor
// measures, determinism, and failures that end with a reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <thread>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/error.h"
#include "controllers/controllers.h"
#include "sim/mujoco/mujoco_engine.h"
#include "support/games.h"
#include "support/ur5_scene.h"

namespace phrisim {
namespace {

// The paper's experiment: M = 10, D = 25, K = 0; ref_h 0.6 m, ref_r 0.3 m along x.
Scenario experiment(ControllerType type, double alpha) {
  return support::ur5_experiment(type, alpha);
}

ControllerGains gains_for(const Scenario& sc) {
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  ControllerGains k = solve_controller(g, sc.controller.type, sc.controller.alpha);
  EXPECT_TRUE(k.ok()) << k.message;
  return k;
}

struct Shared : support::Ur5SceneTest {};

struct RunRecord {
  std::vector<double> x, v, extras, orth, rot, torque_ratio;
  bool ok = true;
  std::string reason;
  long steps = 0;
};

// The loop of src/sim/loop.cc in miniature: z -> efforts -> step.
RunRecord run(const std::shared_ptr<const MujocoScene>& scene, const Scenario& sc,
              const ControllerGains& k) {
  MujocoEngine e(scene, sc);
  RunRecord r;
  const long steps = std::lround(sc.sim.duration / sc.sim.dt);
  std::vector<double> ex;
  const double limits[6] = {150, 150, 150, 28, 28, 28};
  for (long i = 0; i <= steps; ++i) {
    const Vec z = e.z();
    r.x.push_back(z(0));
    r.v.push_back(z(1));
    ex.clear();
    e.extra_values(ex);
    r.extras.insert(r.extras.end(), ex.begin(), ex.end());
    const Eigen::Vector3d dp = e.site_position() - e.start_position();
    r.orth.push_back((dp - dp.dot(e.axis()) * e.axis()).norm());
    const Eigen::Matrix3d Re = e.start_orientation() * e.site_orientation().transpose();
    r.rot.push_back(Eigen::AngleAxisd(Re).angle());
    double tr = 0;
    for (int j = 0; j < 6; ++j) tr = std::max(tr, std::abs(e.torques()(j)) / limits[j]);
    r.torque_ratio.push_back(tr);
    if (i == steps) break;
    if (!e.step(k.u_h(z), k.u_r(z))) {
      r.ok = false;
      r.reason = e.failure_reason();
      break;
    }
    ++r.steps;
  }
  return r;
}

// The exact closed loop of the linear plant on the sample grid (matrix exponential).
std::vector<double> exact_positions(const Scenario& sc, const ControllerGains& k, long samples) {
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  Mat F = Mat::Zero(3, 3);
  F.topLeftCorner(2, 2) = g.A - g.Bh * k.K_h - g.Br * k.K_r;
  F.topRightCorner(2, 1) = g.Bh * k.K_h * k.s_h + g.Br * k.K_r * k.s_r;
  const Mat E = (F * sc.sim.dt).exp();
  Vec v(3);
  v << sc.task.z0, 1;
  std::vector<double> x;
  for (long i = 0; i <= samples; ++i) {
    x.push_back(v(0));
    v = E * v;
  }
  return x;
}

TEST_F(Shared, SensorMeasuresTheForceMuJoCoApplied) {
  // Whatever the arm does, the reading after step k is the human's force of step k along the
  // axis, and nothing across it (handle weight and inertia compensated).
  Scenario sc = experiment(ControllerType::cgt, 0.5);
  MujocoEngine e(scene, sc);
  EXPECT_EQ(e.f_meas()(0), 0.0);
  for (int k = 0; k < 300; ++k) {
    const double u_h = 20 * std::sin(0.05 * k) + 5;
    const double u_r = -10 * e.z()(0) - 3;
    ASSERT_TRUE(e.step(Vec::Constant(1, u_h), Vec::Constant(1, u_r))) << e.failure_reason();
    EXPECT_NEAR(e.f_meas()(0), u_h, 1e-8) << k;
    EXPECT_NEAR((e.measured_force() - u_h * e.axis()).norm(), 0.0, 1e-8) << k;
  }
}

TEST_F(Shared, SensorImperfectionsApplyAsSpecified) {
  Scenario sc = experiment(ControllerType::cgt, 0.5);
  sc.sim.sensor.bias = 1.5;
  sc.sim.sensor.deadband = 0.5;
  MujocoEngine e(scene, sc);
  ASSERT_TRUE(e.step(Vec::Constant(1, 10.0), Vec::Zero(1)));
  EXPECT_NEAR(e.f_meas()(0), 10.0 + 1.5 - 0.5, 1e-8);
  ASSERT_TRUE(e.step(Vec::Constant(1, -1.8), Vec::Zero(1)));
  EXPECT_NEAR(e.f_meas()(0), 0.0, 1e-12);  // -1.8 + 1.5 is inside the deadband

  Scenario lp = experiment(ControllerType::cgt, 0.5);
  lp.sim.sensor.filter_tau = 0.01;
  MujocoEngine f(scene, lp);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(f.step(Vec::Constant(1, 4.0), Vec::Zero(1)));
  EXPECT_NEAR(f.f_meas()(0), 4.0 * (1 - std::exp(-10 * 0.001 / 0.01)), 1e-8);

  Scenario noisy = experiment(ControllerType::cgt, 0.5);
  noisy.sim.sensor.noise_std = 0.5;
  MujocoEngine n(scene, noisy);
  double sum = 0, sum2 = 0;
  const int N = 2000;
  for (int k = 0; k < N; ++k) {
    ASSERT_TRUE(n.step(Vec::Zero(1), Vec::Constant(1, -20 * n.z()(0))));
    sum += n.f_meas()(0);
    sum2 += n.f_meas()(0) * n.f_meas()(0);
  }
  const double sd = std::sqrt(sum2 / N - (sum / N) * (sum / N));
  EXPECT_NEAR(sd, 0.5, 0.05);

  Scenario bad = experiment(ControllerType::cgt, 0.5);
  bad.sim.sensor.noise_std = -1;
  EXPECT_THROW(MujocoEngine(scene, bad), InputError);
}

TEST_F(Shared, AgreesWithTheExactLinearModel) {
  std::printf("controller alpha  rms_mm  max_mm  orth_max_mm  rot_max_mrad  torque/rating\n");
  for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
    for (double alpha : {0.2, 0.5, 0.9}) {
      const Scenario sc = experiment(type, alpha);
      const ControllerGains k = gains_for(sc);
      const RunRecord r = run(scene, sc, k);
      ASSERT_TRUE(r.ok) << to_string(type) << " " << alpha << ": " << r.reason;
      const std::vector<double> x = exact_positions(sc, k, static_cast<long>(r.x.size()) - 1);
      double se = 0, mx = 0;
      for (size_t i = 0; i < x.size(); ++i) {
        const double err = r.x[i] - x[i];
        se += err * err;
        mx = std::max(mx, std::abs(err));
      }
      const double rms = std::sqrt(se / static_cast<double>(x.size()));
      const double orth = *std::max_element(r.orth.begin(), r.orth.end());
      const double rot = *std::max_element(r.rot.begin(), r.rot.end());
      const double tq = *std::max_element(r.torque_ratio.begin(), r.torque_ratio.end());
      std::printf("%-10s %.1f   %.4f  %.4f  %.6f     %.6f      %.3f\n", to_string(type), alpha,
                  rms * 1e3, mx * 1e3, orth * 1e3, rot * 1e3, tq);
      EXPECT_LT(rms, 0.3e-3) << to_string(type) << " " << alpha;
      EXPECT_LT(mx, 1e-3) << to_string(type) << " " << alpha;
      EXPECT_LT(orth, 0.1e-3);
      EXPECT_LT(rot, 1e-3);
      EXPECT_LT(tq, 1.0);
      // The run really travels: within 2 cm of the linear model's end point, which moved.
      EXPECT_GT(std::abs(x.back()), 0.2);
    }
  }
}

TEST_F(Shared, BitIdenticalRunsSequentialAndInTwoThreads) {
  const Scenario sc = experiment(ControllerType::ncgt, 0.5);
  const ControllerGains k = gains_for(sc);
  Scenario noisy = sc;
  noisy.sim.sensor.noise_std = 0.2;  // the seeded sensor noise too
  noisy.sim.duration = 2;
  Scenario plain = sc;
  plain.sim.duration = 2;
  for (const Scenario* s : {&plain, &noisy}) {
    const RunRecord a = run(scene, *s, k);
    const RunRecord b = run(scene, *s, k);
    ASSERT_TRUE(a.ok && b.ok);
    RunRecord c, d;
    std::thread t1([&] { c = run(scene, *s, k); });
    std::thread t2([&] { d = run(scene, *s, k); });
    t1.join();
    t2.join();
    for (const RunRecord* o :
         {&b, static_cast<const RunRecord*>(&c), static_cast<const RunRecord*>(&d)}) {
      ASSERT_EQ(a.x.size(), o->x.size());
      EXPECT_EQ(0, std::memcmp(a.x.data(), o->x.data(), a.x.size() * sizeof(double)));
      EXPECT_EQ(0, std::memcmp(a.v.data(), o->v.data(), a.v.size() * sizeof(double)));
      ASSERT_EQ(a.extras.size(), o->extras.size());
      EXPECT_EQ(0,
                std::memcmp(a.extras.data(), o->extras.data(), a.extras.size() * sizeof(double)));
    }
  }
}

TEST_F(Shared, UnstableSettingsEndWithAClearReason) {
  // Huge gains, tiny damping: the demanded torque exceeds the UR5's ratings at once.
  Scenario sc = experiment(ControllerType::cgt, 0.5);
  sc.plant.D = Mat::Constant(1, 1, 1e-3);
  sc.sim.duration = 5;
  ControllerGains k = gains_for(sc);
  k.K_r = Mat(1, 2);
  k.K_r << 1e7, 0;
  const RunRecord r = run(scene, sc, k);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("torque saturation"), std::string::npos) << r.reason;

  // Negative damping makes the admittance grow until the arm leaves its workspace or limits.
  Scenario neg = experiment(ControllerType::cgt, 0.5);
  neg.plant.D = Mat::Constant(1, 1, -5);
  ControllerGains zero = gains_for(experiment(ControllerType::cgt, 0.5));
  zero.K_h.setZero();
  zero.K_r.setZero();
  neg.sim.duration = 60;
  MujocoEngine e(scene, neg);
  bool ok = true;
  long steps = 0;
  for (; steps < 60000 && ok; ++steps)
    ok = e.step(Vec::Constant(1, steps < 100 ? 5.0 : 0.0), Vec::Zero(1));
  EXPECT_FALSE(ok);
  EXPECT_FALSE(e.failure_reason().empty());
  EXPECT_FALSE(e.step(Vec::Zero(1), Vec::Zero(1)));  // stays failed
  std::printf("negative damping stopped after %ld steps: %s\n", steps, e.failure_reason().c_str());
}

TEST_F(Shared, ReportsColumnsStartStateAndRejectsBadScenarios) {
  Scenario sc = experiment(ControllerType::cgt, 0.5);
  MujocoEngine e(scene, sc);
  EXPECT_EQ(e.extra_columns().size(), 6u + 6u + 3u + 2u + 6u);
  std::vector<double> v;
  e.extra_values(v);
  EXPECT_EQ(v.size(), e.extra_columns().size());
  EXPECT_EQ(e.joint_positions().size(), 6u);
  EXPECT_EQ(e.z()(0), 0.0);

  Scenario z0 = sc;
  z0.task.z0 << 0.1, 0.05;
  MujocoEngine e0(scene, z0);
  EXPECT_NEAR(e0.z()(0), 0.1, 1e-9);
  EXPECT_NEAR(e0.z()(1), 0.05, 1e-9);

  Scenario other_dt = sc;
  other_dt.sim.dt = 0.002;
  MujocoEngine e2(scene, other_dt);
  EXPECT_EQ(e2.model()->opt.timestep, 0.002);
  EXPECT_EQ(scene->model()->opt.timestep, 0.001);  // the shared model is untouched

  Scenario axis = sc;
  axis.sim.axis = "w";
  EXPECT_THROW(MujocoEngine(scene, axis), InputError);
  Scenario two = sc;
  two.plant = Plant{Mat::Identity(2, 2), Mat::Identity(2, 2), Mat::Zero(2, 2)};
  EXPECT_THROW(MujocoEngine(scene, two), InputError);
}

}  // namespace
}  // namespace phrisim
