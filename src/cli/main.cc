// phrisim: one binary, subcommands (interface.md). Exit codes: 0 success, 1 the run failed,
// 2 bad usage or bad scenario.
#include <fcntl.h>
#include <unistd.h>

#include <csignal>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <set>

#include "batch/batch.h"
#include "batch/regress.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "common/suggest.h"
#include "human_models/ioc.h"
#include "runner/from_scenario.h"
#include "runner/runner.h"
#include "runner/safety.h"
#include "runner/stop_signals.h"
#include "scenario/ioc_fit_file.h"
#include "sim/mujoco/mujoco_scene.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;

constexpr int kExitRunFailed = 1;
constexpr int kExitBadInput = 2;

bool progress_wanted() { return ::isatty(2) && std::getenv("CI") == nullptr; }

// Warns (stderr) once per fit file whose gain the data did not identify.
void warn_unidentified_fits(const LoadedScenario& sc) {
  std::set<std::string> seen;
  for (const ScenarioPoint& p : sc.points) {
    const std::string& fit = p.scenario.human.fit;
    if (fit.empty() || !seen.insert(fit).second) continue;
    const std::string why = identifiability_problem(read_ioc_fit(fit));
    if (!why.empty())
      std::fprintf(stderr, "%s: warning: human.fit %s: the gain is not identified: %s\n",
                   sc.path.c_str(), fit.c_str(), why.c_str());
  }
}

int cmd_run(const std::string& file, const std::string& out, const std::vector<std::string>& sets,
            bool video) {
  const LoadedScenario sc = load_scenario(file, sets);
  warn_unidentified_fits(sc);
  const fs::path dir = out.empty() ? fs::path("results") / sc.name : fs::path(out);
  RunOptions opt;
  opt.video = video;
  opt.progress = progress_wanted() && sc.points.size() > 1;
  StopSignals signals;  // SIGINT/SIGTERM: the running point stops and is marked interrupted
  opt.stop = &signals.flag();
  const auto outcomes = run_scenario(sc, dir, opt);
  if (const int sig = signals.signal()) {
    std::fprintf(stderr, "%s: stopped by %s after %zu of %zu point(s); %s is incomplete\n",
                 file.c_str(), signal_name(sig), outcomes.size(), sc.points.size(),
                 dir.string().c_str());
    return 128 + sig;
  }
  int failed = 0;
  for (const auto& o : outcomes)
    if (!o.ok) {
      ++failed;
      std::fprintf(stderr, "%s: error: run failed%s%s: %s\n", file.c_str(),
                   o.folder.empty() ? "" : " at ", o.folder.c_str(), o.reason.c_str());
    }
  std::printf("%s: %zu point(s), %d failed; results in %s\n", file.c_str(), outcomes.size(), failed,
              dir.string().c_str());
  return failed ? kExitRunFailed : 0;
}

int cmd_batch(const std::vector<std::string>& files, const std::string& out, int jobs, bool resume,
              const std::string& shard, bool plots) {
  BatchOptions opt;
  opt.out = out.empty() ? fs::path("results") : fs::path(out);
  opt.jobs = jobs;
  opt.resume = resume;
  opt.plots = plots;
  if (!shard.empty()) opt.shard = parse_shard(shard);
  // Validate every file first so a bad one fails before anything runs.
  std::vector<LoadedScenario> loaded;
  for (const auto& f : files) loaded.push_back(load_scenario(f));
  for (const LoadedScenario& l : loaded) warn_unidentified_fits(l);
  const BatchResult r = run_batch(loaded, opt);
  constexpr size_t kShownFailures = 20;
  for (size_t i = 0; i < std::min(r.failures.size(), kShownFailures); ++i)
    std::fprintf(stderr, "batch: error: point failed: %s\n", r.failures[i].c_str());
  if (r.failures.size() > kShownFailures)
    std::fprintf(stderr, "batch: ... and %zu more failures (see index.csv)\n",
                 r.failures.size() - kShownFailures);
  std::printf("batch: %zu point(s)%s: %zu run, %zu already complete, %zu failed%s; results in %s\n",
              r.points, opt.shard.active() ? (" of shard " + shard).c_str() : "", r.ran, r.skipped,
              r.failed,
              r.signal ? (r.signal == SIGINT ? ", stopped by SIGINT" : ", stopped by SIGTERM") : "",
              opt.out.string().c_str());
  return batch_exit_code(r);
}

