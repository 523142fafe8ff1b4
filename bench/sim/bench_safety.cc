// `phrisim stability`'s analysis (issue 16: under 10 ms for 6 DOF) against the dense paths it
// replaced and the gains solve of the same game, measured in the same run: the 6-DOF task of
// scenarios/ur5/six_dof.yaml (diagonal plant, CGT), human delay 0, 10 and 50 steps, on the
// UR5 path (one-step sensor lag). Timed: spectral radius + max_gain_scale (sampled and
// continuous) + continuous eigenvalues + the positive-real check (400 frequencies + refinement).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "controllers/controllers.h"
#include "sim/stability.h"
#include "support/vec.h"

namespace phrisim {
namespace {

using support::diag;

// The sampled loop's Nyquist frequency pi / dt (dt = 1 ms), up to which positive-real checks.
constexpr double kNyquist = std::numbers::pi / 1e-3;

Game six_dof_game() {
  const Plant p{diag({10, 10, 10, 0.5, 0.5, 0.5}), diag({25, 25, 25, 1.25, 1.25, 1.25}),
                Mat::Zero(6, 6)};
  const Mat Q = diag({1, 1, 1, 0.5, 0.5, 0.5, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4, 1e-4});
  const Mat R = diag({5e-4, 5e-4, 5e-4, 5e-2, 5e-2, 5e-2});
  Vec ref_h = Vec::Zero(12), ref_r = Vec::Zero(12);
  ref_h.head(6) << 0.25, 0.1, 0, 0, 0, 0.4;
  return make_game(p, Weights{Q, Mat::Zero(12, 12), Mat::Zero(12, 12), Q, R, R, Mat(), Mat()},
                   ref_h, ref_r);
}

void BM_GainsSolve6Dof(benchmark::State& state) {
  const Game g = six_dof_game();
  for (auto _ : state) benchmark::DoNotOptimize(solve_controller(g, ControllerType::cgt, 0.5));
}
BENCHMARK(BM_GainsSolve6Dof);

SampledLoop six_dof_loop(int delay_steps) {
  const Game g = six_dof_game();
  const ControllerGains gains = solve_controller(g, ControllerType::cgt, 0.5);
  SampledLoop L;
  L.A = g.A;
  L.B = g.Br;
  L.K_h = gains.K_h;
  L.K_r = gains.K_r;
  L.dt = 1e-3;
  L.delay_steps = delay_steps;
  L.sensor_lag = true;
  return L;
}

// What `phrisim stability` computes (stability_report) on the loop of delay state.range(0):
// the fast paths, or the dense ones they replaced (max_gain_scale by eigenvalues of the stacked
// matrix in a grid + bisection, the positive-real check on the whole 6 x 6 G(jw)).
template <bool Dense>
void analyse(benchmark::State& state) {
  const SampledLoop L = six_dof_loop(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    benchmark::DoNotOptimize(sampled_spectral_radius(L, 1.0));
    benchmark::DoNotOptimize(Dense ? max_gain_scale_sampled_dense(L) : max_gain_scale_sampled(L));
    benchmark::DoNotOptimize(max_gain_scale_continuous(L));
    benchmark::DoNotOptimize(continuous_eigenvalues(L, 1.0));
    benchmark::DoNotOptimize(Dense ? positive_real_check_dense(L.A, L.B, L.K_r, 1e-3, kNyquist)
                                   : positive_real_check(L.A, L.B, L.K_r, 1e-3, kNyquist));
  }
}

void BM_Stability6Dof(benchmark::State& state) { analyse<false>(state); }
BENCHMARK(BM_Stability6Dof)->Arg(0)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

// The baseline: the same with the dense paths.
void BM_Stability6DofDense(benchmark::State& state) { analyse<true>(state); }
BENCHMARK(BM_Stability6DofDense)->Arg(0)->Arg(10)->Arg(50)->Unit(benchmark::kMillisecond);

// The parts, to see where the time goes (delay 50 steps).
void BM_Stability6DofPart(benchmark::State& state) {
  const SampledLoop L = six_dof_loop(50);
  const int part = static_cast<int>(state.range(0));
  for (auto _ : state) {
    if (part == 0) benchmark::DoNotOptimize(sampled_spectral_radius(L, 1.0));
    if (part == 1) benchmark::DoNotOptimize(max_gain_scale_sampled(L));
    if (part == 2) benchmark::DoNotOptimize(max_gain_scale_sampled_dense(L));
    if (part == 3) benchmark::DoNotOptimize(max_gain_scale_continuous(L));
    if (part == 4) benchmark::DoNotOptimize(positive_real_check(L.A, L.B, L.K_r, 1e-3, kNyquist));
    if (part == 5)
      benchmark::DoNotOptimize(positive_real_check_dense(L.A, L.B, L.K_r, 1e-3, kNyquist));
  }
}
// 0 spectral radius, 1 max_gain_scale (fast), 2 (dense), 3 continuous bound, 4 positive-real
// (groups), 5 (dense)
BENCHMARK(BM_Stability6DofPart)->DenseRange(0, 5)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
