// An energy tank around the robot's effort (controller.energy_tank; Ferraguti et al. 2015,
// Franken et al. 2011, restated in math.md). A RobotPolicy decorator: the wrapped policy's
// effort u passes unchanged while the tank can pay for it; the tank level T follows, per step,
//   T_{k+1} = T_k + sigma_k D_k - P_k,   D_k = max(-u_k . v_k, 0) dt,  P_k = max(u_k . v_k, 0) dt
// (the robot's power at the start of the step times dt), sigma_k = 1 while T_k <= max (no
// overfilling beyond one step's inflow). When P_k would take T below `min`, the effort is
// scaled by (T_k - min) / P_k (0 once the tank is at min), so T >= min at every step. An effort
// that absorbs energy (u . v <= 0) is never limited. A tank that never limits leaves every
// effort bit for bit as the wrapped policy's.
#pragma once
#include <algorithm>
#include <memory>

#include "controllers/controller_spec.h"
#include "controllers/robot_policy.h"

namespace phrisim {

class EnergyTankPolicy : public RobotPolicy {
 public:
  EnergyTankPolicy(std::unique_ptr<RobotPolicy> inner, const EnergyTankSpec& spec, double dt)
      : inner_(std::move(inner)), spec_(spec), dt_(dt), T_(spec.initial) {}

  void update(long k, double t, const Vec& z, const Vec& u_h_prev) override {
    if (pending_) {  // the previous step's flow
      if (power_ <= 0) {
        if (T_ <= spec_.max) T_ += -power_ * dt_;
      } else if (limited_) {
        T_ = spec_.min;
      } else {
        T_ = std::max(T_ - power_ * dt_, spec_.min);
      }
      pending_ = false;
    }
    inner_->update(k, t, z, u_h_prev);
  }
  Vec effort(const Vec& z) const override {
    Vec u = inner_->effort(z);
    const auto n = u.size();
    const double p = u.dot(z.tail(n));
    limited_ = false;
    if (p > 0 && p * dt_ > T_ - spec_.min) {
      const double g = std::max(T_ - spec_.min, 0.0) / (p * dt_);
      u *= g;
      limited_ = true;
      ++limited_steps_;
    }
    power_ = limited_ ? u.dot(z.tail(n)) : p;
    pending_ = true;
    return u;
  }
  const ControllerGains& gains() const override { return inner_->gains(); }
  bool gains_changed() const override { return inner_->gains_changed(); }
  void set_references(const Vec& ref_h, const Vec& ref_r) override {
    inner_->set_references(ref_h, ref_r);
  }
  double alpha() const override { return inner_->alpha(); }
  ControllerType active() const override { return inner_->active(); }
  std::vector<SwitchEvent> switches() const override { return inner_->switches(); }
  bool fixed() const override { return false; }  // stepped: the tank has state
  // The wrapped policy's columns, measurements and belief pass through the tank.
  std::vector<std::string> extra_columns() const override { return inner_->extra_columns(); }
  void extra_values(std::vector<double>& out) const override { inner_->extra_values(out); }
  void sense(const Vec& f_meas) override { inner_->sense(f_meas); }
  const RobotBelief* belief() const override { return inner_->belief(); }
  const EstimatedPolicy* estimation() const override { return inner_->estimation(); }

  const double* level() const { return &T_; }
  long limited_steps() const { return limited_steps_; }

 private:
  std::unique_ptr<RobotPolicy> inner_;
  EnergyTankSpec spec_;
  double dt_;
  double T_;
  mutable double power_ = 0;
  mutable bool pending_ = false, limited_ = false;
  mutable long limited_steps_ = 0;
};

}  // namespace phrisim