int cmd_merge(const std::vector<std::string>& dirs, const std::string& out, bool plots) {
  std::vector<fs::path> paths(dirs.begin(), dirs.end());
  const MergeResult r = merge_shards(paths, out, plots);
  std::printf("merge: %zu shard(s), %zu point(s), %zu failed; merged into %s\n", r.shards, r.points,
              r.failed, out.c_str());
  return r.failed ? kExitRunFailed : 0;
}

int cmd_regress(const std::vector<std::string>& files, const std::string& golden, bool update,
                int jobs, bool keep) {
  std::vector<LoadedScenario> loaded;
  for (const auto& f : files) loaded.push_back(load_scenario(f));
  RegressOptions opt;
  opt.golden = golden;
  opt.update = update;
  opt.jobs = jobs;
  opt.keep = keep;
  return run_regress(loaded, opt);
}

// `gains` prints the controller object of summary.json: as JSON, or as one `key: value` line
// per field (the same fields, in the same order).
void print_controller_text(const nlohmann::ordered_json& c) {
  for (const auto& [key, value] : c.items()) {
    std::string text;
    if (value.is_string()) {
      text = value.get<std::string>();
    } else if (value.is_number_float()) {
      text = fmt_double(value.get<double>());
    } else if (value.is_array()) {
      text = "[";
      for (size_t i = 0; i < value.size(); ++i) {
        const auto& row = value[i];
        text += i ? ", " : "";
        if (!row.is_array()) {
          text += row.is_number() ? fmt_double(row.get<double>()) : row.dump();
          continue;
        }
        text += "[";
        for (size_t j = 0; j < row.size(); ++j)
          text += (j ? ", " : "") +
                  (row[j].is_number() ? fmt_double(row[j].get<double>()) : row[j].dump());
        text += "]";
      }
      text += "]";
    } else {
      text = value.dump();
    }
    std::printf("%s: %s\n", key.c_str(), text.c_str());
  }
}

int cmd_gains(const std::string& file, const std::vector<std::string>& sets, bool as_json) {
  const LoadedScenario sc = load_scenario(file, sets);
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const ScenarioPoint& p : sc.points) {
    const Game game = scenario_game(p.scenario);
    const nlohmann::ordered_json c = controller_json(solve_scenario_gains(p.scenario, game));
    if (as_json) {
      if (!sc.has_sweep) {
        std::cout << c.dump(2) << "\n";
        return 0;
      }
      all.push_back({{"folder", p.folder}, {"controller", c}});
      continue;
    }
    if (sc.has_sweep) std::printf("[%s]\n", p.folder.c_str());
    print_controller_text(c);
  }
  if (as_json) std::cout << all.dump(2) << "\n";
  return 0;
}

// `stability` prints the analysis of runner/safety.h for each point: JSON, or one line per field.
int cmd_stability(const std::string& file, const std::vector<std::string>& sets, bool as_json) {
  const LoadedScenario sc = load_scenario(file, sets);
  nlohmann::ordered_json all = nlohmann::ordered_json::array();
  for (const ScenarioPoint& p : sc.points) {
    const nlohmann::ordered_json r = stability_report(p.scenario);
    if (as_json) {
      if (!sc.has_sweep) {
        std::cout << r.dump(2) << "\n";
        return 0;
      }
      all.push_back({{"folder", p.folder}, {"stability", r}});
      continue;
    }
    if (sc.has_sweep) std::printf("[%s]\n", p.folder.c_str());
    for (const auto& [key, value] : r.items()) {
      if (!value.is_object()) {
        std::printf("%s: %s\n", key.c_str(), value.dump().c_str());
        continue;
      }
      std::printf("%s:\n", key.c_str());  // positive_real: one indented line per field
      for (const auto& [sub, v] : value.items())
        std::printf("  %s: %s\n", sub.c_str(), v.dump().c_str());
    }
  }
  if (as_json) std::cout << all.dump(2) << "\n";
  return 0;
}

