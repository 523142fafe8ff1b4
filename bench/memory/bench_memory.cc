// Peak resident memory of `phrisim run` (the child's ru_maxrss from wait4) on long runs:
//   linear_noisy   1 h at 1 kHz (3.6 M steps), noisy human (stepped loop)
//   linear_exact   1 h at 1 kHz, ideal human (closed form on the output grid)
//   mujoco         1 h at 1 kHz on the UR5
//   sweep_1000     a 1,000-point linear sweep (2 s per point)
// each with a 1-second run of the same kind as baseline (counter rss_ratio = peak / baseline).
// Goals (issue 8): < 100 MB for the 1 h runs, < 200 MB for the sweep. Output goes to a scratch
// directory under /tmp (the 1 h trajectories are 0.4-1.5 GB) that is removed after each run.
// Also reported: the run's own "resources.peak_rss_mb" from summary.json and the wall time.
// Run: build/bench/memory/bench_memory [--benchmark_filter=linear]
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace {
namespace fs = std::filesystem;

struct ChildRun {
  int status = -1;
  double peak_rss_mb = 0;
  double wall_s = 0;
};

ChildRun run_phrisim(const fs::path& scenario, const fs::path& out) {
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int devnull = ::open("/dev/null", O_WRONLY);
    ::dup2(devnull, 1);
    ::setenv("CI", "1", 1);
    ::execl(PHRISIM_BIN, PHRISIM_BIN, "run", scenario.c_str(), "-o", out.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  rusage ru{};
  ::wait4(pid, &status, 0, &ru);
  ChildRun r;
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kB
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string scenario_text(const std::string& kind, double duration) {
  const std::string d = std::to_string(duration);
  std::string head = "name: memory_" + kind + "\ncontroller: {type: cgt, alpha: 0.5}\n";
  if (kind == "linear_noisy")
    return head +
           "human: {model: ideal, noise: {std: 0.5, seed: 1}}\n"
           "sim: {engine: linear, duration: " +
           d +
           ", dt: 0.001}\n"
           "metrics: {windows: [" +
           d + "]}\n";
  if (kind == "linear_exact")
    return head + "sim: {engine: linear, duration: " + d +
           ", dt: 0.001}\n"
           "metrics: {windows: [" +
           d + "]}\n";
  if (kind == "mujoco")
    return head +
           "task: {z0: [0, 0], ref_h: [0.6, 0], ref_r: [0.3, 0]}\n"
           "sim: {engine: mujoco, duration: " +
           d +
           ", dt: 0.001, axis: x}\n"
           "metrics: {windows: [" +
           d + "]}\n";
  // sweep: 100 alphas x 10 robot effort weights (duration = the per-point length).
  std::ostringstream s;
  s << head << "sim: {engine: linear, duration: " << d << ", dt: 0.001}\n"
    << "metrics: {windows: [" << d << "]}\nsweep:\n  controller.alpha: [";
  for (int i = 0; i < 100; ++i) s << (i ? ", " : "") << 0.005 + 0.0099 * i;
  s << "]\n  weights.Rr: [";
  for (int i = 0; i < 10; ++i) s << (i ? ", " : "") << 1e-4 * (1 + i);
  s << "]\n";
  return s.str();
}

double summary_rss(const fs::path& out) {
  std::ifstream in(out / "summary.json");
  if (!in) return 0;
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.contains("resources")) return 0;
  return j["resources"].value("peak_rss_mb", 0.0);
}

// `kind` for `duration` s against `base_kind` for 1 s (the sweep's baseline is one point).
void BM_PeakRss(benchmark::State& state, const std::string& kind, double duration,
                const std::string& base_kind) {
  const fs::path dir =
      fs::temp_directory_path() / ("phrisim_memory_" + std::to_string(::getpid()) + "_" + kind);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path base_sc = dir / "baseline.yaml", sc = dir / "long.yaml";
  std::ofstream(base_sc) << scenario_text(base_kind, 1.0);
  std::ofstream(sc) << scenario_text(kind, duration);
  ChildRun base, run;
  double own_rss = 0;
  for (auto _ : state) {
    base = run_phrisim(base_sc, dir / "baseline");
    fs::remove_all(dir / "baseline");
    run = run_phrisim(sc, dir / "out");
    own_rss = summary_rss(dir / "out");  // 0 for the sweep (one summary per point)
    fs::remove_all(dir / "out");
  }
  fs::remove_all(dir);
  if (base.status != 0 || run.status != 0) {
    state.SkipWithError(("phrisim exited with " + std::to_string(run.status)).c_str());
    return;
  }
  state.counters["peak_rss_mb"] = run.peak_rss_mb;
  state.counters["baseline_rss_mb"] = base.peak_rss_mb;
  state.counters["rss_ratio"] = run.peak_rss_mb / base.peak_rss_mb;
  state.counters["summary_rss_mb"] = own_rss;
  state.counters["wall_s"] = run.wall_s;
}

}  // namespace

BENCHMARK_CAPTURE(BM_PeakRss, linear_noisy_1h, std::string("linear_noisy"), 3600.0,
                  std::string("linear_noisy"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_PeakRss, linear_exact_1h, std::string("linear_exact"), 3600.0,
                  std::string("linear_exact"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_PeakRss, mujoco_1h, std::string("mujoco"), 3600.0, std::string("mujoco"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_PeakRss, sweep_1000_points, std::string("sweep_1000"), 2.0,
                  std::string("linear_exact"))
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

BENCHMARK_MAIN();
