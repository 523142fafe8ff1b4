// What the sim room reads of a scenario: the plant, the task (start state, references, the
// human's target schedule), the run settings (engine, step, axes, sensor) and the cost windows.
// The scenario composes these (a Scenario is a SimSetup plus names, weights, players, video);
// the sim room never sees a YAML key.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "common/grid.h"
#include "common/problem.h"
#include "common/reference.h"
#include "common/types.h"
#include "controllers/game.h"

namespace phrisim {

struct TaskSpec {
  // 2n each; defaults (the paper's): z0 = 0, ref_h = [1 (n times), 0 (n times)],
  // ref_r = [0.5 (n times), 0 (n times)].
  Vec z0, ref_h, ref_r;
  // task.ref_h_schedule [[t, ref_h], ...]: the human's target is ref_h from t on (piecewise
  // constant; task.ref_h before the first entry). Times strictly increasing, each in
  // (0, duration - dt] and on its own step (see ref_h_schedule_step). Empty = no schedule.
  std::vector<std::pair<double, Vec>> ref_h_schedule;
  // task.ref_h / task.ref_r written as a trajectory (a moving reference): ref_h / ref_r then
  // hold its state [p; v] at t = 0. The loop moves both players' set-points every step
  // (docs/li2019.md, "Moving references"); the closed form is not used.
  std::optional<RefTrajectory> ref_h_traj, ref_r_traj;
  // task.feedforward, with a moving reference: the players add this fraction (unset: 1) of
  // u_ff = M a + D v + K p of their set-points, shared between them by their effort weights
  // (docs/li2019.md); 0 = feedback on the tracking error only (Li et al. 2019).
  std::optional<double> feedforward;
  bool moving() const { return ref_h_traj.has_value() || ref_r_traj.has_value(); }
};

// The step at which a ref_h_schedule entry of time t takes effect: the first sample at or
// after t on the step grid, k = ceil(t / dt), with t a rounding error (1e-9 relative) past a
// grid point counting as on it (3.0 / 0.001 = 2999.9999999999995 is step 3000).
inline long ref_h_schedule_step(double t, double dt) {
  const double steps = t / dt;
  return static_cast<long>(std::ceil(steps - 1e-9 * std::max(1.0, steps)));
}

// Force/torque sensor imperfections for the MuJoCo engine (default off).
struct SensorSpec {
  double noise_std = 0.0;   // N
  double bias = 0.0;        // N, along the task axis
  double filter_tau = 0.0;  // s, first-order low-pass; 0 = none
  double deadband = 0.0;    // N
  uint64_t seed = 2;
};

struct SimSpec {
  std::string engine = "linear";  // linear | mujoco
  double duration = 10.0;         // s
  double dt = 0.001;              // s
  double output_dt = 0.0;         // s; 0 = dt (the loader always fills in the value it means)
  std::string axis = "x";         // mujoco, 1-DOF task: x | y | z (base frame)
  // mujoco: the task coordinates, one per DOF (base frame): x y z = position, rx ry rz = the
  // rotation vector of the orientation relative to the start pose. The loader fills it in
  // ([axis] in 1 DOF); the engine reads `axis` in 1 DOF and `axes` otherwise.
  std::vector<std::string> axes = {"x"};
  SensorSpec sensor;
};

struct MetricsSpec {
  std::vector<double> windows;  // cost windows [0, T]; default {duration}
  bool energy = false;          // power columns, summary.energy and summary.stability
};

// Everything the engines and the step loop need. Scenario derives from it, so a Scenario is
// passed wherever a SimSetup is asked for.
struct SimSetup {
  Plant plant;
  TaskSpec task;
  SimSpec sim;
  MetricsSpec metrics;

  int dof() const { return plant.dof(); }
  double output_dt() const { return sim.output_dt > 0 ? sim.output_dt : sim.dt; }
};

// The sim room's checks (sim_check.cc), each constraint written once; keys are paths from the
// top of a scenario ("sim.dt", "task.ref_h_schedule[0][0]"), since a SimSetup is its top-level
// blocks. The loader reports the first problem at its key; the engines and the loop throw it.
// duration, dt and output_dt (0 = dt) on one grid of at most 1e8 steps.
Problems check_step_grid(const SimSpec& s);
// The task axes: in 1 DOF `axis` (x, y, z) and `axes` agree; else `axes` names `dof` distinct
// axes of x, y, z, rx, ry, rz.
Problems check_axes(const SimSpec& s, int dof);
Problems check_sensor(const SensorSpec& s);
// task.ref_h_schedule on the step grid: each entry a finite target of ref_h's size taking
// effect at its own step in [1, duration / dt - 1], in increasing order.
Problems check_ref_h_schedule(const SimSetup& s);
// All of the above, in this order.
Problems check(const SimSetup& s);

}  // namespace phrisim
