// Batch throughput and overhead. Ratios to report (same run):
//   Ur5Sweep/jobs:2 vs Ur5Sweep/jobs:1  (points/s; goal >= 1.8x on 2 cores)
//   LinearBatch vs LinearRunPoint       (per point; goal: batch machinery < 2 % of a point)
#include <stdlib.h>
#include <sys/resource.h>

#include <filesystem>

#include <benchmark/benchmark.h>

#include "batch/batch.h"
#include "runner/runner.h"
#include "scenario/loader.h"

namespace {
namespace fs = std::filesystem;
using namespace phrisim;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "phrisim-bench-batch-XXXXXX").string();
    if (!::mkdtemp(t.data())) std::abort();
    path = t;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

// CPU seconds of the whole process (every thread): robust to other load on a shared machine.
double process_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

void set_cpu_counter(benchmark::State& state, double cpu0, size_t points) {
  state.counters["cpu_ms/point"] =
      1e3 * (process_cpu_s() - cpu0) / static_cast<double>(state.iterations() * points);
}

// The paper's UR5 experiment, 4 alphas x 3 controllers = 12 points of 2 s.
LoadedScenario ur5_sweep() {
  return load_scenario_text(R"(extends: experiment.yaml
name: bench_ur5
sim: {duration: 2}
metrics: {windows: [2]}
sweep:
  controller.alpha: [0.2, 0.4, 0.6, 0.8]
  controller.type: [cgt, lqr, ncgt]
)",
                            PHRISIM_SOURCE_DIR "/scenarios/ur5/bench.yaml");
}

// Fig. 4's points (closed-form linear runs of 10 s on a 1 ms grid).
LoadedScenario linear_sweep() {
  return load_scenario(PHRISIM_SOURCE_DIR "/scenarios/paper/fig4.yaml");
}

void Ur5Sweep(benchmark::State& state) {
  const std::vector<LoadedScenario> files = {ur5_sweep()};
  TempDir tmp;
  BatchOptions opt;
  opt.out = tmp.path;
  opt.jobs = static_cast<int>(state.range(0));
  opt.progress = ProgressMode::quiet;
  opt.plots = false;
  opt.handle_signals = false;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    const BatchResult r = run_batch(files, opt);
    if (r.failed) state.SkipWithError("a UR5 point failed");
  }
  set_cpu_counter(state, cpu0, files[0].points.size());
  state.counters["points/s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * files[0].points.size()),
                         benchmark::Counter::kIsRate);
}
BENCHMARK(Ur5Sweep)
    ->ArgName("jobs")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(5);

// Baseline: every point through run_point into its folder, nothing else.
void LinearRunPoint(benchmark::State& state) {
  const LoadedScenario file = linear_sweep();
  TempDir tmp;
  RunOptions ropt;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    for (const ScenarioPoint& p : file.points) run_point(p, tmp.path / "out" / p.folder, ropt);
    cpu += process_cpu_s() - c0;
    state.PauseTiming();  // every iteration writes a fresh tree, as a new batch does
    fs::remove_all(tmp.path / "out");
    state.ResumeTiming();
  }
  state.counters["cpu_ms/point"] =
      1e3 * cpu / static_cast<double>(state.iterations() * file.points.size());
  state.counters["us/point"] =
      benchmark::Counter(static_cast<double>(state.iterations() * file.points.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(LinearRunPoint)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5);

// The same points through the batch: temporary folders, renames, summary read-back, index.csv,
// report.md, progress accounting, one worker.
void LinearBatch(benchmark::State& state) {
  const std::vector<LoadedScenario> files = {linear_sweep()};
  TempDir tmp;
  BatchOptions opt;
  opt.out = tmp.path / "out";
  opt.jobs = 1;
  opt.progress = ProgressMode::lines;  // the work of counting; lines go to stderr at 10 % steps
  opt.plots = false;
  opt.handle_signals = false;
  double cpu = 0;
  for (auto _ : state) {
    const double c0 = process_cpu_s();
    run_batch(files, opt);
    cpu += process_cpu_s() - c0;
    state.PauseTiming();
    fs::remove_all(opt.out);
    state.ResumeTiming();
  }
  state.counters["cpu_ms/point"] =
      1e3 * cpu / static_cast<double>(state.iterations() * files[0].points.size());
  state.counters["us/point"] =
      benchmark::Counter(static_cast<double>(state.iterations() * files[0].points.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(LinearBatch)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(5);

}  // namespace

BENCHMARK_MAIN();
