// trajectory.csv formatting: TrajectoryWriter (rows copied by the loop, formatted with
// std::to_chars and written on its own thread) against the bare baseline of the same rows
// formatted with std::to_chars into one buffer and written with fwrite, in the same run.
// Goal (issue 12): the writer at least 0.8x the baseline's rows per second (wall time).
#include <benchmark/benchmark.h>

#include <unistd.h>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sim/trajectory_writer.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;

constexpr int kRows = 100000;  // a 100 s run at 1 kHz

// Rows of a 1-DOF run: values with full-length shortest representations, as a run has.
Sample row(int k) {
  Sample s;
  const double t = k * 1e-3;
  s.t = t;
  s.z = Vec(2);
  s.z << 1.0 - std::exp(-2.5 * t) * std::cos(3.1 * t), 2.5 * std::exp(-2.5 * t) * std::sin(t);
  s.u_h = Vec::Constant(1, 20.0 * std::exp(-3.0 * t) + 1e-3 * std::sin(50 * t));
  s.u_r = Vec::Constant(1, -7.3 * std::exp(-2.0 * t));
  s.u_h_nominal = Vec::Constant(1, 20.0 * std::exp(-3.0 * t));
  s.f_meas = s.u_h;
  return s;
}

fs::path scratch(const char* name) {
  return fs::temp_directory_path() / ("phrisim_bench_traj_" + std::to_string(::getpid()) + name);
}

void BM_TrajectoryWriter(benchmark::State& state) {
  std::vector<Sample> rows;
  for (int k = 0; k < kRows; ++k) rows.push_back(row(k));
  const fs::path path = scratch(".csv");
  for (auto _ : state) {
    TrajectoryWriter w(path, TrajectoryColumns{});
    for (const Sample& s : rows) w.write(s);
    w.close();
  }
  fs::remove(path);
  state.SetItemsProcessed(state.iterations() * kRows);
}

// The baseline: the same 7 columns, std::to_chars into a 64 KiB buffer, fwrite when full.
void BM_BareToCharsLoop(benchmark::State& state) {
  std::vector<Sample> rows;
  for (int k = 0; k < kRows; ++k) rows.push_back(row(k));
  const fs::path path = scratch("_bare.csv");
  std::string buf;
  for (auto _ : state) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    std::fputs("t,x_1,v_1,uh_1,ur_1,uh_nominal_1,f_meas_1\n", f);
    buf.clear();
    for (const Sample& s : rows) {
      const double v[7] = {s.t, s.z[0], s.z[1], s.u_h[0], s.u_r[0], s.u_h_nominal[0], s.f_meas[0]};
      for (int i = 0; i < 7; ++i) {
        char c[32];
        buf.append(c, std::to_chars(c, c + sizeof c, v[i]).ptr);
        buf += i == 6 ? '\n' : ',';
      }
      if (buf.size() > 65536) {
        std::fwrite(buf.data(), 1, buf.size(), f);
        buf.clear();
      }
    }
    std::fwrite(buf.data(), 1, buf.size(), f);
    std::fclose(f);
  }
  fs::remove(path);
  state.SetItemsProcessed(state.iterations() * kRows);
}

BENCHMARK(BM_BareToCharsLoop)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);
BENCHMARK(BM_TrajectoryWriter)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
