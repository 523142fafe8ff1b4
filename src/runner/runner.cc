#include "runner/runner.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>

#include "common/bounded_read.h"
#include "common/error.h"
#include "common/numfmt.h"
#include "controllers/energy_tank.h"
#include "human_models/human.h"
#include "render/video_recorder.h"
#include "runner/estimation_summary.h"
#include "runner/from_scenario.h"
#include "runner/output_dir.h"
#include "runner/safety.h"
#include "sim/energy.h"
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

std::string text_hash(const std::string& text) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

namespace {
// The bytes of an input file, or a marker of why there are none (a missing fit file then
// hashes differently from any content, and the run itself reports the problem).
std::string input_file_bytes(const fs::path& path) {
  constexpr size_t kMaxInputBytes = size_t{64} << 20;
  ReadFailure why = ReadFailure::none;
  std::string bytes = read_file_bounded(path, kMaxInputBytes, &why);
  return why == ReadFailure::none ? bytes : "<" + read_failure_text(why, kMaxInputBytes) + ">";
}
}  // namespace

std::string point_inputs_hash(const Scenario& sc) {
  std::string inputs;
  if (!sc.human.fit.empty()) inputs += "fit\n" + input_file_bytes(sc.human.fit) + "\n";
  if (sc.sim.engine == "mujoco") inputs += "model\n" + input_file_bytes(ur5_scene_path()) + "\n";
  return inputs.empty() ? std::string() : text_hash(inputs);
}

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

namespace {

std::unique_ptr<Engine> make_engine(const Scenario& sc, const RunOptions& opt) {
  const double arm_mass = sc.human.arm_mass.value_or(0.0);
  if (sc.sim.engine == "linear")
    return arm_mass > 0 ? std::make_unique<LinearEngine>(sc.plant, sc.task.z0, sc.sim.dt, arm_mass)
                        : std::make_unique<LinearEngine>(sc.plant, sc.task.z0, sc.sim.dt);
  if (sc.sim.engine == "mujoco")
    return make_mujoco_engine(opt.ur5 ? opt.ur5 : load_ur5_scene(), sc, arm_mass);
  throw RunError("unknown engine '" + sc.sim.engine + "'");
}

double peak_rss_mb() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

// The plant the engine steps (human.arm_mass added to M on the linear engine; the UR5's
// admittance has the scenario's plant).
Plant engine_plant(const Scenario& sc) {
  Plant p = sc.plant;
  const double m = sc.human.arm_mass.value_or(0.0);
  if (sc.sim.engine == "linear" && m > 0) p.M += m * Mat::Identity(p.dof(), p.dof());
  return p;
}

}  // namespace

static json energy_json(const Scenario& sc, const Simulation& sim, const EnergyMonitor& mon,
                        const LoopResult& r) {
  const EnergyTotals e =
      sim.closed_form ? closed_form_energy(sim.game, engine_plant(sc), r.closed_form_segments,
                                           r.t_end, r.metrics.final_state)
                      : mon.totals(r.metrics.final_state);
  json j = {{"E_h", e.E_h},
            {"E_r", e.E_r},
            {"E_dissipated", e.E_dissipated},
            {"dE_kinetic", e.dE_kinetic},
            {"dE_potential", e.dE_potential},
            {"balance_error", e.balance_error()},
            {"E_obs_min", mon.E_obs_min()}};
  if (mon.has_tank()) {
    j["E_tank_min"] = mon.E_tank_min();
    j["tank_limited_steps"] = sim.tank->limited_steps();
  }
  return j;
}

namespace {

json costs_json(const RunMetrics& m) {
  json costs = json::object();
  for (const WindowMetrics& w : m.windows)
    costs[fmt_double(w.T)] = {{"J_h", w.J_h}, {"J_r", w.J_r}, {"E_u", w.E_u}};
  return costs;
}

}  // namespace

