#include "runner/runner.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>

#include "common/error.h"
#include "common/numfmt.h"
#include "human_models/human.h"
#include "render/video_recorder.h"
#include "runner/from_scenario.h"
#include "sim/linear_engine.h"
#include "sim/loop.h"
#include "sim/mujoco/mujoco_engine.h"
#include "sim/mujoco/mujoco_scene.h"
#include "sim/trajectory_writer.h"

#include <sys/resource.h>
#include <chrono>

namespace phrisim {
namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

Game scenario_game(const Scenario& sc) {
  try {
    return make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  } catch (const std::invalid_argument& e) {
    throw RunError(std::string("cannot build the game: ") + e.what());
  }
}

ControllerGains solve_scenario_gains(const Scenario& sc, const Game& game) {
  // The gains at t = 0 of the policy the run would use (alpha clamped by an arbitration law,
  // the controller a switching threshold picks); throws RunError when they cannot be solved.
  return make_robot_policy(sc, game)->gains();
}

namespace {

json matrix_json(const Mat& m) {
  json rows = json::array();
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < m.cols(); ++j) row.push_back(m(i, j));
    rows.push_back(row);
  }
  return rows;
}

json vector_json(const Vec& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v(i));
  return a;
}

// A sweep value as written: a number when it reads as one, else the text.
json sweep_value_json(const std::string& text) {
  char* end = nullptr;
  errno = 0;
  const double x = std::strtod(text.c_str(), &end);
  if (!text.empty() && end == text.c_str() + text.size() && errno == 0) return x;
  return text;
}

}  // namespace

json controller_json(const ControllerGains& g) {
  json c;
  c["type"] = to_string(g.type);
  c["alpha"] = g.alpha;
  c["K_h"] = matrix_json(g.K_h);
  c["K_r"] = matrix_json(g.K_r);
  if (g.type == ControllerType::cgt) c["z_ref"] = vector_json(g.z_ref);
  json eig = json::array();
  for (Eigen::Index i = 0; i < g.eig_closed_loop.size(); ++i)
    eig.push_back({g.eig_closed_loop(i).real(), g.eig_closed_loop(i).imag()});
  c["eig_closed_loop"] = eig;
  c["residual"] = g.residual;
  if (g.type == ControllerType::ncgt) c["iterations"] = g.iterations;
  return c;
}

void write_file_atomic(const fs::path& path, const std::string& text) {
  const fs::path part = path.string() + ".part";
  std::FILE* f = std::fopen(part.c_str(), "wb");
  if (!f) throw RunError("cannot write " + path.string() + ": " + std::strerror(errno));
  const bool wrote = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  const bool flushed = std::fflush(f) == 0;
  const bool closed = std::fclose(f) == 0;
  std::error_code ec;
  if (!wrote || !flushed || !closed) {
    const std::string why = std::strerror(errno);
    fs::remove(part, ec);
    throw RunError("cannot write " + path.string() + ": " + why);
  }
  fs::rename(part, path, ec);
  if (ec) throw RunError("cannot write " + path.string() + ": " + ec.message());
}

namespace {

std::unique_ptr<Engine> make_engine(const Scenario& sc, const RunOptions& opt) {
  if (sc.sim.engine == "linear")
    return std::make_unique<LinearEngine>(sc.plant, sc.task.z0, sc.sim.dt);
  if (sc.sim.engine == "mujoco")
    return make_mujoco_engine(opt.ur5 ? opt.ur5 : load_ur5_scene(), sc);
  throw RunError("unknown engine '" + sc.sim.engine + "'");
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

json costs_json(const RunMetrics& m) {
  json costs = json::object();
  for (const WindowMetrics& w : m.windows)
    costs[fmt_double(w.T)] = {{"J_h", w.J_h}, {"J_r", w.J_r}, {"E_u", w.E_u}};
  return costs;
}

void ensure_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir))
    throw RunError("cannot create output directory " + dir.string() + ": " +
                   (ec ? ec.message() : "not a directory"));
}

}  // namespace

namespace {

// True when the scenario uses the role-arbitration keys (interface.md): trajectory.csv then
// has `alpha` and `active` columns and summary.json `switches` and `alpha_final`.
bool uses_arbitration(const Scenario& sc) {
  const ControllerSpec& c = sc.controller;
  return c.switching || c.arbitration.enabled || !c.alpha_schedule.empty();
}

// One simulated point: the gains, the engine, the human and the loop, with the given sinks.
struct Simulation {
  Game game;
  std::unique_ptr<RobotPolicy> policy;  // fixed gains, or gains that follow alpha / switch
  ControllerGains robot;                // the gains at t = 0
  std::unique_ptr<Engine> engine;
  std::unique_ptr<Human> human;
  bool closed_form = false;

