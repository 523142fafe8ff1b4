// The UR5 closed loop against bare mj_step on the same model with the same external force.
// The closed loop runs 5 s episodes (5000 steps at 1 kHz) of the paper's experiment from the
// start pose (argument 1), or of the 6-DOF task of scenarios/ur5/six_dof.yaml (argument 6); bare
// mj_step holds the start pose's gravity torques under the same 5 N push and is reset every 0.2 s,
// before the drifting arm reaches a joint limit (which would add constraint work). Resets are not
// timed. Report: items_per_second of each (steps/s), their ratio, and steps/s / 1000 = real-time
// factor.
#include <benchmark/benchmark.h>

#include <cmath>

#include "controllers/controllers.h"
#include "sim/energy.h"
#include "sim/mujoco/mujoco_engine.h"
#include "sim/sample.h"
#include "support/games.h"

namespace phrisim {
namespace {

constexpr long kEpisode = 5000;
constexpr long kBareEpisode = 200;

Scenario experiment() { return support::ur5_experiment(); }

// scenarios/ur5/six_dof.yaml: position and orientation, the human 0.25 m along x, 0.1 m along y
// and 0.4 rad about z, the robot 0.1 m along x.
Scenario six_dof() {
  Scenario sc;
  auto diag = [](std::initializer_list<double> v) {
    Vec d(static_cast<Eigen::Index>(v.size()));
    Eigen::Index i = 0;
    for (double x : v) d(i++) = x;
    return Mat(d.asDiagonal());
  };
  sc.plant = Plant{diag({10, 10, 10, 0.5, 0.5, 0.5}), diag({25, 25, 25, 1.25, 1.25, 1.25}),
                   Mat::Zero(6, 6)};
  sc.task.z0 = Vec::Zero(12);
  sc.task.ref_h = Vec::Zero(12);
  sc.task.ref_h.head(6) << 0.25, 0.1, 0, 0, 0, 0.4;
  sc.task.ref_r = Vec::Zero(12);
  sc.task.ref_r(0) = 0.1;
  const Mat Q = diag({1, 1, 1, 0.5, 0.5, 0.5, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4});
  const Mat R = diag({5e-4, 5e-4, 5e-4, 5e-2, 5e-2, 5e-2});
  sc.weights = Weights{Q, Mat::Zero(12, 12), Mat::Zero(12, 12), Q, R, R, Mat(), Mat()};
  sc.sim.engine = "mujoco";
  sc.sim.axes = {"x", "y", "z", "rx", "ry", "rz"};
  return sc;
}

void BM_BareMjStep(benchmark::State& state) {
  const auto scene = load_ur5_scene();
  const mjModel* m = scene->model();
  const Ur5Ids& ids = scene->ids();
  MjDataPtr d(mj_makeData(m));
  auto reset = [&] {
    mj_resetDataKeyframe(m, d.get(), ids.home_key);
    mj_forward(m, d.get());
    for (int i = 0; i < m->nu; ++i) d->ctrl[i] = d->qfrc_bias[i];  // hold against gravity
    d->xfrc_applied[6 * ids.handle_body] = 5.0;                    // the human's push
  };
  reset();
  long k = 0;
  for (auto _ : state) {
    mj_step(m, d.get());
    if (++k == kBareEpisode) {
      state.PauseTiming();
      reset();
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_BareMjStep)->MinTime(2.0);

// range(1) = 1: with metrics.energy's per-step work (the energy monitor and passivity observer
// of sim/energy.h, and the P_h, P_r products of a row), the issue-16 overhead goal (< 3 %).
void BM_ClosedLoopStep(benchmark::State& state) {
  const auto scene = load_ur5_scene();
  const bool energy = state.range(1) == 1;
  const Scenario sc = state.range(0) == 6 ? six_dof() : experiment();
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  const ControllerGains gains = solve_controller(g, ControllerType::cgt, 0.5);
  auto engine = std::make_unique<MujocoEngine>(scene, sc);
  // Samples go to a memory buffer, as the trajectory writer's buffer would hold them.
  std::vector<double> buffer;
  buffer.reserve(static_cast<size_t>(kEpisode) * 80);
  Sample s;
  std::unique_ptr<EnergyMonitor> mon;
  if (energy) mon = std::make_unique<EnergyMonitor>(sc.plant, 0.001, true);
  long k = 0;
  for (auto _ : state) {
    s.t = static_cast<double>(k) * 0.001;
    s.z = engine->z();
    s.u_h = gains.u_h(s.z);  // the ideal human
    s.u_r = gains.u_r(s.z);
    s.f_meas = engine->f_meas();
    s.extras.clear();
    engine->extra_values(s.extras);
    buffer.push_back(s.t);
    buffer.insert(buffer.end(), s.z.data(), s.z.data() + s.z.size());
    buffer.insert(buffer.end(), s.u_h.data(), s.u_h.data() + s.u_h.size());
    buffer.insert(buffer.end(), s.u_r.data(), s.u_r.data() + s.u_r.size());
    buffer.insert(buffer.end(), s.f_meas.data(), s.f_meas.data() + s.f_meas.size());
    buffer.insert(buffer.end(), s.extras.begin(), s.extras.end());
    if (energy) {
      mon->row(s);
      const auto v = s.z.tail(s.u_h.size());
      buffer.push_back(s.u_h.dot(v));
      buffer.push_back(s.u_r.dot(v));
      buffer.insert(buffer.end(), s.safety.begin(), s.safety.end());
      mon->step(s);
    }
    if (!engine->step(s.u_h, s.u_r)) {
      state.SkipWithError(engine->failure_reason().c_str());
      break;
    }
    if (++k == kEpisode) {
      state.PauseTiming();
      engine = std::make_unique<MujocoEngine>(scene, sc);
      if (energy) mon = std::make_unique<EnergyMonitor>(sc.plant, 0.001, true);
      buffer.clear();
      k = 0;
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ClosedLoopStep)->Args({1, 0})->Args({1, 1})->Args({6, 0})->Args({6, 1})->MinTime(2.0);

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
