// Running scenario points end to end: solve the gains, build the engine and the human, run the
// loop, write scenario.resolved.yaml, trajectory.csv, summary.json (and video.mp4).
#pragma once
#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/atomic_file.h"  // write_file_atomic, for the callers of run_point
#include "controllers/controllers.h"
#include "scenario/loader.h"

namespace phrisim {

class MujocoScene;

struct RunOptions {
  bool video = false;     // --video: film every point even when video.enabled is false
  bool progress = false;  // progress lines on stderr
  // The UR5 scene shared by every point of a batch (immutable); loaded on first use if null.
  std::shared_ptr<const MujocoScene> ur5;
  // Non-zero (a signal number, see StopSignals) asks the running point to stop: it is written
  // with status "interrupted" and run_scenario starts no further point.
  const std::atomic<int>* stop = nullptr;
};

struct PointOutcome {
  std::string folder;  // relative to the scenario's output dir ("" without a sweep)
  bool ok = false;
  bool interrupted = false;  // stopped by RunOptions::stop; summary status "interrupted"
  std::string reason;
  nlohmann::ordered_json summary;
};

// The game and the robot's gains of a scenario; throws RunError with the reason when the
// controller cannot be solved.
Game scenario_game(const Scenario& sc);
ControllerGains solve_scenario_gains(const Scenario& sc, const Game& game);
// The "controller" object of summary.json (also what `gains --json` prints).
nlohmann::ordered_json controller_json(const ControllerGains& g);

// 64-bit FNV-1a of `text` as 16 hex digits (stable across builds and machines).
std::string text_hash(const std::string& text);

// What determines a point besides its resolved scenario text: the content of its IOC fit file
// and, on the UR5, of the model. A hash of them ("" when the point reads no such file), written
// to summary.json as `inputs_hash` so that `batch --resume` redoes a point whose inputs changed.
std::string point_inputs_hash(const Scenario& sc);

// Runs one point into `dir` (created if needed). Never throws for run failures: they become
// ok = false with the reason and status "failed" in summary.json. Throws RunError only when the
// output itself cannot be written.
PointOutcome run_point(const ScenarioPoint& point, const std::filesystem::path& dir,
                       const RunOptions& opt);

// Simulates one point and writes only its video to `mp4` (and a PNG of the frame at
// `snapshot_t` to `png` when png is not empty). Throws RunError when the run or the video fails.
void render_point(const ScenarioPoint& point, const std::filesystem::path& mp4, double snapshot_t,
                  const std::filesystem::path& png, const RunOptions& opt);

// Runs every point of a loaded file into `dir` (points in dir/<folder>/ and dir/index.csv when
// the file has a sweep). Returns the outcomes in point order.
std::vector<PointOutcome> run_scenario(const LoadedScenario& file, const std::filesystem::path& dir,
                                       const RunOptions& opt);

// index.csv: one row per point with its folder, sweep keys, status and the summary's scalars.
void write_index(const LoadedScenario& file, const std::vector<PointOutcome>& outcomes,
                 const std::filesystem::path& path);

}  // namespace phrisim
