// The typed scenario: what a YAML file (after extends, --set and the sweep point) says, with
// every default filled in. Loading and validation live in loader.h.
#pragma once
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "controllers/game.h"

namespace phrisim {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct TaskSpec {
  // 2n each; defaults (the paper's): z0 = 0, ref_h = [1 (n times), 0 (n times)],
  // ref_r = [0.5 (n times), 0 (n times)].
  Vec z0, ref_h, ref_r;
  // task.ref_h_schedule [[t, ref_h], ...]: the human's target is ref_h from t on (piecewise
  // constant; task.ref_h before the first entry). Times strictly increasing, each in
  // (0, duration - dt] and on its own step (see ref_h_schedule_step). Empty = no schedule.
  std::vector<std::pair<double, Vec>> ref_h_schedule;
};

// The step at which a ref_h_schedule entry of time t takes effect: the first sample at or
// after t on the step grid, k = ceil(t / dt), with t a rounding error (1e-9 relative) past a
// grid point counting as on it (3.0 / 0.001 = 2999.9999999999995 is step 3000).
inline long ref_h_schedule_step(double t, double dt) {
  const double steps = t / dt;
  return static_cast<long>(std::ceil(steps - 1e-9 * std::max(1.0, steps)));
}

// controller.alpha may be a number, a schedule [[t, alpha], ...] or driven by a law.
struct ArbitrationSpec {
  bool enabled = false;  // true when controller.arbitration is given
  std::string law = "force";
  double gain = 0.02;  // 1/(N s)
  double alpha_min = 0.05;
  double alpha_max = 0.95;
  double rate_limit = 0.5;  // 1/s
};

struct SwitchingSpec {
  ControllerType human_leads = ControllerType::cgt;
  ControllerType robot_leads = ControllerType::ncgt;
  double threshold = 0.5;
  double hysteresis = 0.05;  // half-width
  double blend = 0.1;        // s
};

struct ControllerSpec {
  // With switching: the controller active at t = 0 (human leads iff alpha >= threshold).
  ControllerType type = ControllerType::cgt;
  bool switching = false;  // controller.type: switching (then `switch_spec` applies)
  double alpha = 0.5;      // the number (or the schedule's value at t = 0)
  std::vector<std::pair<double, double>> alpha_schedule;  // [[t, alpha], ...]; empty = constant
  ArbitrationSpec arbitration;
  SwitchingSpec switch_spec;
};

struct NoiseSpec {
  double std = 0.0;  // N
  enum class Kind { white, ou } kind = Kind::white;
  double tau = 0.1;  // s, OU correlation time
  uint64_t seed = 1;
};

struct BeliefSpec {
  std::optional<ControllerType> type;  // default: the robot's controller
  std::optional<double> alpha;         // default: the robot's alpha
};

struct HumanSpec {
  std::string model = "ideal";  // ideal | ioc
  std::string fit;  // with model: ioc; absolute path (resolved relative to the file it was
                    // written in; a --set value relative to the working directory); "" = none
  NoiseSpec noise;
  double delay = 0.0;        // s
  double lag = 0.0;          // s
  double saturation = kInf;  // N
  double rate_limit = kInf;  // N/s
  BeliefSpec belief;
};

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
};

struct VideoSpec {
  bool enabled = false;
  int width = 640;
  int height = 480;
  double fps = 30;
  std::string camera = "side";
  std::string backend = "osmesa";  // osmesa | egl
  std::string quality = "default";
  double force_scale = 0;  // N per metre of force arrow; 0: from the run's peak at t = 0
};

struct Scenario {
  std::string name = "scenario";  // default: the file's stem (if a valid name), else this
  std::string description;        // free text, not used by any computation
  std::string source_file;        // the file it was loaded from (for relative paths)
  Plant plant;
  TaskSpec task;
  Weights weights;
  ControllerSpec controller;
  HumanSpec human;
  SimSpec sim;
  MetricsSpec metrics;
  VideoSpec video;

  int dof() const { return plant.dof(); }
  double output_dt() const { return sim.output_dt > 0 ? sim.output_dt : sim.dt; }
};

}  // namespace phrisim