  Simulation(const Scenario& sc, const RunOptions& opt)
      : game(scenario_game(sc)), policy(make_robot_policy(sc, game)), robot(policy->gains()) {
    human = std::make_unique<Human>(sc.human, game, robot, sc.sim.dt, fitted_weights(sc.human));
    engine = make_engine(sc, opt);
    closed_form = policy->fixed() && sc.sim.engine == "linear" && human->is_ideal();
  }

  LoopResult run(const Scenario& sc, const LoopOutputs& out) {
    return closed_form ? run_closed_form(sc, game, robot, *human, out)
                       : run_stepped(sc, game, *policy, *human, *engine, out);
  }
};

Vec shared_reference(const ControllerGains& g) {
  return g.type == ControllerType::cgt ? g.z_ref : Vec();
}

}  // namespace

PointOutcome run_point(const ScenarioPoint& point, const fs::path& dir, const RunOptions& opt) {
  const Scenario& sc = point.scenario;
  const auto wall_start = std::chrono::steady_clock::now();
  ensure_dir(dir);
  // A point is complete when summary.json exists: remove an old one before anything else.
  std::error_code ec;
  fs::remove(dir / "summary.json", ec);
  fs::remove(dir / "video.mp4", ec);
  write_file_atomic(dir / "scenario.resolved.yaml", point.resolved_yaml);

  PointOutcome outcome;
  outcome.folder = point.folder;
  json summary;
  summary["name"] = sc.name;
  summary["status"] = "failed";
  if (!point.sweep_values.empty()) {
    json p = json::object();
    for (const auto& [key, value] : point.sweep_values) p[key] = sweep_value_json(value);
    summary["point"] = p;
  }
  double t_reached = -1;
  try {
    Simulation sim(sc, opt);
    summary["controller"] = controller_json(sim.robot);
    TrajectoryColumns cols;
    cols.dof = sc.dof();
    cols.alpha_active = uses_arbitration(sc);
    cols.ref_h = !sc.task.ref_h_schedule.empty();
    cols.engine_extras = sim.engine->extra_columns();
    TrajectoryWriter traj(dir / "trajectory.csv", cols);
    std::unique_ptr<VideoRecorder> video;
    LoopOutputs out;
    // The loop stops on a signal (opt.stop) or, with -1, once the trajectory cannot be written
    // any more (a full disk would otherwise be found out only at the end of a long run).
    std::atomic<int> stop{0};
    out.stop = &stop;
    out.on_output = [&](const Sample& s) {
      traj.write(s);
      if (traj.failed())
        stop = -1;
      else if (opt.stop && opt.stop->load(std::memory_order_relaxed) != 0)
        stop = opt.stop->load();
    };
    if (opt.video || sc.video.enabled) {
      video = std::make_unique<VideoRecorder>(sc.video, sc, dir / "video.mp4",
                                              shared_reference(sim.robot));
      out.frame_times = VideoRecorder::frame_times(sc.sim.duration, sc.video.fps);
      out.on_frame = [&](const Sample& s) { video->add_frame(s); };
    }
    const LoopResult r = sim.run(sc, out);
    t_reached = r.t_end;
    traj.close();
    if (video) video->finish();
    summary["status"] = r.ok ? "ok" : r.interrupted ? "interrupted" : "failed";
    if (!r.ok) summary["reason"] = r.reason;
    summary["solution"] = sim.closed_form ? "closed_form" : "stepped";
    summary["costs"] = costs_json(r.metrics);
    summary["E_u"] = r.metrics.E_u;
    summary["settling_time"] = r.metrics.settling_time;
    summary["overshoot_pct"] = r.metrics.overshoot_pct;
    summary["final_state"] = vector_json(r.metrics.final_state);
    summary["t_end"] = r.t_end;
    if (uses_arbitration(sc)) {
      json sw = json::array();
      for (const SwitchEvent& e : sim.policy->switches())
        sw.push_back({{"t", e.t}, {"from", to_string(e.from)}, {"to", to_string(e.to)}});
      summary["switches"] = sw;
      summary["alpha_final"] = sim.policy->alpha();
    }
    const auto warnings = sim.engine->warnings();
    if (!warnings.empty()) summary["warnings"] = warnings;
    outcome.ok = r.ok;
    outcome.interrupted = r.interrupted;
    outcome.reason = r.reason;
  } catch (const RunError& e) {
    summary["status"] = "failed";
    summary["reason"] = e.what();
    if (t_reached >= 0) summary["t_end"] = t_reached;  // how far the run got (a write failure)
    outcome.ok = false;
    outcome.reason = e.what();
  }
  // Machine-dependent figures live under "resources" (left out of identity comparisons).
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  summary["resources"] = {{"peak_rss_mb", peak_rss_mb()}, {"wall_s", wall}};
  outcome.summary = summary;
  write_file_atomic(dir / "summary.json", summary.dump(2) + "\n");
  return outcome;
}