// Checks every file, as linters do: each bad one is reported, exit 2 if any was.
int cmd_validate(const std::vector<std::string>& files) {
  size_t bad = 0;
  for (const auto& f : files) {
    try {
      const LoadedScenario sc = load_scenario(f);
      // The files a scenario reads are part of it: an IOC fit that would not load at `run`.
      warn_unidentified_fits(sc);  // reads (and so checks) every fit file it names
      std::printf("%s: ok (%zu point%s)\n", f.c_str(), sc.points.size(),
                  sc.points.size() == 1 ? "" : "s");
    } catch (const InputError& e) {
      ++bad;
      std::fprintf(stderr, "%s\n", e.what());
    }
  }
  if (bad && files.size() > 1)
    std::fprintf(stderr, "validate: error: %zu of %zu file(s) are not valid scenarios\n", bad,
                 files.size());
  return bad ? kExitBadInput : 0;
}

int cmd_ioc(const std::string& csv, const std::string& scenario, const std::string& out,
            bool strict) {
  const LoadedScenario sc = load_scenario(scenario);
  if (sc.points.size() != 1)
    throw InputError(scenario + ": error: the IOC scenario must not have a sweep (it has " +
                     std::to_string(sc.points.size()) + " points)");
  const IocFit fit = fit_ioc_from_csv(csv, sc.points[0].scenario);
  if (const std::string why = identifiability_problem(fit); !why.empty()) {
    if (strict) throw RunError(csv + ": the gain is not identified (--strict): " + why);
    std::fprintf(stderr,
                 "%s: warning: the gain is not identified: %s (identifiable: false in the fit)\n",
                 csv.c_str(), why.c_str());
  }
  const std::string text = ioc_fit_to_yaml(fit);
  if (out.empty()) {
    std::fputs(text.c_str(), stdout);
  } else {
    write_file_atomic(out, text);
    std::printf("%s: fit of %s written to %s\n", csv.c_str(), scenario.c_str(), out.c_str());
  }
  return 0;
}

bool has_mp4_extension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".mp4";
}

int cmd_render(const std::string& file, const std::string& out,
               const std::vector<std::string>& sets, const std::optional<double>& snapshot_t,
               const std::string& snapshot_png) {
  if (!has_mp4_extension(out))
    throw InputError("render -o " + out +
                     ": error: the video is H.264 in MP4 (expected a file name ending in .mp4)");
  if (!snapshot_png.empty() && !snapshot_t)
    throw InputError(
        "render --snapshot-file: error: needs --snapshot T (the time in s of the "
        "frame to save)");
  const LoadedScenario sc = load_scenario(file, sets);
  if (sc.points.size() != 1)
    throw InputError(file + ": error: render takes one point, the file's sweep has " +
                     std::to_string(sc.points.size()) + " (pin it with --set sweep={})");
  const double duration = sc.points[0].scenario.sim.duration;
  if (snapshot_t && !(std::isfinite(*snapshot_t) && *snapshot_t >= 0 && *snapshot_t <= duration))
    throw InputError(
        "render --snapshot: error: time " + fmt_double(*snapshot_t) +
        " s is outside the run (expected 0 <= T <= sim.duration = " + fmt_double(duration) + " s)");
  std::string png = snapshot_png;
  if (png.empty() && snapshot_t) png = fs::path(out).replace_extension(".png").string();
  if (!png.empty() && fs::path(png).lexically_normal() == fs::path(out).lexically_normal())
    throw InputError("render --snapshot-file: error: the PNG must not be the video file " + out);
  StopSignals signals;  // SIGINT/SIGTERM: the frame loop stops, no video is written
  RunOptions opt;
  opt.stop = &signals.flag();
  try {
    render_point(sc.points[0], out, snapshot_t.value_or(-1), png, opt);
  } catch (const RunError&) {
    if (const int sig = signals.signal()) {
      std::fprintf(stderr, "%s: stopped by %s; no video written\n", file.c_str(), signal_name(sig));
      return 128 + sig;
    }
    throw;
  }
  std::printf("%s: video written to %s%s%s\n", file.c_str(), out.c_str(),
              png.empty() ? "" : ", snapshot to ", png.c_str());
  return 0;
}

