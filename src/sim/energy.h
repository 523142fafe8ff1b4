// Energy at the interaction port (metrics.energy; docs/safety.md). Eigen only.
//
// Power: P_h = u_h . v (the human's effort times the handle velocity, summed over the task
// axes), P_r = u_r . v. Over [0, T]: E_h, E_r, the energy the plant's damping dissipated
// E_dissipated = int v' D v, and the stored energy's changes dE_kinetic = [v' M v / 2],
// dE_potential = [dx' K dx / 2] (M with human.arm_mass). For M a + D v + K dx = u_h + u_r,
// E_h + E_r = dE_kinetic + dE_potential + E_dissipated; balance_error is the relative residual
// (E_h + E_r - dE_kinetic - dE_potential - E_dissipated) / (|E_h| + |E_r| + |dE_kinetic| +
// |dE_potential| + |E_dissipated|).
//
// Stepped: over each step the efforts are held, so the work of each is exact, u . (x_{k+1} -
// x_k), and the dissipation is the exact integral of the quadratic form along the impedance
// model from z_k (Van Loan). On the linear engine the balance closes to rounding; on the UR5
// the state is the task coordinates and the human's effort the measured force (f_meas, what
// drives the admittance), and the residual shows how far the arm is from the model.
// Closed form: one Van Loan integral per affine segment of the LTI loop (exact).
//
// The passivity observer (Hannaford and Ryu 2002) at the human port: E_obs_k = sum_{j<k} dt
// f_j . v_j with f the force the robot side is driven by (linear: u_h; UR5: f_meas). E_obs < 0
// means the robot side has returned more energy to the human than it received.
#pragma once
#include <cmath>
#include <optional>
#include <vector>

#include "controllers/game.h"
#include "sim/metrics.h"
#include "sim/sample.h"

namespace phrisim {

struct EnergyTotals {
  double E_h = 0, E_r = 0, E_dissipated = 0, dE_kinetic = 0, dE_potential = 0;
  double balance_error() const;
};

// dE_kinetic and dE_potential between two states.
void stored_energy_change(const Plant& plant, const Vec& z0, const Vec& z1, EnergyTotals& e);

// What the loop calls per step (LoopOutputs::monitor): row() before a row is recorded (fills
// s.safety), step() once the step's efforts are final, before the engine advances.
class StepMonitor {
 public:
  virtual ~StepMonitor() = default;
  virtual void row(Sample& s) = 0;
  virtual void step(const Sample& s) = 0;
};

// The run's energy bookkeeping and the passivity observer; optionally the energy tank whose
// level it reports (E_tank column).
class EnergyMonitor : public StepMonitor {
 public:
  // `plant` is the plant the engine steps (with arm mass); `h` the time between step() calls;
  // `measured_force`: the human's effort is taken as s.f_meas (UR5) instead of s.u_h.
  EnergyMonitor(const Plant& plant, double h, bool measured_force);
  // A tank to report: its level is read from `*tank_level` at each row.
  void report_tank(const double* tank_level) { tank_ = tank_level; }

  void row(Sample& s) override;
  void step(const Sample& s) override;

  // The totals over what was stepped, closed at the state z_end (the engine's final state).
  EnergyTotals totals(const Vec& z_end) const;
  double E_obs_min() const { return E_obs_min_; }
  double E_tank_min() const { return tank_min_; }
  bool has_tank() const { return tank_ != nullptr; }

 private:
  Plant plant_;
  double h_;
  bool measured_;
  Mat W_d_;  // the dissipation's per-step form on [z; u]
  Vec w_, Wd_w_;
  EnergyTotals e_;
  Vec z0_, x_prev_, fh_prev_, ur_prev_;
  bool started_ = false;
  double E_obs_ = 0, E_obs_min_ = 0;
  const double* tank_ = nullptr;
  double tank_min_ = INFINITY;
};

// The energy of the closed-form run: segments as in run_closed_form (AffineSegment: from t0
// with state z0, efforts u_h = -K_h (z - s_h), u_r = -K_r (z - s_r)), each until the next
// segment's t0 or t_end.
EnergyTotals closed_form_energy(const Game& g, const Plant& plant,
                                const std::vector<AffineSegment>& segs, double t_end,
                                const Vec& z_end);

}  // namespace phrisim