namespace {

// True when the scenario uses the role-arbitration keys (interface.md): trajectory.csv then
// has `alpha` and `active` columns and summary.json `switches` and `alpha_final`.
bool uses_arbitration(const Scenario& sc) {
  const ControllerSpec& c = sc.controller;
  return c.switching || c.arbitration.enabled || !c.alpha_schedule.empty();
}

// Runs `f`, turning a RunError into an IoError: the video's failures (no OSMesa, a full disk)
// are not the run's numbers.
template <class F>
auto as_io_failure(F&& f) {
  try {
    return f();
  } catch (const IoError&) {
    throw;
  } catch (const RunError& e) {
    throw IoError(e.what());
  }
}

Vec shared_reference(const ControllerGains& g) {
  return g.type == ControllerType::cgt ? g.z_ref : Vec();
}

}  // namespace

Simulation::Simulation(const Scenario& sc, const RunOptions& opt)
    : game(scenario_game(sc)), policy(make_robot_policy(sc, game)), robot(policy->gains()) {
  human = std::make_unique<Human>(sc.human, game, robot, sc.sim.dt, fitted_weights(sc.human));
  if (sc.controller.energy_tank.enabled) {
    auto t =
        std::make_unique<EnergyTankPolicy>(std::move(policy), sc.controller.energy_tank, sc.sim.dt);
    tank = t.get();
    policy = std::move(t);
  }
  engine = make_engine(sc, opt);
  closed_form = !opt.stepped && !sc.task.moving() && policy->fixed() && sc.sim.engine == "linear" &&
                human->is_ideal() && !sc.human.arm_mass.value_or(0.0) &&
                !sc.controller.energy_tank.enabled;
}

LoopResult Simulation::run(const Scenario& sc, const LoopOutputs& out) {
  return closed_form ? run_closed_form(sc, game, robot, *human, out)
                     : run_stepped(sc, game, *policy, *human, *engine, out);
}

namespace {
// human.belief.source: estimated: the human's estimate of the robot against the robot's gain.
json human_estimation(const Scenario& sc, const Simulation& sim) {
  const RobotBelief* b = sim.policy->belief();
  return human_estimation_json(*sim.human->robot_estimate(), b ? b->K_r : sim.policy->gains().K_r,
                               sim.human->law_gain(), sim.human->belief_updates(),
                               sim.human->belief_failed_updates(), sc.human.belief.estimator.kind);
}
}  // namespace

PointOutcome run_point(const ScenarioPoint& point, const fs::path& dir, const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  ensure_directory(dir);
  // A point is complete when summary.json exists: remove an old one before anything else.
  std::error_code ec;
  fs::remove(dir / "summary.json", ec);
  fs::remove(dir / "video.mp4", ec);
  write_file_atomic(dir / "scenario.resolved.yaml", point.resolved_yaml());

  PointOutcome outcome = simulate_point(
      point, opt,
      [&](const TrajectoryColumns& cols) {
        return std::make_unique<TrajectoryWriter>(dir / "trajectory.csv", cols);
      },
      dir / "video.mp4");
  // Machine-dependent figures live under "resources" (left out of identity comparisons).
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  outcome.summary["resources"] = {{"peak_rss_mb", peak_rss_mb()}, {"wall_s", wall}};
  write_file_atomic(dir / "summary.json",
                    outcome.summary.dump(2, ' ', false, json::error_handler_t::replace) + "\n");
  return outcome;
}

