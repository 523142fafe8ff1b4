// The robot that does not know the human (controller.human_model.source: estimated;
// interface.md "What the robot knows about the human"): each step it feeds a HumanEstimator
// with what a robot sees (the state, the measured force f_meas, its own effort) and every
// update_period re-solves its game from the estimate (when it moved by more than min_change):
//   NCGT, LQR  best response to the estimated law: K_r from the CARE on
//              (A - B_h K_h, B_r, Q_r + K_h' R_rh K_h, R_r), s_r = ref_r;
//   CGT        the human's weights by the inverse step of IOC on the estimated gain (R_h is
//              taken to be the prior's, R_r: from K_h alone CGT cannot tell R_h from Qhh, so the
//              robot's gain of the same joint solution is K_r = a/(1-a) R_r^-1 R_h K_h), the
//              human's target from the estimated shared reference s_h,
//              ref_h = Q_h^+ (Q_gt s_h - Q_r ref_r), then the cooperative solve with both.
// Until the estimate is identifiable the robot plays its prior. A re-solve that fails (no
// stabilising solution, no admissible weights) keeps the last good gains and is counted.
// gains() is the complete-information game: the one the synthetic human plays (it knows
// itself); the robot's own effort follows its belief.
#pragma once
#include <functional>
#include <memory>
#include <string>

#include "controllers/controller_spec.h"
#include "controllers/human_estimator.h"
#include "controllers/robot_policy.h"

namespace phrisim {

// CGT's inverse step: the human's Qhh and Rh for which `game` (the plant, the robot's
// weights) with alpha yields K_h, given the robot's gain K_r of the same solution. Throws
// (any std::exception) with the reason when there are none. Injected by the runner: the IOC
// lives in human_models/, above this room.
using HumanWeightsFit = std::function<void(const Game& game, double alpha, const Mat& K_h,
                                           const Mat& K_r, Mat& Qhh, Mat& Rh)>;

struct EstimationStats {
  long updates = 0;          // re-solves from the estimate that succeeded
  long failed_updates = 0;   // re-solves that failed (the last good gains kept)
  bool identified = false;   // the estimate was identifiable at some update
  std::string last_failure;  // why the last failed re-solve failed
};

class EstimatedPolicy : public RobotPolicy {
 public:
  // `truth`: the scenario's game (the human's true weights and target: for gains() only);
  // the robot's belief starts from spec's prior (ref_h, gain) with Qhh := Qrr, Rh := Rr for
  // CGT (the inverse step when a prior gain is given). Throws RunError when neither the
  // complete-information game nor the prior's can be solved, InputError for a bad spec.
  EstimatedPolicy(const Game& truth, ControllerType type, double alpha, const HumanModelSpec& spec,
                  double dt, HumanWeightsFit fit);
  void update(long k, double t, const Vec& z, const Vec& u_h_prev) override;
  Vec effort(const Vec& z) const override { return robot_.u_r(z); }
  const ControllerGains& gains() const override { return truth_; }
  bool gains_changed() const override { return false; }
  void set_references(const Vec& ref_h, const Vec& ref_r) override;
  double alpha() const override { return alpha_; }
  ControllerType active() const override { return type_; }
  bool fixed() const override { return false; }
  void sense(const Vec& f_meas) override { f_meas_ = f_meas; }
  const RobotBelief* belief() const override { return &belief_; }
  const EstimatedPolicy* estimation() const override { return this; }

  const HumanEstimate& estimate() const { return estimator_->estimate(); }
  EstimatorKind estimate_kind() const { return estimator_->kind(); }
  const ControllerGains& robot_gains() const { return robot_; }  // the robot's belief game
  const EstimationStats& stats() const { return stats_; }

 private:
  bool resolve(const Mat& K_h, const Vec& s_h);  // true when the gains were replaced

  ControllerType type_;
  double alpha_, min_change_;
  bool spec_tracking_ = false;  // estimator.law: tracking (samples on the robot's reference)
  long period_steps_;
  Mat solved_K_;  // the estimate of the last successful re-solve
  Vec solved_s_;
  Mat prior_Rh_;      // CGT: the R_h the robot assumes (R_r)
  Game belief_game_;  // the robot's belief: its own weights, the estimated human's
  ControllerGains truth_, robot_;
  RobotBelief belief_;
  std::unique_ptr<HumanEstimator> estimator_;
  HumanWeightsFit fit_;
  EstimationStats stats_;
  Vec z_prev_, u_r_prev_, zref_prev_, f_meas_;
  double t_prev_ = 0;
  bool have_prev_ = false;
};

}  // namespace phrisim
