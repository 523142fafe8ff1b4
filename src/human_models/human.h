// The synthetic human: its law (the game it believes it plays) and its imperfections, applied
// in the order of interface.md: perceive (delay) -> law -> + noise -> lag -> rate limit ->
// saturation. Eigen only: it gets a state and returns an effort, it never sees an engine.
#pragma once
#include <memory>
#include <optional>

#include "controllers/controllers.h"
#include "human_models/human_spec.h"

namespace phrisim {

class Human {
 public:
  // `game` holds the human's true weights and references; `robot` the robot's controller gains
  // (the ideal human plays its half of that game unless `spec.belief` says otherwise).
  // Throws RunError when the human's own game cannot be solved, InputError for a bad spec or
  // fitted weights of the wrong size. model: ioc needs `fitted` (the weights of spec.fit, read
  // by the caller: runner/from_scenario.h) and plays the belief game with the fitted Qhh, Rh in
  // place of the scenario's.
  Human(const HumanSpec& spec, const Game& game, const ControllerGains& robot, double dt,
        const std::optional<FittedWeights>& fitted = std::nullopt);
  ~Human();
  Human(Human&&) noexcept;
  Human& operator=(Human&&) noexcept;

  // The effort applied over [t_k, t_k + dt), given the true state at t_k. Call once per step,
  // in order (the model has memory: delay line, lag, rate limiter, noise). Step k:
  //   perceived z_{max(k-d,0)} (d = delay_steps()) -> u = -K (z_p - s) -> + noise_k
  //   -> lag:  y_k = e^{-dt/tau} y_{k-1} + (1 - e^{-dt/tau}) u,  y_{-1} = 0  (the exact lag
  //      response at t_k + dt to u held over the step: lag -> 0 gives y = u)
  //   -> rate: r_k = r_{k-1} + clamp(y_k - r_{k-1}, +-rate_limit dt), r_{-1} = 0
  //   -> saturation: each component clamped to +-saturation.
  // Noise: white = std * N(0,1) per component and step; OU = exact AR(1)
  // x_k = e^{-dt/tau} x_{k-1} + std sqrt(1 - e^{-2dt/tau}) w_k, x_0 ~ N(0, std^2). One seeded
  // std::mt19937_64 (noise.seed) and our own Box-Muller, draws in component order.
  Vec effort(const Vec& z_true);
  // The ideal effort for the robot's game on the true state: -K_h,i (z - s_i).
  Vec nominal(const Vec& z_true) const;
  // The robot moved to another game (arbitration, switching): the nominal follows it, and so
  // does the law of a human without a fixed belief. When the human's own game must be solved
  // again (fitted weights, or a belief fixing only type or alpha) and it cannot be, throws
  // RunError and keeps the previous law.
  void set_robot_gains(const ControllerGains& robot);
  // The human's target moved to ref_h (task.ref_h_schedule, complete information: the robot
  // knows it too) and `robot` is the robot's gains with their set-points moved accordingly.
  // From the next effort() on, the law aims at the new target: the human knows its own target
  // at once; only the state it perceives is delayed, and lag, rate limiter and noise carry on
  // from their state. The nominal follows `robot`. The gains do not change (no solve, except
  // for the rare law a belief inherited from the robot's game, which is solved again; throws
  // RunError if that fails, keeping the previous law).
  void set_references(const Vec& ref_h, const ControllerGains& robot);
  // Moving references (task.ref_h / ref_r trajectories): `u_ff` (n) is added to the law's
  // effort from the next effort() on, before noise, lag, rate limit and saturation, and to
  // nominal(). Empty or never called: none (the set-point laws, bit for bit).
  void set_feedforward(const Vec& u_ff);
  // The robot's effort applied over the step of the last effort() (what the human feels):
  // with belief.source: estimated it feeds the human's estimate of the robot's law at the next
  // effort(); ignored otherwise.
  void observe_robot(const Vec& u_r);
  // belief.source: estimated: the human's estimate of the robot's law now (nullptr otherwise),
  // and its best responses so far (succeeded, failed: the law kept).
  const HumanEstimate* robot_estimate() const;
  long belief_updates() const;
  long belief_failed_updates() const;
  // True when the human is exactly the ideal player (no noise, delay, lag, limits, belief
  // mismatch or fitted gains): the closed loop is then LTI and may be solved in closed form.
  bool is_ideal() const;
  // The gain and set-point of the human's own law: u_law = -K (z - s).
  const Mat& law_gain() const;
  const Vec& law_setpoint() const;
  // The reaction delay in whole steps: round(delay / dt).
  int delay_steps() const;
  // The lag filter's pole e^{-dt/lag} (0 without a lag), and the gain scale at time t: the
  // effort's law is gain_scale(t) * law_gain() (for the stability analysis).
  double lag_pole() const;
  double gain_scale(double t) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phrisim