PointOutcome simulate_point(const ScenarioPoint& point, const RunOptions& opt,
                            const TrajectorySinkFactory& open_trajectory,
                            const fs::path& video_path) {
  const Scenario& sc = point.scenario;
  PointOutcome outcome;
  outcome.folder = point.folder;
  json summary;
  summary["name"] = sc.name;
  summary["status"] = "failed";
  if (const std::string h = point_inputs_hash(sc); !h.empty()) summary["inputs_hash"] = h;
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
    if (sc.task.moving()) cols.ref_h = cols.ref_r = true;  // moving references
    cols.engine_extras = sim.engine->extra_columns();
    std::unique_ptr<EnergyMonitor> energy;
    if (sc.metrics.energy) {
      cols.energy = true;
      cols.safety = {"E_obs"};
      if (sim.tank) cols.safety.push_back("E_tank");
      energy = std::make_unique<EnergyMonitor>(engine_plant(sc),
                                               sim.closed_form ? sc.output_dt() : sc.sim.dt,
                                               sc.sim.engine == "mujoco");
      if (sim.tank) energy->report_tank(sim.tank->level());
      summary["stability"] = stability_summary(sc, sim.robot.K_r, *sim.human);
    }
    for (const std::string& c : sim.policy->extra_columns()) cols.engine_extras.push_back(c);
    // controller.human_model: estimated: the estimate's columns and summary block.
    const EstimatedPolicy* estimating = sim.policy->estimation();  // through a tank too
    cols.estimation = estimating != nullptr;
    std::unique_ptr<EstimationTracker> tracker;
    if (estimating) tracker = std::make_unique<EstimationTracker>(sc.task.ref_r);
    const std::unique_ptr<TrajectorySink> traj = open_trajectory(cols);
    std::unique_ptr<VideoRecorder> video;
    LoopOutputs out;
    out.monitor = energy.get();
    // The loop stops on a signal (opt.stop) or, with -1, once the trajectory cannot be written
    // any more (a full disk would otherwise be found out only at the end of a long run).
    std::atomic<int> stop{0};
    out.stop = &stop;
    out.on_output = [&](const Sample& s) {
      traj->write(s);
      if (tracker) tracker->add(s);
      if (traj->failed())
        stop = -1;
      else if (opt.stop && opt.stop->load(std::memory_order_relaxed) != 0)
        stop = opt.stop->load();
    };
    if (!video_path.empty() && (opt.video || sc.video.enabled)) {
      video = as_io_failure([&] {
        return std::make_unique<VideoRecorder>(sc.video, sc, video_path,
                                               shared_reference(sim.robot));
      });
      out.frame_times = VideoRecorder::frame_times(sc.sim.duration, sc.video.fps);
      out.on_frame = [&](const Sample& s) {
        video->add_frame(s);
        if (opt.stop && opt.stop->load(std::memory_order_relaxed) != 0) stop = opt.stop->load();
      };
    }
    const LoopResult r = sim.run(sc, out);
    t_reached = r.t_end;
    traj->close();
    if (video) as_io_failure([&] { video->finish(); });
    summary["status"] = r.ok            ? "ok"
                        : r.interrupted ? "interrupted"
                        : r.diverged    ? "diverged"
                                        : "failed";
    if (!r.ok) summary["reason"] = r.reason;
    if (r.diverged)  // when |z| passed kDivergenceBound (the rows stop one step before)
      summary["t_diverged"] = r.t_end + (sim.closed_form ? sc.output_dt() : sc.sim.dt);
    summary["solution"] = sim.closed_form ? "closed_form" : "stepped";
    if (r.ok) {  // the metrics of a run that stopped early would describe a different run
      summary["costs"] = costs_json(r.metrics);
      summary["E_u"] = r.metrics.E_u;
      summary["settling_time"] = r.metrics.settling_time;
      summary["overshoot_pct"] = r.metrics.overshoot_pct;
      summary["final_state"] = vector_json(r.metrics.final_state);
    }
    summary["t_end"] = r.t_end;
    if (energy && (r.ok || r.diverged)) summary["energy"] = energy_json(sc, sim, *energy, r);
    if (uses_arbitration(sc)) {
      json sw = json::array();
      for (const SwitchEvent& e : sim.policy->switches())
        sw.push_back({{"t", e.t}, {"from", to_string(e.from)}, {"to", to_string(e.to)}});
      summary["switches"] = sw;
      summary["alpha_final"] = sim.policy->alpha();
    }
    if (tracker) summary["estimation"] = tracker->json(*estimating, sim.human->law_gain());
    if (sim.human->robot_estimate()) summary["human_estimation"] = human_estimation(sc, sim);
    const auto warnings = sim.engine->warnings();
    if (!warnings.empty()) summary["warnings"] = warnings;
    outcome.ok = r.ok;
    outcome.interrupted = r.interrupted;
    outcome.reason = r.reason;
  } catch (const InputError&) {
    throw;                             // a bad scenario, not a failed point
  } catch (const std::exception& e) {  // RunError, and any numerical routine's own exception
    summary["status"] = "failed";
    summary["reason"] = e.what();
    // An I/O failure (disk full, file limit, no video backend) is redone by batch --resume.
    summary["failure"] = dynamic_cast<const IoError*>(&e) ? "io" : "run";
    if (t_reached >= 0) summary["t_end"] = t_reached;  // how far the run got (a write failure)
    outcome.ok = false;
    outcome.reason = e.what();
  }
  outcome.summary = std::move(summary);
  return outcome;
}

