// Video speed: the whole pipeline (sample -> render with overlays -> flip -> queue -> yuv420p
// -> H.264 -> MP4 file) against the bare offscreen render rate (mjv_updateScene + mjr_render +
// mjr_readPixels) of the same scene, size and context, measured in the same run. Samples are
// made analytically (the simulation is cheap next to rendering). Goal: pipeline >= 0.9 x bare.
// Each iteration is a 2 s clip at 30 fps; `fps` is frames per second of wall time and
// `peak_rss_MiB` the process's peak resident memory so far (run one benchmark per process,
// --benchmark_filter, for per-size figures).
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "render/mp4_encoder.h"
#include "render/scene_renderer.h"
#include "render/video_recorder.h"

namespace phrisim {
namespace {

namespace fs = std::filesystem;
constexpr double kClip = 2.0;  // s per iteration
constexpr double kFps = 30;

const bool kMujocoHandlers = [] {
  mju_user_error = [](const char* msg) {
    std::fprintf(stderr, "MuJoCo error: %s\n", msg);
    std::abort();
  };
  return true;
}();

fs::path scene() { return fs::path(PHRISIM_SOURCE_DIR) / "models" / "ur5" / "scene.xml"; }

Scenario scenario() {
  Scenario sc;
  sc.plant.M = Mat::Constant(1, 1, 10);
  sc.plant.D = Mat::Constant(1, 1, 25);
  sc.plant.K = Mat::Zero(1, 1);
  sc.task.ref_h = (Vec(2) << 0.6, 0.0).finished();
  sc.task.ref_r = (Vec(2) << 0.3, 0.0).finished();
  sc.sim.engine = "mujoco";
  sc.sim.duration = kClip;
  return sc;
}

// The arm sweeping and the forces decaying, as in a step response.
Sample sample_at(double t) {
  Sample s;
  s.t = t;
  const double x = 0.45 * (1 - std::exp(-2 * t));
  s.z = (Vec(2) << x, 0.9 * std::exp(-2 * t)).finished();
  s.f_meas = Vec::Constant(1, 30 * std::exp(-2 * t));
  s.u_h = s.f_meas;
  s.u_r = Vec::Constant(1, -10 * std::exp(-2 * t));
  s.q = {0.8 * x, -1.2, 1.5 + 0.5 * x, -1.9, -1.57, 0.0};
  return s;
}

// CPU seconds of the whole process (every thread: llvmpipe's rasterisers, the encoder's).
double process_cpu_s() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + ru.ru_stime.tv_sec +
         1e-6 * (ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

double peak_rss_mib() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;  // KiB on Linux
}

VideoSpec spec(int w, int h) {
  VideoSpec v;
  v.width = w;
  v.height = h;
  v.fps = kFps;
  v.camera = "side";
  return v;
}

void BM_BareRender(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  RenderSetup setup;
  setup.model = scene();
  setup.width = w;
  setup.height = h;
  setup.pose = RenderSetup::Pose::arm;
  SceneRenderer renderer(setup);
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  const std::vector<double> times = VideoRecorder::frame_times(kClip, kFps);
  int64_t frames = 0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    for (double t : times) renderer.render_bare(sample_at(t), rgb.data());
    benchmark::DoNotOptimize(rgb.data());
    frames += static_cast<int64_t>(times.size());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_s() - cpu0) / frames;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

void BM_Pipeline(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const fs::path out =
      fs::temp_directory_path() / ("phrisim_bench_render_" + std::to_string(w) + ".mp4");
  const Scenario sc = scenario();
  const std::vector<double> times = VideoRecorder::frame_times(kClip, kFps);
  int64_t frames = 0;
  double cpu = 0;
  for (auto _ : state) {
    // Making the context and compiling the scene is a per-run cost, outside the frame rate.
    state.PauseTiming();
    auto rec =
        std::make_unique<VideoRecorder>(spec(w, h), sc, out, Vec(), RecorderOptions{scene(), 0});
    state.ResumeTiming();
    const double cpu0 = process_cpu_s();
    for (double t : times) rec->add_frame(sample_at(t));
    rec->finish();
    cpu += process_cpu_s() - cpu0;
    state.PauseTiming();
    rec.reset();
    state.ResumeTiming();
    frames += static_cast<int64_t>(times.size());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu / frames;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
  state.counters["MiB_file"] = static_cast<double>(fs::file_size(out)) / (1 << 20);
  fs::remove(out);
}

// The recorder without a file: render with overlays, flip, no encoding (decomposes the cost).
void BM_RenderWithOverlays(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const std::vector<double> times = VideoRecorder::frame_times(kClip, kFps);
  VideoRecorder rec(spec(w, h), scenario(), {}, Vec(), RecorderOptions{scene(), 0});
  int64_t frames = 0;
  const double cpu0 = process_cpu_s();
  for (auto _ : state) {
    for (double t : times) rec.add_frame(sample_at(t));
    frames += static_cast<int64_t>(times.size());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * (process_cpu_s() - cpu0) / frames;
  state.counters["peak_rss_MiB"] = peak_rss_mib();
}

// Encoding alone (yuv420p conversion + H.264 + MP4 writing) of pre-rendered frames.
void BM_EncodeOnly(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const std::vector<double> times = VideoRecorder::frame_times(kClip, kFps);
  RenderSetup setup;
  setup.model = scene();
  setup.width = w;
  setup.height = h;
  setup.pose = RenderSetup::Pose::arm;
  setup.task_axes = {{1, 0, 0}};
  setup.ref_h = Vec::Constant(1, 0.6);
  setup.ref_r = Vec::Constant(1, 0.3);
  std::vector<std::vector<uint8_t>> frames_rgb;
  {
    SceneRenderer renderer(setup);
    for (double t : times) {
      frames_rgb.emplace_back(static_cast<size_t>(w) * h * 3);
      renderer.render(sample_at(t), frames_rgb.back().data());
    }
  }
  const fs::path out =
      fs::temp_directory_path() / ("phrisim_bench_encode_" + std::to_string(w) + ".mp4");
  int64_t frames = 0;
  double cpu = 0;
  for (auto _ : state) {
    const double cpu0 = process_cpu_s();
    Mp4Encoder enc(out, EncoderSettings{w, h, kFps, state.range(2) ? "fast" : "default", {}});
    for (const auto& f : frames_rgb) enc.encode(f.data());
    enc.finish();
    cpu += process_cpu_s() - cpu0;
    frames += static_cast<int64_t>(frames_rgb.size());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu / frames;
  state.counters["MiB_file"] = static_cast<double>(fs::file_size(out)) / (1 << 20);
  fs::remove(out);
}

// Third argument: quality (0 default = x264 veryfast, 1 fast = ultrafast).
BENCHMARK(BM_EncodeOnly)
    ->Args({640, 480, 0})
    ->Args({1280, 720, 0})
    ->Args({640, 480, 1})
    ->Args({1280, 720, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_RenderWithOverlays)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_BareRender)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Pipeline)
    ->Args({640, 480})
    ->Args({1280, 720})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
}  // namespace phrisim

BENCHMARK_MAIN();
