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
class StepMonitor;  // sim/energy.h
}

namespace phrisim {

using SampleSink = std::function<void(const Sample&)>;

struct LoopOutputs {
  SampleSink on_output;             // every output sample (sim.output_dt), t = 0 .. duration
  SampleSink on_frame;              // video frames, at the steps nearest to `frame_times`
  std::vector<double> frame_times;  // sorted, in [0, duration]
  // When set and non-zero (a signal number), the loop stops at the next step: ok = false,
  // interrupted = true. Checked once per step (a relaxed atomic load).
  const std::atomic<int>* stop = nullptr;
  // metrics.energy: told every row before it is recorded and every step before the engine
  // advances (closed form: every output sample).
  StepMonitor* monitor = nullptr;
};

struct LoopResult {
  bool ok = true;
  bool interrupted = false;  // stopped by LoopOutputs::stop (not a failure of the run itself)
  std::string reason;        // why the run stopped early
  double t_end = 0;          // time of the last recorded state
  RunMetrics metrics;
  // The state left kDivergenceBound (or became NaN): `reason` says when (status `diverged`).
  bool diverged = false;
  std::vector<AffineSegment> closed_form_segments = {};  // run_closed_form's pieces (energy)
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

// Moving references (task.ref_h / ref_r trajectories, docs/li2019.md "Moving references"):
// at step k the set-points follow the references sampled at t_k (zero-order hold over the
// step) and each player adds its share of the feedforward u_ff = M a_s + D v_s + K p_s of its
// set-point s (evaluated at the step's midpoint t_k + dt / 2, so that the held effort is the
// step's mean to O(dt^2)): u_h,ff = c S_h f_h, u_r,ff = c S_r f_r with
// S_h = R_h^-1 (R_h^-1 + R_r^-1)^-1, S_r = I - S_h and c = task.feedforward (default 1).
// When both players aim at the same trajectory r, f_h = f_r = M a + D v + K p and the
// reference solves the closed loop (up to the hold's O(dt^2)). The samples carry both
// references (ref_h, ref_r). run_closed_form does not take moving references.

// The step loop one step at a time: run_stepped drives it with the robot controller's own
// effort, the Python Env (src/python) with an effort chosen in Python. The constructor
// prepares step 0 and each advance() the next: step k is robot.update, then (at a RefChange's
// step) the new target to the robot, the human and the costs, then the efforts.
class Stepper {
 public:
  // Steps `engine` from its current state for sc.sim.duration. The arguments must outlive the
  // stepper. Throws InputError when duration or output_dt is not a whole number of steps.
  Stepper(const SimSetup& sc, const Game& game, RobotPolicy& robot, Human& human, Engine& engine,
          const LoopOutputs& out);
  Stepper(const Stepper&) = delete;
  Stepper& operator=(const Stepper&) = delete;

  // Step k as prepared, not yet recorded: t, z, f_meas, the human's efforts, alpha, active,
  // ref_h, and in u_r the robot controller's own effort.
  const Sample& current() const { return s_; }
  long step() const { return k_; }
  long steps() const { return steps_; }
  // True once the last step (t = duration) was recorded or the run stopped early.
  bool done() const { return done_; }
  // Records step k with the robot's effort u_r (held over [t_k, t_k + dt)), integrates the
  // step's costs, advances the engine and prepares step k + 1; at the last step it only
  // records. Returns !done(). Must not be called once done().
  bool advance(const Vec& u_r);
  // The robot's cost J_r (eq. 6) over the step advance() integrated last: its exact integral
  // over [t_k, t_k + dt), the amount the summary's J_r sums (0 if no step was integrated).
  double last_robot_cost() const { return last_J_r_; }
  // The run's outcome so far: ok, reason, t_end, and the metrics (settling time, overshoot
  // and final state from the samples recorded).
  LoopResult result() const;

 private:
  void prepare();
  void move_references(double t);

  const SimSetup& sc_;
  const Game& game_;
  RobotPolicy& robot_;
  Human& human_;
  Engine& engine_;
  const LoopOutputs& out_;
  long steps_, stride_;
  StepCostIntegrator costs_;
  std::vector<long> frames_;
  size_t next_frame_ = 0;
  std::vector<RefChange> changes_;
  size_t next_change_ = 0;
  bool moving_ = false;
  Mat S_h_;                   // feedforward split (moving references)
  Vec u_r_ff_;                // the robot's feedforward this step
  PositionRecord positions_;  // bounded memory: spilled to a temporary file on long runs
  LoopResult result_;
  Sample s_;
  Vec u_h_prev_;
  long k_ = 0;
  bool done_ = false;
  double last_J_r_ = 0;
};

// Steps `engine` from its current state for sc.sim.duration; the robot acts through `robot`
// (a Stepper advanced with the controller's own effort).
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
