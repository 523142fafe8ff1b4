// IOC on a 10 s, 1 kHz recording (goal < 1 s), and the cost of Human::effort per step with the
// imperfections off and on (goal: < 5 % of a UR5 step of ~3-5 us).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "closed_loop.h"
#include "common/numfmt.h"
#include "human_models/human.h"
#include "human_models/ioc.h"
#include "io/ioc_csv.h"
#include "runner/from_scenario.h"

namespace phrisim {
namespace {

// The paper's 1-DOF game, CGT at alpha 0.5, human effort noise of 5 % of its peak.
IocData recording() {
  const Game g = test::paper_game();
  const ControllerGains gains = solve_cgt(g, 0.5);
  std::mt19937_64 rng(1);
  const double peak = (gains.K_h * (Vec::Zero(2) - gains.s_h)).cwiseAbs().maxCoeff();
  std::normal_distribution<double> normal(0, 0.05 * peak);
  IocData d;
  d.source = "bench";
  test::simulate(
      g, gains.K_h, gains.s_h, gains.K_r, gains.s_r, Vec::Zero(2), 10001, 1e-3,
      [&](int) { return Vec::Constant(1, normal(rng)); }, d);
  return d;
}

std::filesystem::path write_csv(const IocData& d) {
  std::string text = "t,x_1,v_1,uh_1,ur_1,uh_nominal_1\n";
  for (int i = 0; i < d.rows(); ++i) {
    for (double v : {d.t(i), d.z(i, 0), d.z(i, 1), d.u_h(i, 0), d.u_r(i, 0), d.u_h(i, 0)}) {
      append_double(text, v);
      text += ',';
    }
    text.back() = '\n';
  }
  const auto p = std::filesystem::temp_directory_path() / "phrisim_bench_ioc.csv";
  std::ofstream(p) << text;
  return p;
}

Scenario paper_scenario() {
  const Game g = test::paper_game();
  Scenario sc;
  sc.plant = Plant{Mat::Constant(1, 1, 10), Mat::Constant(1, 1, 25), Mat::Constant(1, 1, 0)};
  sc.weights = g.w;
  sc.task.ref_h = g.ref_h;
  sc.task.ref_r = g.ref_r;
  sc.controller.type = ControllerType::cgt;
  sc.controller.alpha = 0.5;
  return sc;
}

void BM_IocFromCsv_10s_1kHz(benchmark::State& st) {
  const auto csv = write_csv(recording());
  const Scenario sc = paper_scenario();
  for (auto _ : st) benchmark::DoNotOptimize(fit_ioc_from_csv(csv, sc));
  std::filesystem::remove(csv);
}
BENCHMARK(BM_IocFromCsv_10s_1kHz)->Unit(benchmark::kMillisecond);

void BM_IocFitInMemory_10s_1kHz(benchmark::State& st) {
  const IocData d = recording();
  const Game g = test::paper_game();
  for (auto _ : st) benchmark::DoNotOptimize(fit_ioc(d, g, ControllerType::cgt, 0.5));
}
BENCHMARK(BM_IocFitInMemory_10s_1kHz)->Unit(benchmark::kMillisecond);

void BM_IocReadCsv_10s_1kHz(benchmark::State& st) {
  const auto csv = write_csv(recording());
  for (auto _ : st) benchmark::DoNotOptimize(read_ioc_csv(csv));
  std::filesystem::remove(csv);
}
BENCHMARK(BM_IocReadCsv_10s_1kHz)->Unit(benchmark::kMillisecond);

void run_effort(benchmark::State& st, const HumanSpec& spec) {
  const Game g = test::paper_game();
  const ControllerGains robot = solve_cgt(g, 0.5);
  Human h(spec, g, robot, 1e-3);
  Vec z = Vec::Zero(2);
  double acc = 0;
  for (auto _ : st) {
    const Vec u = h.effort(z);
    z(0) += 1e-6 * u(0);  // a state that changes, as in the loop
    acc += u(0);
  }
  benchmark::DoNotOptimize(acc);
}

void BM_HumanEffort_Ideal(benchmark::State& st) { run_effort(st, {}); }
BENCHMARK(BM_HumanEffort_Ideal);

void BM_HumanEffort_AllImperfections(benchmark::State& st) {
  HumanSpec sp;
  sp.noise.std = 1.0;
  sp.noise.kind = NoiseSpec::Kind::ou;
  sp.noise.tau = 0.1;
  sp.delay = 0.15;
  sp.lag = 0.05;
  sp.saturation = 30;
  sp.rate_limit = 500;
  run_effort(st, sp);
}
BENCHMARK(BM_HumanEffort_AllImperfections);

void BM_HumanEffort_WhiteNoiseOnly(benchmark::State& st) {
  HumanSpec sp;
  sp.noise.std = 1.0;
  run_effort(st, sp);
}
BENCHMARK(BM_HumanEffort_WhiteNoiseOnly);

// effort + nominal: what the loop calls per step.
void BM_HumanEffortAndNominal_AllImperfections(benchmark::State& st) {
  HumanSpec sp;
  sp.noise.std = 1.0;
  sp.noise.kind = NoiseSpec::Kind::ou;
  sp.delay = 0.15;
  sp.lag = 0.05;
  sp.saturation = 30;
  sp.rate_limit = 500;
  const Game g = test::paper_game();
  const ControllerGains robot = solve_cgt(g, 0.5);
  Human h(sp, g, robot, 1e-3);
  Vec z = Vec::Zero(2);
  double acc = 0;
  for (auto _ : st) {
    const Vec u = h.effort(z), un = h.nominal(z);
    z(0) += 1e-6 * u(0);
    acc += u(0) + un(0);
  }
  benchmark::DoNotOptimize(acc);
}
BENCHMARK(BM_HumanEffortAndNominal_AllImperfections);

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