// Without -o the scene goes to standard output (for a pipe or a redirection).
int cmd_model_export(const std::string& out) {
  if (out.empty()) {
    const std::string text = ur5_scene_text();
    std::fwrite(text.data(), 1, text.size(), stdout);
    return 0;
  }
  export_scene(out);
  std::printf("UR5 scene written to %s\n", out.c_str());
  return 0;
}

// A usage error in the house style: "phrisim: error: WHAT", with a did-you-mean for a
// misspelt command, and where to read more.
int usage_error(const CLI::App& app, int argc, char** argv, const CLI::ParseError& e) {
  std::vector<std::string> commands;
  for (const CLI::App* sub : app.get_subcommands({})) commands.push_back(sub->get_name());
  const std::string first = argc > 1 ? argv[1] : "";
  const bool known = std::find(commands.begin(), commands.end(), first) != commands.end();
  if (!first.empty() && first[0] != '-' && !known) {
    const std::string guess = closest_name(first, commands);
    std::fprintf(stderr, "phrisim: error: unknown command '%s'%s (commands: ", first.c_str(),
                 guess.empty() ? "" : (" (did you mean '" + guess + "'?)").c_str());
    for (size_t i = 0; i < commands.size(); ++i)
      std::fprintf(stderr, "%s%s", i ? ", " : "", commands[i].c_str());
    std::fprintf(stderr, "; see phrisim --help)\n");
    return kExitBadInput;
  }
  std::fprintf(stderr, "phrisim%s%s: error: %s (see phrisim %s--help)\n", known ? " " : "",
               known ? first.c_str() : "", e.what(), known ? (first + " ").c_str() : "");
  return kExitBadInput;
}

int dispatch(int argc, char** argv) {
  CLI::App app{"phrisim: physical human-robot interaction with differential games"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "phrisim 0.1.0");

  std::string file, out;
  std::vector<std::string> files, sets;
  bool video = false, as_json = false;

  auto* run = app.add_subcommand("run", "run a scenario (every point of its sweep)");
  run->add_option("scenario", file, "scenario file")->required();
  run->add_option("-o,--output", out, "output directory (default results/NAME)");
  run->add_option("--set", sets, "override a key: KEY=VALUE (VALUE is YAML)");
  run->add_flag("--video", video, "also render video.mp4");

  int jobs = 1;
  bool resume = false;
  std::string shard;
  auto* batch = app.add_subcommand("batch", "run several scenario files");
  batch->add_option("scenarios", files, "scenario files")->required();
  batch->add_option("-o,--output", out, "output directory (default results)");
  batch->add_option("-j,--jobs", jobs, "parallel workers")->check(CLI::Range(1, 1024));
  batch->add_flag("--resume", resume, "skip complete points");
  batch->add_option("--shard", shard, "run shard I of N (I/N, I from 1): every N-th point");
  bool no_plots = false;
  batch->add_flag("--no-plots", no_plots, "no plots in report.md");

  std::vector<std::string> merge_dirs;
  auto* merge = app.add_subcommand("merge", "join the outputs of batch --shard I/N runs");
  merge->add_option("dirs", merge_dirs, "the shards' output directories")->required();
  merge->add_option("-o,--output", out, "merged output directory")->required();
  merge->add_flag("--no-plots", no_plots, "no plots in report.md");

  std::string golden;
  bool update = false, keep = false;
  auto* regress = app.add_subcommand("regress", "compare runs with stored goldens");
  regress->add_option("scenarios", files, "scenario files")->required();
  regress->add_option("--golden", golden, "golden directory")->required();
  regress->add_flag("--update", update, "write the goldens from this run (never automatic)");
  regress->add_option("-j,--jobs", jobs, "parallel workers")->check(CLI::Range(1, 1024));
  regress->add_flag("--keep", keep, "keep the run's temporary output directory");

  auto* gains = app.add_subcommand("gains", "print the controller gains");
  gains->add_option("scenario", file, "scenario file")->required();
  gains->add_option("--set", sets, "override a key: KEY=VALUE");
  gains->add_flag("--json", as_json, "print JSON");

  auto* stability = app.add_subcommand(
      "stability", "the sampled loop's spectral radius, max gain scale and passivity check");
  stability->add_option("scenario", file, "scenario file")->required();
  stability->add_option("--set", sets, "override a key: KEY=VALUE");
  stability->add_flag("--json", as_json, "print JSON");

  auto* validate = app.add_subcommand("validate", "check scenario files");
  validate->add_option("scenarios", files, "scenario files")->required();

  std::string scenario_for_ioc;
  auto* ioc = app.add_subcommand("ioc", "fit the human's weights by inverse optimal control");
  ioc->add_option("data", file, "recorded trajectory.csv")->required();
  ioc->add_option("--scenario", scenario_for_ioc, "scenario: plant, game, robot weights")
      ->required();
  ioc->add_option("-o,--output", out, "fit file (default: standard output)");
  bool strict = false;
  ioc->add_flag("--strict", strict, "a gain the data do not identify is an error (exit 1)");

  std::optional<double> snapshot_t;
  std::string snapshot_png;
  auto* render = app.add_subcommand("render", "simulate and write a video");
  render->add_option("scenario", file, "scenario file")->required();
  render->add_option("-o,--output", out, "video file (.mp4)")->required();
  render->add_option("--set", sets, "override a key: KEY=VALUE");
  render->add_option("--snapshot", snapshot_t, "also write a PNG of the frame at time T (s)");
  render->add_option("--snapshot-file", snapshot_png, "where the PNG goes (default VIDEO.png)");

  std::string model_out;
  auto* model = app.add_subcommand("model", "the UR5 model");
  model->require_subcommand(1);
  auto* model_export = model->add_subcommand("export", "write the UR5 scene as MJCF");
  model_export->add_option("-o,--output", model_out, "output file (default: standard output)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return usage_error(app, argc, argv, e);
  }
  if (run->parsed()) return cmd_run(file, out, sets, video);
  if (batch->parsed()) return cmd_batch(files, out, jobs, resume, shard, !no_plots);
  if (merge->parsed()) return cmd_merge(merge_dirs, out, !no_plots);
  if (regress->parsed()) return cmd_regress(files, golden, update, jobs, keep);
  if (gains->parsed()) return cmd_gains(file, sets, as_json);
  if (stability->parsed()) return cmd_stability(file, sets, as_json);
  if (validate->parsed()) return cmd_validate(files);
  if (ioc->parsed()) return cmd_ioc(file, scenario_for_ioc, out, strict);
  if (render->parsed()) return cmd_render(file, out, sets, snapshot_t, snapshot_png);
  if (model_export->parsed()) return cmd_model_export(model_out);
  return kExitBadInput;
}

}  // namespace
}  // namespace phrisim

