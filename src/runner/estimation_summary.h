// summary.json's `estimation` block (interface.md "What the robot knows about the human"): the
// robot's estimate against the synthetic human's truth, from the run's output samples.
#pragma once
#include <nlohmann/json.hpp>

#include "controllers/estimated_policy.h"
#include "sim/sample.h"

namespace phrisim {

class EstimationTracker {
 public:
  explicit EstimationTracker(const Vec& ref_r) : ref_r_(ref_r) {}
  // One output sample: its ref_h (the truth in force) against refh_est.
  void add(const Sample& s);
  // {ref_h_error: refh_est - ref_h at the last sample (2n), gain_rel_error: ||K_est - K_h||_F /
  // ||K_h||_F with K_h the human's law at the end, t_converged: the first sample time after
  // which |position error| stays within 5 % of |ref_h - ref_r| (positions; null if it does
  // not end so), updates, failed_updates, identifiable: the estimate was identifiable at some
  // update, estimator: its kind}.
  nlohmann::ordered_json json(const EstimatedPolicy& p, const Mat& K_true) const;

 private:
  Vec ref_r_, last_error_;
  Mat last_K_;
  double t_converged_ = 0;
  bool converged_now_ = false, any_ = false;
};

// summary.json's `human_estimation` block (human.belief.source: estimated): {gain_rel_error:
// ||K_r,est - K_r||_F / ||K_r||_F with K_r the gain the robot plays at the end, K_r_est and
// K_h (the human's own law's gain at the end; rows), identifiable, updates, failed_updates (the
// human's best responses), estimator}.
nlohmann::ordered_json human_estimation_json(const HumanEstimate& e, const Mat& K_r, const Mat& K_h,
                                             long updates, long failed_updates, EstimatorKind kind);

}  // namespace phrisim
