// Online estimation of the human (controller.human_model: estimated): the per-step cost of the
// EstimatedPolicy (estimator update every step, re-solve every update_period = 10 steps)
// against FixedPolicy, and whole UR5 loops with either, in the same run.
#include <benchmark/benchmark.h>
#include <cmath>

#include "controllers/estimated_policy.h"
#include "human_models/human.h"
#include "human_models/ioc.h"
#include "sim/loop.h"
#include "support/games.h"
#ifdef PHRISIM_HAVE_MUJOCO
#include "sim/mujoco/mujoco_engine.h"
#endif

namespace phrisim {
namespace {

using support::game_of;
using support::paper_scenario;

HumanModelSpec spec_of(EstimatorKind kind, const Scenario& sc, double period = 0.01) {
  HumanModelSpec h;
  h.enabled = h.estimated = true;
  h.prior_ref_h = sc.task.ref_r;
  h.estimator.kind = kind;
  h.update_period = period;
  return h;
}

std::unique_ptr<RobotPolicy> estimated(const Scenario& sc, const Game& g, EstimatorKind kind,
                                       ControllerType type, double period = 0.01) {
  HumanWeightsFit fit = [](const Game& game, double a, const Mat& K_h, const Mat& K_r, Mat& Q,
                           Mat& R) {
    const WeightFit w = fit_weights(game, ControllerType::cgt, a, K_h, K_r);
    Q = w.Qhh;
    R = w.Rh;
  };
  return std::make_unique<EstimatedPolicy>(g, type, 0.5, spec_of(kind, sc, period), sc.sim.dt, fit);
}

// The paper's loop stepped here with forward Euler (the state changes, the human is ideal):
// update + effort per step.
void run_steps(benchmark::State& state, RobotPolicy& p, const Scenario& sc, const Game& g) {
  Human human(sc.human, g, p.gains(), sc.sim.dt);
  Vec z = Vec::Zero(2), uh = Vec::Zero(1);
  long k = 0;
  for (auto _ : state) {
    if (k % 10000 == 0) z.setZero();  // a new step response: data that excite
    p.update(k, static_cast<double>(k) * sc.sim.dt, z, uh);
    const Vec ur = p.effort(z);
    uh = human.effort(z);
    z += sc.sim.dt * (g.A * z + g.Bh * (uh + ur));
    benchmark::DoNotOptimize(z.data());
    ++k;
  }
}

void BM_FixedPolicyStep(benchmark::State& state) {
  const Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  FixedPolicy p(solve_cgt(g, 0.5));
  run_steps(state, p, sc, g);
}

void BM_EstimatedPolicyStep(benchmark::State& state) {
  const Scenario sc = paper_scenario();
  const Game g = game_of(sc);
  const auto kind = static_cast<EstimatorKind>(state.range(0));
  const auto type = static_cast<ControllerType>(state.range(1));
  const double period = state.range(2) ? 0.01 : 1e3;  // 1e3 s: the estimator alone
  std::unique_ptr<RobotPolicy> p = estimated(sc, g, kind, type, period);
  run_steps(state, *p, sc, g);
  state.SetLabel(std::string(to_string(kind)) + " " + to_string(type) +
                 (state.range(2) ? " re-solve every 10 ms" : " estimator only"));
}

BENCHMARK(BM_FixedPolicyStep);
BENCHMARK(BM_EstimatedPolicyStep)
    ->Args({static_cast<int>(EstimatorKind::rls), static_cast<int>(ControllerType::cgt), 1})
    ->Args({static_cast<int>(EstimatorKind::rls), static_cast<int>(ControllerType::cgt), 0})
    ->Args({static_cast<int>(EstimatorKind::rls), static_cast<int>(ControllerType::ncgt), 1})
    ->Args({static_cast<int>(EstimatorKind::observer), static_cast<int>(ControllerType::ncgt), 1})
    ->Args({static_cast<int>(EstimatorKind::observer), static_cast<int>(ControllerType::ncgt), 0});

#ifdef PHRISIM_HAVE_MUJOCO
// UR5 episodes (experiment.yaml, CGT alpha 0.5) of state.range(0) s: 2 s, and 10 s, the
// shipped scenario's length (the re-solves happen while the estimate moves, in the first
// 0.55 s, so the longer run spreads them thinner). Time per step = time per episode / steps.
template <class MakePolicy>
void run_ur5(benchmark::State& state, MakePolicy make) {
  static const auto scene = load_ur5_scene();
  Scenario sc = support::ur5_experiment();
  sc.sim.duration = static_cast<double>(state.range(0));
  sc.metrics.windows = {sc.sim.duration};
  const Game g = game_of(sc);
  LoopOutputs out;
  long steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<RobotPolicy> p = make(sc, g);
    Human human(sc.human, g, p->gains(), sc.sim.dt);
    MujocoEngine engine(scene, sc);
    state.ResumeTiming();
    const LoopResult r = run_stepped(sc, g, *p, human, engine, out);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    steps += std::lround(sc.sim.duration / sc.sim.dt);
  }
  state.SetItemsProcessed(steps);
}
void BM_Ur5LoopFixed(benchmark::State& state) {
  run_ur5(state, [](const Scenario&, const Game& g) {
    return std::make_unique<FixedPolicy>(solve_cgt(g, 0.5));
  });
}
void BM_Ur5LoopEstimatedRlsCgt(benchmark::State& state) {
  run_ur5(state, [](const Scenario& sc, const Game& g) {
    return estimated(sc, g, EstimatorKind::rls, ControllerType::cgt);
  });
}
BENCHMARK(BM_Ur5LoopFixed)->Arg(2)->Arg(10)->MinTime(1.0);
BENCHMARK(BM_Ur5LoopEstimatedRlsCgt)->Arg(2)->Arg(10)->MinTime(1.0);
#endif

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
