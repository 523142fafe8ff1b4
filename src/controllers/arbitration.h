// Online role arbitration (interface.md "Role arbitration keys"): alpha from a schedule or from
// the force law, gains that follow it through precomputed gain tables (no Riccati solve in the
// loop), and bumpless switching between the human-leading and the robot-leading game.
// Eigen only: the policies see states and efforts, never an engine.
#pragma once
#include <memory>
#include <utility>
#include <vector>

#include "controllers/controller_spec.h"
#include "controllers/gain_table.h"
#include "controllers/robot_policy.h"

namespace phrisim {

// The value of alpha each step: a constant, a schedule or the force law.
class AlphaSource {
 public:
  static AlphaSource constant(double alpha);
  // Piecewise linear through [[t, alpha], ...], held constant before the first and after the
  // last point: a non-empty schedule check(ControllerSpec) accepts (alpha_source checks it).
  static AlphaSource schedule(std::vector<std::pair<double, double>> points);
  // d alpha/dt = gain * (e . u_h_prev), e the unit vector from ref_r's to ref_h's position part
  // (1 DOF: sign(ref_h - ref_r); zero when they coincide), limited to +-rate_limit, forward
  // Euler with step dt, clamped to [alpha_min, alpha_max], starting from alpha0 clamped.
  // `later_ref_h`: the human's targets to come (task.ref_h_schedule), for whether the law can
  // ever move alpha (it cannot while ref_h and ref_r coincide in position).
  static AlphaSource force_law(const ArbitrationSpec& law, double alpha0, const Game& g, double dt,
                               const std::vector<Vec>& later_ref_h = {});
  // The references moved: the force law's direction e follows from the next update() on, so
  // step k's update (forward Euler over [t_{k-1}, t_k]) uses the e of step k - 1, like u_h.
  void set_references(const Vec& ref_h, const Vec& ref_r);

  // The alpha of step k's efforts (t_k = k dt), given the human's applied effort of step k - 1
  // (zero at k = 0). k = 0 restarts from the initial value. A non-finite effort leaves alpha
  // unchanged (the loop stops on it anyway).
  double update(long k, double t, const Vec& u_h_prev);
  double value() const { return alpha_; }
  double initial() const { return alpha0_; }
  // Every value update() can return lies in [lo(), hi()].
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  bool is_constant() const { return kind_ == Kind::constant || lo_ == hi_; }
  // Values alpha is held at for whole intervals (the schedule's points, the law's start and
  // bounds): the gain tables solve these exactly.
  std::vector<double> held_values() const;

 private:
  enum class Kind { constant, schedule, force };
  Kind kind_ = Kind::constant;
  double alpha0_ = 0.5, alpha_ = 0.5, lo_ = 0.5, hi_ = 0.5;
  std::vector<std::pair<double, double>> points_;
  // force law
  double gain_ = 0, rate_limit_ = 0, dt_ = 0;
  Vec direction_;
};

// One controller type whose gains follow a time-varying alpha.
class ArbitratedPolicy : public RobotPolicy {
 public:
  ArbitratedPolicy(const Game& g, ControllerType type, AlphaSource alpha,
                   const GainTableOptions& opt = {});
  void update(long k, double t, const Vec& z, const Vec& u_h_prev) override;
  Vec effort(const Vec& z) const override;
  // At alphas the table holds exactly (the start, held values) the direct solve, complete;
  // elsewhere interpolated K_h, K_r, s_h, s_r (z_ref for CGT) with P_h, P_r, A_cl and
  // eig_closed_loop left empty and residual 0.
  const ControllerGains& gains() const override { return gains_; }
  bool gains_changed() const override { return changed_; }
  void set_references(const Vec& ref_h, const Vec& ref_r) override;
  double alpha() const override { return gains_.alpha; }
  ControllerType active() const override { return table_.type(); }
  bool fixed() const override { return false; }
  const GainTable& table() const { return table_; }

 private:
  AlphaSource source_;
  GainTable table_;
  InterpolatedGains scratch_;
  ControllerGains gains_;
  bool changed_ = false;
};

// controller.type: switching. The human-leading game while alpha is high, the robot-leading
// one while it is low, with hysteresis; the robot's effort blends linearly from the old
// controller's to the new one's over `blend` seconds; gains() is the active controller's.
class SwitchingPolicy : public RobotPolicy {
 public:
  SwitchingPolicy(const Game& g, const SwitchingSpec& spec, AlphaSource alpha,
                  const GainTableOptions& opt = {});
  void update(long k, double t, const Vec& z, const Vec& u_h_prev) override;
  // (1 - w) u_active + w u_previous, w the previous controller's blend weight (0 once blended).
  Vec effort(const Vec& z) const override;
  const ControllerGains& gains() const override { return gains_; }
  bool gains_changed() const override { return changed_; }
  // Both games' set-points follow, the blended-out controller's too.
  void set_references(const Vec& ref_h, const Vec& ref_r) override;
  double alpha() const override { return gains_.alpha; }
  ControllerType active() const override { return active_type(); }
  std::vector<SwitchEvent> switches() const override { return switches_; }
  bool fixed() const override { return false; }
  // The weight of the previous controller in the robot's effort now.
  double blend_weight() const { return weight_now_; }

 private:
  ControllerType active_type() const {
    return human_leads_ ? spec_.human_leads : spec_.robot_leads;
  }
  const GainTable& table_of(bool human) const { return human ? human_table_ : robot_table_; }
  void blended_out_robot(double alpha);  // K_prev_, s_prev_ of the outgoing controller

  SwitchingSpec spec_;
  AlphaSource source_;
  GainTable human_table_, robot_table_;
  bool human_leads_ = true;
  bool human_leads_at_start_ = true;
  double switch_t_ = 0, weight_at_switch_ = 0, weight_now_ = 0;
  InterpolatedGains scratch_;
  ControllerGains gains_;
  Mat K_prev_;  // the previous controller's robot gain and set-point while blending
  Vec s_prev_;
  std::vector<SwitchEvent> switches_;
  bool changed_ = false;
};

// The alpha source a controller block describes (dt: sim.dt, for the force law;
// later_ref_h: the targets of task.ref_h_schedule). Throws InputError for an unknown law.
AlphaSource alpha_source(const ControllerSpec& c, const Game& g, double dt,
                         const std::vector<Vec>& later_ref_h = {});

// FixedPolicy when alpha never changes (a number, a constant schedule, a law that cannot move)
// -- for switching, the controller the threshold picks at t = 0 -- else ArbitratedPolicy or
// SwitchingPolicy. Throws RunError when a controller (or a gain-table node) cannot be solved.
// dt: sim.dt (the force law's step); later_ref_h: the targets of task.ref_h_schedule. The
// whole-scenario form is runner/from_scenario.h's make_robot_policy(sc, g).
std::unique_ptr<RobotPolicy> make_robot_policy(const ControllerSpec& c, const Game& g, double dt,
                                               const std::vector<Vec>& later_ref_h = {},
                                               const GainTableOptions& opt = {});

}  // namespace phrisim