void render_point(const ScenarioPoint& point, const fs::path& mp4, double snapshot_t,
                  const fs::path& png, const RunOptions& opt) {
  const Scenario& sc = point.scenario;
  Simulation sim(sc, opt);
  VideoRecorder video(sc.video, sc, mp4, shared_reference(sim.robot));
  if (!png.empty()) video.set_snapshot(snapshot_t, png);
  LoopOutputs out;
  out.frame_times = VideoRecorder::frame_times(sc.sim.duration, sc.video.fps);
  out.on_frame = [&](const Sample& s) { video.add_frame(s); };
  const LoopResult r = sim.run(sc, out);
  if (!r.ok) throw RunError("the run stopped early: " + r.reason);
  video.finish();
}

void write_index(const LoadedScenario& file, const std::vector<PointOutcome>& outcomes,
                 const fs::path& path) {
  // Columns: folder, sweep keys, status, then the summary's scalars (costs per window).
  std::vector<std::string> windows;
  for (const ScenarioPoint& p : file.points)
    for (double T : p.scenario.metrics.windows)
      if (std::find(windows.begin(), windows.end(), fmt_double(T)) == windows.end())
        windows.push_back(fmt_double(T));
  std::string csv = "folder";
  for (const std::string& k : file.sweep_keys) csv += "," + k;
  csv += ",status";
  for (const std::string& w : windows) csv += ",J_h_" + w + ",J_r_" + w;
  csv += ",E_u,settling_time,overshoot_pct,reason\n";
  auto number = [&](const json& j, const char* key) {
    if (!j.contains(key) || !j[key].is_number()) return std::string();
    return fmt_double(j[key].get<double>());
  };
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
    return q + "\"";
  };
  for (size_t i = 0; i < outcomes.size(); ++i) {
    const PointOutcome& o = outcomes[i];
    csv += quoted(o.folder);
    for (const auto& kv : file.points[i].sweep_values) csv += "," + quoted(kv.second);
    csv += o.ok ? ",ok" : o.interrupted ? ",interrupted" : ",failed";
    for (const std::string& w : windows) {
      const json* c = o.summary.contains("costs") && o.summary["costs"].contains(w)
                          ? &o.summary["costs"][w]
                          : nullptr;
      csv += "," + (c ? number(*c, "J_h") : std::string());
      csv += "," + (c ? number(*c, "J_r") : std::string());
    }
    csv += "," + number(o.summary, "E_u") + "," + number(o.summary, "settling_time") + "," +
           number(o.summary, "overshoot_pct") + "," + (o.ok ? std::string() : quoted(o.reason));
    csv += "\n";
  }
  write_file_atomic(path, csv);
}

std::vector<PointOutcome> run_scenario(const LoadedScenario& file, const fs::path& dir,
                                       const RunOptions& options) {
  RunOptions opt = options;
  for (const ScenarioPoint& p : file.points)
    if (p.scenario.sim.engine == "mujoco" && !opt.ur5) opt.ur5 = load_ur5_scene();
  std::vector<PointOutcome> outcomes;
  ensure_dir(dir);
  for (size_t i = 0; i < file.points.size(); ++i) {
    if (opt.stop && opt.stop->load() != 0) break;  // a signal: start no further point
    const ScenarioPoint& p = file.points[i];
    const fs::path pdir = file.has_sweep ? dir / p.folder : dir;
    outcomes.push_back(run_point(p, pdir, opt));
    if (opt.progress)
      std::fprintf(stderr, "[%zu/%zu] %s%s\n", i + 1, file.points.size(),
                   p.folder.empty() ? file.name.c_str() : p.folder.c_str(),
                   outcomes.back().ok ? "" : (": failed: " + outcomes.back().reason).c_str());
  }
  if (file.has_sweep) write_index(file, outcomes, dir / "index.csv");
  return outcomes;
}

}  // namespace phrisim