namespace {
// A standard stream that the caller closed (`>&-`) gets /dev/null opened read-only in its slot:
// no file phrisim opens can take descriptor 1 and receive the program's output, and a write to
// it fails (EBADF), which the check at exit reports.
void guard_standard_descriptors() {
  for (int fd = 0; fd <= 2; ++fd)
    if (::fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
      const int n = ::open("/dev/null", O_RDONLY);
      if (n >= 0 && n != fd) {
        ::dup2(n, fd);
        ::close(n);
      }
    }
}

// Every write is checked, standard output included (a full disk, a closed pipe).
int check_stdout(int code) {
  errno = 0;
  std::cout.flush();
  const bool failed = std::fflush(stdout) != 0 || std::ferror(stdout) || !std::cout;
  if (!failed) return code;
  std::fprintf(stderr, "phrisim: error: cannot write to standard output: %s\n",
               std::strerror(errno ? errno : EIO));
  return code ? code : 1;
}
}  // namespace

int main(int argc, char** argv) {
  using namespace phrisim;
  guard_standard_descriptors();
  // Past a file-size limit (ulimit -f) a write must fail with EFBIG, reported with the path,
  // instead of SIGXFSZ killing the process and leaving half-written files. A closed pipe on
  // stdout or stderr (`phrisim batch ... | head -1`) is EPIPE on that write, not the end of a
  // batch half-way.
  std::signal(SIGXFSZ, SIG_IGN);
  std::signal(SIGPIPE, SIG_IGN);
  int code = 0;
  try {
    code = dispatch(argc, argv);
  } catch (const InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    code = kExitBadInput;
  } catch (const std::exception& e) {  // RunError and anything else: the run failed
    std::fprintf(stderr, "phrisim: error: %s\n", e.what());
    code = kExitRunFailed;
  }
  return check_stdout(code);
}