void render_point(const ScenarioPoint& point, const fs::path& mp4, double snapshot_t,
                  const fs::path& png, const RunOptions& opt) {
  const Scenario& sc = point.scenario;
  Simulation sim(sc, opt);
  VideoRecorder video(sc.video, sc, mp4, shared_reference(sim.robot));
  if (!png.empty()) video.set_snapshot(snapshot_t, png);
  LoopOutputs out;
  out.stop = opt.stop;  // SIGINT/SIGTERM: the frame loop stops, the video is not written
  out.frame_times = VideoRecorder::frame_times(sc.sim.duration, sc.video.fps);
  out.on_frame = [&](const Sample& s) { video.add_frame(s); };
  const LoopResult r = sim.run(sc, out);
  if (r.interrupted) throw RunError("interrupted: no video written (" + r.reason + ")");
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
  auto number = [&](const json& j, const char* key) {  // for reading: 6 significant digits
    if (!j.contains(key) || !j[key].is_number()) return std::string();
    return fmt_readable(j[key].get<double>());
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
    // A diverged point is a failed one (batch counts it so) whose status says why.
    const bool diverged = o.summary.contains("status") && o.summary["status"] == "diverged";
    csv += o.ok ? ",ok" : o.interrupted ? ",interrupted" : diverged ? ",diverged" : ",failed";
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
  std::vector<std::string> folders;
  if (file.has_sweep)
    for (const ScenarioPoint& p : file.points) folders.push_back(p.folder);
  ensure_directory(dir);
  const DirLock lock(dir);  // a second process on this folder fails instead of mixing files
  prepare_output_dir(dir, file.path, folders, /*keep_listed=*/false);
  std::vector<PointOutcome> outcomes;
  for (size_t i = 0; i < file.points.size(); ++i) {
    if (opt.stop && opt.stop->load() != 0) break;  // a signal: start no further point
    const ScenarioPoint& p = file.points[i];
    if (file.has_sweep) {  // written aside and renamed into place when complete
      const fs::path final_dir = dir / p.folder, tmp = point_tmp_dir(final_dir);
      std::error_code ec;
      fs::remove_all(tmp, ec);
      outcomes.push_back(run_point(p, tmp, opt));
      move_into_place(tmp, final_dir);
    } else {
      outcomes.push_back(run_point(p, dir, opt));
    }
    if (opt.progress)
      std::fprintf(stderr, "[%zu/%zu] %s%s\n", i + 1, file.points.size(),
                   p.folder.empty() ? file.name.c_str() : p.folder.c_str(),
                   outcomes.back().ok ? "" : (": failed: " + outcomes.back().reason).c_str());
  }
  if (file.has_sweep) write_index(file, outcomes, dir / "index.csv");
  finish_output_dir(dir, file.path, folders);
  return outcomes;
}

}  // namespace phrisim
