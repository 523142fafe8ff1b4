// The synthetic human: its law (the game it believes it plays) and its imperfections, applied
// in the order of interface.md: perceive (delay) -> law -> + noise -> lag -> rate limit ->
// saturation. Eigen only: it gets a state and returns an effort, it never sees an engine.
#pragma once
#include <memory>

#include "controllers/controllers.h"
#include "scenario/scenario.h"

namespace phrisim {

class Human {
 public:
  // `game` holds the human's true weights and references; `robot` the robot's controller gains
  // (the ideal human plays its half of that game unless `spec.belief` says otherwise).
  // Throws RunError when the human's own game cannot be solved.
  Human(const HumanSpec& spec, const Game& game, const ControllerGains& robot, double dt);
  ~Human();
  Human(Human&&) noexcept;
  Human& operator=(Human&&) noexcept;

  // The effort applied over [t_k, t_k + dt), given the true state at t_k. Call once per step,
  // in order (the model has memory: delay line, lag, rate limiter, noise).
  Vec effort(const Vec& z_true);
  // The ideal effort for the robot's game on the true state: -K_h,i (z - s_i).
  Vec nominal(const Vec& z_true) const;
  // The robot moved to another game (arbitration, switching): the nominal follows it, and so
  // does the law of a human without a fixed belief.
  void set_robot_gains(const ControllerGains& robot);
  // True when the human is exactly the ideal player (no noise, delay, lag, limits, belief
  // mismatch or fitted gains): the closed loop is then LTI and may be solved in closed form.
  bool is_ideal() const;
  // The gain and set-point of the human's own law: u_law = -K (z - s).
  const Mat& law_gain() const;
  const Vec& law_setpoint() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phrisim
