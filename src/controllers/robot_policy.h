// The robot's controller as the loop runs it: fixed gains, or gains that follow a time-varying
// alpha / switch between games (role arbitration). Eigen only: it sees states and efforts.
#pragma once
#include <string>
#include <vector>

#include "controllers/controllers.h"

namespace phrisim {

class EstimatedPolicy;

struct SwitchEvent {
  double t;  // first sample under the new controller
  ControllerType from, to;
};

// What a robot that estimates the human believes now (controller.human_model: estimated): the
// human's target and gain it estimates and its own gain in force.
struct RobotBelief {
  Vec ref_h;  // 2n
  Mat K_h;    // n x 2n
  Mat K_r;    // n x 2n
};

class RobotPolicy {
 public:
  virtual ~RobotPolicy() = default;
  // Called once per step k at t_k = k dt, before the efforts, with the state the robot measures
  // and the human's applied effort of the previous step (zero at k = 0).
  virtual void update(long k, double t, const Vec& z, const Vec& u_h_prev) = 0;
  // The robot's effort over [t_k, t_k + dt).
  virtual Vec effort(const Vec& z) const = 0;
  // The gains of the game in force now (the ideal human and the nominal effort follow them).
  virtual const ControllerGains& gains() const = 0;
  // True when gains() changed in the last update() (the human is then told).
  virtual bool gains_changed() const = 0;
  // The references moved (task.ref_h_schedule; called after update() at the step it takes
  // effect): the set-points in gains() and effort() follow at once, without a Riccati solve
  // (the gains do not depend on the references); a force law pushes along the new direction
  // from the next update() on.
  virtual void set_references(const Vec& ref_h, const Vec& ref_r) = 0;
  virtual double alpha() const = 0;
  virtual ControllerType active() const = 0;  // the controller acting now
  virtual std::vector<SwitchEvent> switches() const { return {}; }
  // True when the gains never change (the set-points may follow set_references): the closed
  // loop is then piecewise affine LTI and may be solved in closed form.
  virtual bool fixed() const = 0;
  // Columns the policy adds to trajectory.csv (after the engine's) and their values now, in
  // that order (e.g. the sharing rule's current gain kr_<i>_<j>); none by default.
  virtual std::vector<std::string> extra_columns() const { return {}; }
  virtual void extra_values(std::vector<double>& /*out*/) const {}
  // The human force the robot's sensor measured over the previous step (Engine::f_meas()),
  // called each step just before update(). Policies that do not estimate ignore it.
  virtual void sense(const Vec& /*f_meas*/) {}
  // The robot's current belief about the human, when it estimates one (else nullptr).
  virtual const RobotBelief* belief() const { return nullptr; }
  // The policy that estimates the human (controller.human_model: estimated), for the summary's
  // `estimation` block; nullptr otherwise. Wrappers forward it, like belief().
  virtual const EstimatedPolicy* estimation() const { return nullptr; }
};

// Constant gains: u_r = -K_r (z - s_r).
class FixedPolicy : public RobotPolicy {
 public:
  explicit FixedPolicy(ControllerGains g) : g_(std::move(g)) {}
  void update(long, double, const Vec&, const Vec&) override {}
  Vec effort(const Vec& z) const override { return g_.u_r(z); }
  const ControllerGains& gains() const override { return g_; }
  bool gains_changed() const override { return false; }
  void set_references(const Vec& ref_h, const Vec& ref_r) override {
    g_.set_references(ref_h, ref_r);
  }
  double alpha() const override { return g_.alpha; }
  ControllerType active() const override { return g_.type; }
  bool fixed() const override { return true; }

 private:
  ControllerGains g_;
};

}  // namespace phrisim
