// The step loop: each step the human and the robot controller act on the engine's state and
// the engine advances. The loop never throws mid-run: it stops with a reason (NaN, divergence,
// the engine's own limits) and keeps what was recorded.
#pragma once
#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "controllers/robot_policy.h"
#include "human_models/human.h"
#include "sim/engine.h"
#include "sim/metrics.h"
#include "sim/sample.h"
#include "sim/sim_spec.h"

namespace phrisim {

using SampleSink = std::function<void(const Sample&)>;

struct LoopOutputs {
  SampleSink on_output;             // every output sample (sim.output_dt), t = 0 .. duration
  SampleSink on_frame;              // video frames, at the steps nearest to `frame_times`
  std::vector<double> frame_times;  // sorted, in [0, duration]
  // When set and non-zero (a signal number), the loop stops at the next step: ok = false,
  // interrupted = true. Checked once per step (a relaxed atomic load).
  const std::atomic<int>* stop = nullptr;
};

struct LoopResult {
  bool ok = true;
  bool interrupted = false;  // stopped by LoopOutputs::stop (not a failure of the run itself)
  std::string reason;        // why the run stopped early
  double t_end = 0;          // time of the last recorded state
  RunMetrics metrics;
};

// Number of steps of length dt in `duration`; throws InputError when it is not a whole number.
long whole_steps(double duration, double dt, const char* what);

// A change of the human's target (task.ref_h_schedule) at the step it takes effect.
struct RefChange {
  long step;  // ref_h_schedule_step(t, dt): the first sample at or after t
  Vec ref_h;
};
// The schedule's changes in step order. An entry whose ref_h equals (bitwise) the target in
// force is no change and is left out, so such a run is the run without it, bit for bit.
// Throws InputError for entries the loader would reject (size, finiteness, steps not in
// [1, duration / dt - 1] or not strictly increasing).
std::vector<RefChange> ref_h_changes(const SimSetup& sc);

// Steps `engine` from its current state for sc.sim.duration; the robot acts through `robot`.
// Each step k: robot.update, then (at a RefChange's step) the new target to the robot, the
// human and the costs, then the efforts.
LoopResult run_stepped(const SimSetup& sc, const Game& game, RobotPolicy& robot, Human& human,
                       Engine& engine, const LoopOutputs& out);
// The same with constant gains.
LoopResult run_stepped(const SimSetup& sc, const Game& game, const ControllerGains& robot,
                       Human& human, Engine& engine, const LoopOutputs& out);

// The linear plant with a noise-free ideal human and fixed gains: the closed loop is affine LTI
// between changes of ref_h and is solved exactly (matrix exponential of the augmented system)
// on the output grid, each segment from the exact state at its start (a change between two
// output samples is evaluated exactly at its step time). The human is told the changes (it
// ends in the last segment's state).
LoopResult run_closed_form(const SimSetup& sc, const Game& game, const ControllerGains& robot,
                           Human& human, const LoopOutputs& out);

}  // namespace phrisim
