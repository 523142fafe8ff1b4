#include "runner/estimation_summary.h"

#include <algorithm>

namespace phrisim {

void EstimationTracker::add(const Sample& s) {
  if (s.refh_est.size() != s.ref_h.size() || s.ref_h.size() != ref_r_.size()) return;
  const Eigen::Index n = s.ref_h.size() / 2;
  last_error_ = s.refh_est - s.ref_h;
  last_K_ = s.kh_est;
  const double err = last_error_.head(n).norm();
  const double band = std::max(0.05 * (s.ref_h - ref_r_).head(n).norm(), 1e-9);
  const bool inside = err <= band;
  if (inside && !converged_now_) t_converged_ = s.t;
  converged_now_ = inside;
  any_ = true;
}

nlohmann::ordered_json EstimationTracker::json(const EstimatedPolicy& p, const Mat& K_true) const {
  nlohmann::ordered_json e;
  nlohmann::ordered_json err = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < last_error_.size(); ++i) err.push_back(last_error_(i));
  e["ref_h_error"] = err;
  if (last_K_.rows() == K_true.rows() && last_K_.cols() == K_true.cols() && K_true.norm() > 0)
    e["gain_rel_error"] = (last_K_ - K_true).norm() / K_true.norm();
  else
    e["gain_rel_error"] = nullptr;
  if (any_ && converged_now_)
    e["t_converged"] = t_converged_;
  else
    e["t_converged"] = nullptr;
  e["updates"] = p.stats().updates;
  e["failed_updates"] = p.stats().failed_updates;
  e["identifiable"] = p.stats().identified;
  if (p.estimate_kind() == EstimatorKind::rls) e["jumps"] = p.estimate().jumps;
  e["estimator"] = to_string(p.estimate_kind());
  return e;
}

namespace {
nlohmann::ordered_json rows_json(const Mat& K) {
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < K.rows(); ++i) {
    nlohmann::ordered_json r = nlohmann::ordered_json::array();
    for (Eigen::Index c = 0; c < K.cols(); ++c) r.push_back(K(i, c));
    rows.push_back(r);
  }
  return rows;
}
}  // namespace

nlohmann::ordered_json human_estimation_json(const HumanEstimate& e, const Mat& K_r, const Mat& K_h,
                                             long updates, long failed_updates,
                                             EstimatorKind kind) {
  nlohmann::ordered_json j;
  if (e.K_h.rows() == K_r.rows() && e.K_h.cols() == K_r.cols() && K_r.norm() > 0)
    j["gain_rel_error"] = (e.K_h - K_r).norm() / K_r.norm();
  else
    j["gain_rel_error"] = nullptr;
  j["K_r_est"] = rows_json(e.K_h);
  j["K_h"] = rows_json(K_h);
  j["identifiable"] = e.identifiable;
  j["updates"] = updates;
  j["failed_updates"] = failed_updates;
  j["estimator"] = to_string(kind);
  return j;
}

}  // namespace phrisim
