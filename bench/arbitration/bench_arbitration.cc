// Role arbitration: per-step cost of the policies against FixedPolicy, the gain table against
// direct and warm-started Riccati solves, and (printed before the benchmarks) the table's
// interpolation error against direct solves for the grid/interpolation choices.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "controllers/arbitration.h"
#include "human_models/human.h"
#include "sim/loop.h"
#include "support/games.h"
#ifdef PHRISIM_HAVE_MUJOCO
#include "sim/mujoco/mujoco_engine.h"
#endif

namespace phrisim {
namespace {

using support::cartesian6_scenario;
using support::game_of;
using support::paper_scenario;

Scenario scenario_of(int dof) { return dof == 1 ? paper_scenario() : cartesian6_scenario(); }

ArbitrationSpec force_spec() {
  ArbitrationSpec a;
  a.enabled = true;
  a.gain = 0.02;
  a.rate_limit = 0.5;
  return a;
}

// A human effort that keeps alpha moving inside its bounds: its sign flips every 500 steps.
Vec pushing_effort(int n, long k) { return Vec::Constant(n, (k / 500) % 2 ? -20.0 : 20.0); }

template <class MakePolicy>
void run_policy_steps(benchmark::State& state, int dof, MakePolicy make, bool notify_human) {
  const Scenario sc = scenario_of(dof);
  const Game g = game_of(sc);
  std::unique_ptr<RobotPolicy> p = make(sc, g);
  Human human(sc.human, g, p->gains(), sc.sim.dt);
  const int n = g.dof();
  Vec z = Vec::Zero(2 * n);
  std::vector<Vec> efforts;
  for (long k = 0; k < 1000; ++k) efforts.push_back(pushing_effort(n, k));
  long k = 0;
  for (auto _ : state) {
    p->update(k, static_cast<double>(k) * sc.sim.dt, z, efforts[static_cast<size_t>(k % 1000)]);
    if (notify_human && p->gains_changed()) human.set_robot_gains(p->gains());
    Vec u = p->effort(z);
    benchmark::DoNotOptimize(u.data());
    z(0) += 1e-7;  // a state that changes
    ++k;
  }
  state.counters["alpha_end"] = p->alpha();
}

std::unique_ptr<RobotPolicy> fixed_cgt(const Scenario& sc, const Game& g) {
  return std::make_unique<FixedPolicy>(solve_cgt(g, sc.controller.alpha));
}
std::unique_ptr<RobotPolicy> force_cgt(const Scenario& sc, const Game& g) {
  return std::make_unique<ArbitratedPolicy>(
      g, ControllerType::cgt, AlphaSource::force_law(force_spec(), 0.5, g, sc.sim.dt));
}
std::unique_ptr<RobotPolicy> switching(const Scenario& sc, const Game& g) {
  SwitchingSpec s;  // cgt <-> ncgt at 0.5 +- 0.05; blend 0.1 s
  return std::make_unique<SwitchingPolicy>(g, s,
                                           AlphaSource::force_law(force_spec(), 0.5, g, sc.sim.dt));
}

void BM_FixedPolicyStep(benchmark::State& s) {
  run_policy_steps(s, static_cast<int>(s.range(0)), fixed_cgt, true);
}
void BM_ForceLawCgtStep(benchmark::State& s) {
  run_policy_steps(s, static_cast<int>(s.range(0)), force_cgt, false);
}
void BM_ForceLawCgtStepWithHuman(benchmark::State& s) {
  run_policy_steps(s, static_cast<int>(s.range(0)), force_cgt, true);
}
void BM_SwitchingStepWithHuman(benchmark::State& s) {
  run_policy_steps(s, static_cast<int>(s.range(0)), switching, true);
}
BENCHMARK(BM_FixedPolicyStep)->Arg(1)->Arg(6);
BENCHMARK(BM_ForceLawCgtStep)->Arg(1)->Arg(6);
BENCHMARK(BM_ForceLawCgtStepWithHuman)->Arg(1)->Arg(6);
BENCHMARK(BM_SwitchingStepWithHuman)->Arg(1)->Arg(6);

#ifdef PHRISIM_HAVE_MUJOCO
// The whole UR5 closed loop (MuJoCo engine, ideal human, logging to memory) for 2 s episodes of
// the paper's experiment (ref_h 0.6 m, ref_r 0.3 m), with each policy, in the same run:
// time per step = time per episode / 2000. Engine construction is not timed.
Scenario ur5_experiment() {
  Scenario sc = support::ur5_experiment();
  sc.sim.duration = 2;
  sc.metrics.windows = {2};
  return sc;
}

template <class MakePolicy>
void run_ur5_episodes(benchmark::State& state, MakePolicy make) {
  static const auto scene = load_ur5_scene();
  const Scenario sc = ur5_experiment();
  const Game g = game_of(sc);
  std::vector<double> sink;
  sink.reserve(2001 * 8);
  LoopOutputs out;
  out.on_output = [&](const Sample& s) {
    sink.push_back(s.z(0));
    sink.push_back(s.u_r(0));
  };
  long steps = 0;
  for (auto _ : state) {
    state.PauseTiming();
    std::unique_ptr<RobotPolicy> p = make(sc, g);
    Human human(sc.human, g, p->gains(), sc.sim.dt);
    MujocoEngine engine(scene, sc);
    sink.clear();
    state.ResumeTiming();
    const LoopResult r = run_stepped(sc, g, *p, human, engine, out);
    if (!r.ok) state.SkipWithError(r.reason.c_str());
    steps += 2000;
  }
  state.SetItemsProcessed(steps);
}
// A force-law gain so small that the trajectory stays that of the fixed controller while alpha
// still changes (and the table is evaluated, the human told) every step: the overhead alone.
std::unique_ptr<RobotPolicy> force_cgt_tiny(const Scenario& sc, const Game& g) {
  ArbitrationSpec a = force_spec();
  a.gain = 1e-5;
  return std::make_unique<ArbitratedPolicy>(g, ControllerType::cgt,
                                            AlphaSource::force_law(a, 0.5, g, sc.sim.dt));
}
std::unique_ptr<RobotPolicy> switching_tiny(const Scenario& sc, const Game& g) {
  ArbitrationSpec a = force_spec();
  a.gain = 1e-5;
  return std::make_unique<SwitchingPolicy>(g, SwitchingSpec{},
                                           AlphaSource::force_law(a, 0.5, g, sc.sim.dt));
}
void BM_Ur5LoopForceLawTinyGain(benchmark::State& s) { run_ur5_episodes(s, force_cgt_tiny); }
void BM_Ur5LoopSwitchingTinyGain(benchmark::State& s) { run_ur5_episodes(s, switching_tiny); }
BENCHMARK(BM_Ur5LoopForceLawTinyGain)->MinTime(2.0);
BENCHMARK(BM_Ur5LoopSwitchingTinyGain)->MinTime(2.0);
void BM_Ur5LoopFixed(benchmark::State& s) { run_ur5_episodes(s, fixed_cgt); }
void BM_Ur5LoopForceLawCgt(benchmark::State& s) { run_ur5_episodes(s, force_cgt); }
void BM_Ur5LoopSwitching(benchmark::State& s) { run_ur5_episodes(s, switching); }
BENCHMARK(BM_Ur5LoopFixed)->MinTime(2.0);
BENCHMARK(BM_Ur5LoopForceLawCgt)->MinTime(2.0);
BENCHMARK(BM_Ur5LoopSwitching)->MinTime(2.0);
#endif

// The gains at a new alpha: table lookup vs a cold direct solve vs a warm-started one.
ControllerType type_of(long i) { return static_cast<ControllerType>(i); }

void BM_TableEval(benchmark::State& state) {
  const Scenario sc = scenario_of(static_cast<int>(state.range(0)));
  const Game g = game_of(sc);
  const GainTable t(g, type_of(state.range(1)), 0.05, 0.95);
  InterpolatedGains out;
  double a = 0.3;
  for (auto _ : state) {
    a = a > 0.9 ? 0.3 : a + 1.234e-4;
    t.eval(a, out);
    benchmark::DoNotOptimize(out.K_r.data());
  }
}
void BM_DirectSolve(benchmark::State& state) {
  const Scenario sc = scenario_of(static_cast<int>(state.range(0)));
  const Game g = game_of(sc);
  double a = 0.3;
  for (auto _ : state) {
    a = a > 0.9 ? 0.3 : a + 1.234e-4;
    ControllerGains c = solve_controller(g, type_of(state.range(1)), a);
    benchmark::DoNotOptimize(c.K_r.data());
  }
}
// NCGT: Newton on the coupled equations started at the previous step's solution.
void BM_WarmNewtonNcgt(benchmark::State& state) {
  const Scenario sc = scenario_of(static_cast<int>(state.range(0)));
  const Game g = game_of(sc);
  double a = 0.3;
  ControllerGains prev = solve_ncgt(g, a);
  NcgtOptions opt;
  opt.newton_only = true;
  for (auto _ : state) {
    a = a > 0.9 ? 0.3 : a + 1.234e-4;
    opt.initial_Ph = prev.P_h;
    opt.initial_Pr = prev.P_r;
    ControllerGains c = solve_ncgt(g, a, opt);
    if (!c.ok()) state.SkipWithError(c.message.c_str());
    prev = std::move(c);
  }
}
// CGT: one Newton-Kleinman step (a Lyapunov solve) from the previous step's P.
void BM_WarmKleinmanCgt(benchmark::State& state) {
  const Scenario sc = scenario_of(static_cast<int>(state.range(0)));
  const Game g = game_of(sc);
  double a = 0.3;
  Mat P = solve_cgt(g, a).P_h;
  const int n = g.dof();
  Mat B(g.n_state(), 2 * n);
  B << g.Bh, g.Br;
  for (auto _ : state) {
    a = a > 0.9 ? 0.3 : a + 1.234e-4;
    const CombinedWeights cw = combine_weights(g.w, a);
    Mat Rinv = Mat::Zero(2 * n, 2 * n);
    Rinv.topLeftCorner(n, n) = (a * g.w.Rh).inverse();
    Rinv.bottomRightCorner(n, n) = ((1 - a) * g.w.Rr).inverse();
    const Mat K = Rinv * B.transpose() * P;
    const Mat Acl = g.A - B * K;
    P = solve_lyapunov(Acl, cw.Q_gt + K.transpose() * Rinv.inverse() * K).X;
    benchmark::DoNotOptimize(P.data());
  }
}
BENCHMARK(BM_TableEval)->ArgsProduct({{1, 6}, {0, 2}});
BENCHMARK(BM_DirectSolve)->ArgsProduct({{1, 6}, {0, 2}});
BENCHMARK(BM_WarmNewtonNcgt)->Arg(1)->Arg(6);
BENCHMARK(BM_WarmKleinmanCgt)->Arg(1)->Arg(6);

// ---- interpolation error report ----------------------------------------------------------

struct Choice {
  const char* name;
  GainTableOptions opt;
};

void report_accuracy(bool full) {
  std::vector<Choice> choices;
  auto uni = [](double step, GainInterp i) {
    GainTableOptions o;
    o.grid = GainGrid::uniform;
    o.step = step;
    o.interp = i;
    return o;
  };
  auto cheb = [](int m, GainInterp i) {
    GainTableOptions o;
    o.grid = GainGrid::chebyshev;
    o.chebyshev_nodes = m;
    o.interp = i;
    o.resample_logit_step = 0;
    return o;
  };
  choices.push_back({"uniform 0.01 linear", uni(0.01, GainInterp::linear)});
  choices.push_back({"uniform 0.01 cubic", uni(0.01, GainInterp::cubic)});
  choices.push_back({"uniform 0.005 cubic", uni(0.005, GainInterp::cubic)});
  auto logit = [](double step) {
    GainTableOptions o;
    o.grid = GainGrid::logit;
    o.interp = GainInterp::cubic;
    o.logit_step = step;
    return o;
  };
  choices.push_back({"logit 0.1 cubic", logit(0.1)});
  choices.push_back({"logit 0.05 cubic", logit(0.05)});
  choices.push_back({"logit 0.025 cubic", logit(0.025)});
  choices.push_back({"chebyshev 33 barycentric", cheb(33, GainInterp::barycentric)});
  choices.push_back({"chebyshev 65 barycentric", cheb(65, GainInterp::barycentric)});
  choices.push_back({"default: cheb 65 -> logit 0.0125", default_gain_table_options()});
  {
    GainTableOptions o;
    o.resample_logit_step = 0.025;
    choices.push_back({"cheb 65 -> logit 0.025", o});
  }
  std::printf(
      "Gain-table interpolation error on [0.05, 0.95] (max relative, Frobenius, over\n"
      "K_h, K_r, s_h, s_r at dense alphas off the nodes) and build time:\n");
  for (int dof : {1, 6}) {
    const Scenario sc = scenario_of(dof);
    const Game g = game_of(sc);
    const int dense = dof == 1 ? 1800 : (full ? 450 : 90);  // 90: off every tested grid's nodes
    std::vector<double> alphas;
    for (int i = 0; i < dense; ++i) alphas.push_back(0.05 + 0.9 * (i + 0.437) / dense);
    for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
      for (const Choice& c : choices) {
        const auto t0 = std::chrono::steady_clock::now();
        const GainTable t(g, type, 0.05, 0.95, {}, c.opt);
        const double build =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const TableError e = table_error(t, g, alphas);
        std::printf(
            "  %d DOF %-4s %-26s nodes %4zu  build %8.2f ms  max rel err %.2e (%s at "
            "alpha %.4f)\n",
            dof, to_string(type), c.name, t.nodes().size(), build * 1e3, e.max_rel, e.worst,
            e.at_alpha);
      }
    }
  }
  std::fflush(stdout);
}

}  // namespace
}  // namespace phrisim

int main(int argc, char** argv) {
  bool accuracy = false, full = false;
  std::vector<char*> rest;
  for (int i = 0; i < argc; ++i) {
    if (std::strcmp(argv[i], "--accuracy") == 0)
      accuracy = true;
    else if (std::strcmp(argv[i], "--accuracy-full") == 0)
      accuracy = full = true;
    else
      rest.push_back(argv[i]);
  }
  if (accuracy) phrisim::report_accuracy(full);
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
