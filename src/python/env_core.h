// The robot's side of a run one step at a time, its effort chosen from outside: what
// phrisim.Env steps. Free of pybind11, so that a C++ loop can call the very same step (the
// benchmark's baseline); the binding only converts to and from Python objects.
#pragma once
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "runner/runner.h"

namespace phrisim {

class EnvCore {
 public:
  // `sc` is one scenario point; `ur5` the shared UR5 scene (loaded on first use when null and
  // the engine is mujoco).
  EnvCore(Scenario sc, std::shared_ptr<const MujocoScene> ur5);
  EnvCore(const EnvCore&) = delete;
  EnvCore& operator=(const EnvCore&) = delete;

  int dof() const { return sc_.dof(); }
  const Scenario& scenario() const { return sc_; }

  // Starts an episode at step 0. With `seed`: human.noise.seed = seed and
  // sim.sensor.seed = seed + 1. Without: the seeds of the last seeding (at first the
  // scenario's own) plus the number of episodes started since, so the first reset() is the
  // scenario's run. Throws RunError when the gains or the human's game cannot be solved.
  void reset(std::optional<uint64_t> seed);

  struct StepResult {
    double reward = 0;        // minus the robot's cost J_r over the step
    bool terminated = false;  // the run failed (divergence, a limit, a non-finite effort)
    bool truncated = false;   // t reached sim.duration
  };
  // Applies the robot's effort `u_r` (dof() values) over [t_k, t_k + dt) and moves to step
  // k + 1. At t = duration the episode ends (its last sample recorded with the controller's
  // own effort, as in a run). Throws std::logic_error when no episode is running.
  StepResult step(const Vec& u_r);

  bool running() const { return stepper_ && !stepper_->done(); }
  // The current step's sample: the state and measured force the robot sees, the human's
  // effort and the robot controller's own effort (u_r).
  const Sample& sample() const { return stepper_->current(); }
  // Why the episode stopped early ("" while running or when it reached the end).
  std::string reason() const;

 private:
  Scenario sc_;
  RunOptions opt_;
  uint64_t noise_seed_, sensor_seed_, episodes_since_seed_ = 0;
  LoopOutputs out_;  // none: Env records nothing
  std::unique_ptr<Simulation> sim_;
  std::unique_ptr<Stepper> stepper_;
};

}  // namespace phrisim
