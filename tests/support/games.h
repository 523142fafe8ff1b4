// Scenarios and games shared by the tests and benchmarks: the paper's 1-DOF game, its UR5
// experiment, a 6-DOF Cartesian game (position and orientation) with full, coupled 6x6 M, D, K
// and weights, and hand-picked gains that involve no Riccati solver.
#pragma once
#include <random>

#include "controllers/controllers.h"
#include "scenario/scenario.h"
#include "support/vec.h"

namespace phrisim::support {

// Symmetric positive definite: D^1/2 (I + c S) D^1/2 with S a seeded symmetric coupling of
// unit-size entries and c small enough to keep it well inside the cone.
inline Mat coupled_spd(const Vec& diag, double coupling, unsigned seed) {
  const Eigen::Index n = diag.size();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Mat S = Mat::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = i + 1; j < n; ++j) S(i, j) = S(j, i) = u(rng);
  const Mat C = Mat::Identity(n, n) + coupling / static_cast<double>(n) * S;
  const Vec r = diag.cwiseSqrt();
  return r.asDiagonal() * C * r.asDiagonal();
}

inline Scenario paper_scenario() {
  Scenario sc;
  sc.plant = {Mat::Constant(1, 1, 10), Mat::Constant(1, 1, 25), Mat::Zero(1, 1)};
  sc.task.z0 = Vec::Zero(2);
  sc.task.ref_h = vec({1, 0});
  sc.task.ref_r = vec({0.5, 0});
  Weights& w = sc.weights;
  w.Qhh = vec({1, 1e-4}).asDiagonal();
  w.Qrr = w.Qhh;
  w.Qhr = w.Qrh = Mat::Zero(2, 2);
  w.Rh = w.Rr = Mat::Constant(1, 1, 5e-4);
  sc.sim.duration = 2;
  sc.sim.dt = 1e-3;
  sc.metrics.windows = {2};
  return sc;
}

// The paper's game (Section III-A, math.md "Paper parameters") from paper_scenario(), with the
// robot's effort weight, its position weight and the plant stiffness as the tests vary them.
inline Game paper_game(double Rr = 5e-4, double qrr_pos = 1.0, double Ks = 0) {
  Scenario sc = paper_scenario();
  sc.weights.Rr(0, 0) = Rr;
  sc.weights.Qrr(0, 0) = qrr_pos;
  sc.plant.K(0, 0) = Ks;
  return make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
}

// 6 DOF: x = [p; phi] (m, rad); translational mass 10 kg, rotational inertia 0.5 kg m^2, all
// matrices fully coupled; the human wants [0.6, 0.1, -0.2] m and a small rotation, the robot
// [0.3, 0, 0] m and another.
inline Scenario cartesian6_scenario() {
  Scenario sc;
  const Vec m = vec({10, 10, 10, 0.5, 0.5, 0.5});
  sc.plant.M = coupled_spd(m, 0.3, 1);
  sc.plant.D = coupled_spd(2.5 * m, 0.3, 2);
  sc.plant.K = coupled_spd(vec({5, 5, 5, 0.5, 0.5, 0.5}), 0.3, 3);
  sc.task.z0 = Vec::Zero(12);
  sc.task.ref_h = Vec::Zero(12);
  sc.task.ref_h.head(6) = vec({0.6, 0.1, -0.2, 0.1, 0.0, 0.05});
  sc.task.ref_r = Vec::Zero(12);
  sc.task.ref_r.head(6) = vec({0.3, 0.0, 0.0, 0.0, 0.05, 0.0});
  Weights& w = sc.weights;
  const Vec q = vec({1, 1, 1, 0.5, 0.5, 0.5, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4});
  w.Qhh = coupled_spd(q, 0.2, 4);
  w.Qrr = coupled_spd(q, 0.2, 5);
  w.Qhr = w.Qrh = Mat::Zero(12, 12);
  w.Rh = coupled_spd(Vec::Constant(6, 5e-4), 0.2, 6);
  w.Rr = coupled_spd(Vec::Constant(6, 5e-4), 0.2, 7);
  sc.sim.duration = 2;
  sc.sim.dt = 1e-3;
  sc.metrics.windows = {2};
  return sc;
}

// The paper's UR5 experiment (docs/ur5-model.md): ref_h 0.6 m, ref_r 0.3 m along base x, 5 s.
inline Scenario ur5_experiment(ControllerType type = ControllerType::cgt, double alpha = 0.5) {
  Scenario sc = paper_scenario();
  sc.name = "ur5_test";
  sc.task.ref_h = vec({0.6, 0});
  sc.task.ref_r = vec({0.3, 0});
  sc.controller.type = type;
  sc.controller.alpha = alpha;
  sc.sim.engine = "mujoco";
  sc.sim.duration = 5;
  sc.metrics.windows = {5};
  return sc;
}

// Hand-picked stabilising 1-DOF gains for the paper plant, an LQR pair whose set-points are the
// game's references: tests of the loop that must not depend on any Riccati solver.
inline ControllerGains hand_lqr_gains(const Game& g) {
  ControllerGains r;
  r.type = ControllerType::lqr;
  r.alpha = 0.5;
  r.K_h = (Mat(1, 2) << 40, 8).finished();
  r.K_r = (Mat(1, 2) << 30, 5).finished();
  r.s_h = g.ref_h;
  r.s_r = g.ref_r;
  r.status = SolveStatus::ok;
  return r;
}

inline Game game_of(const Scenario& sc) {
  return make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
}

}  // namespace phrisim::support
