#include "controllers/estimated_policy.h"

#include <cmath>
#include <stdexcept>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {

namespace {

Mat gain_from_list(const std::vector<double>& g, int n) {
  Mat K(n, 2 * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2 * n; ++j) K(i, j) = g[static_cast<size_t>(i * 2 * n + j)];
  return K;
}

Mat pinv_sym(const Mat& S) {
  const Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (S + S.transpose()));
  const Vec& lam = es.eigenvalues();
  const double thr = static_cast<double>(S.rows()) * 1e-15 * lam.cwiseAbs().maxCoeff();
  Vec inv = Vec::Zero(lam.size());
  for (Eigen::Index i = 0; i < lam.size(); ++i)
    if (lam(i) > thr) inv(i) = 1 / lam(i);
  return es.eigenvectors() * inv.asDiagonal() * es.eigenvectors().transpose();
}

}  // namespace

EstimatedPolicy::EstimatedPolicy(const Game& truth, ControllerType type, double alpha,
                                 const HumanModelSpec& spec, double dt, HumanWeightsFit fit)
    : type_(type),
      alpha_(alpha),
      min_change_(spec.min_change),
      spec_tracking_(spec.estimator.tracking),
      fit_(std::move(fit)) {
  const int n = truth.dof(), ns = truth.n_state();
  truth_ = solve_controller(truth, type, alpha);
  if (!truth_.ok())
    throw RunError(std::string(to_string(type)) + " controller (alpha " + fmt_double(alpha) +
                   ") cannot be solved: " + truth_.message);
  if (!(dt > 0)) throw InputError("human model: dt must be positive");
  period_steps_ = std::max(1L, std::lround(spec.update_period / dt));
  if (spec.prior_ref_h.size() != ns)
    throw InputError("human model: prior.ref_h must have " + std::to_string(ns) + " entries");
  // The robot's belief: its own weights, and for the human Qhh := Qrr, Rh := Rr (CGT needs
  // them until the first estimate), the prior target.
  belief_game_ = truth;
  belief_game_.w.Qhh = truth.w.Qrr;
  belief_game_.w.Rh = truth.w.Rr;
  prior_Rh_ = truth.w.Rr;
  belief_game_.ref_h = spec.prior_ref_h;
  Mat K0;
  if (spec.prior_gain.empty()) {
    const CareResult c = solve_care(truth.A, truth.Bh, truth.w.Qrr, truth.w.Rr);
    if (!c.ok())
      throw RunError("human model: the prior gain (the LQR gain of Qrr, Rr): " + c.message);
    K0 = c.K;
  } else {
    throw_problems_of("human model", check(spec, n));
    K0 = gain_from_list(spec.prior_gain, n);
  }
  Vec s0 = spec.prior_ref_h;
  if (type == ControllerType::cgt) {
    robot_ = solve_cgt(belief_game_, alpha);
    if (!robot_.ok())
      throw RunError("the robot's prior CGT game cannot be solved: " + robot_.message);
    s0 = robot_.z_ref;  // the human's law aims at the shared reference
  } else {
    robot_ = truth_;
    robot_.s_h = s0;
    if (!resolve(K0, s0))
      throw RunError("the robot's best response to the prior gain cannot be solved: " +
                     stats_.last_failure);
    stats_ = {};
  }
  belief_.ref_h = spec.prior_ref_h;
  belief_.K_h = K0;
  belief_.K_r = robot_.K_r;

  EstimatorSetup setup;
  setup.A = truth.A;
  setup.B = truth.Bh;
  setup.R_h = belief_game_.w.Rh;
  setup.dt = dt;
  setup.prior_K = K0;
  setup.prior_s = s0;
  // u_h = -K_h z + c, the observer's error centred at the belief; tracking: Li's law on the
  // error from the robot's reference (the human is taken to track the same one).
  setup.setpoint_law = !spec.estimator.tracking;
  try {
    estimator_ = make_human_estimator(spec.estimator, setup);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("human model: estimator: ") + e.what());
  }
}

void EstimatedPolicy::update(long k, double t, const Vec& z, const Vec& u_h_prev) {
  if (have_prev_) {
    const Vec& f = f_meas_.size() == u_h_prev.size() ? f_meas_ : u_h_prev;
    if (spec_tracking_)  // the last step's reference and effort (set after the last update)
      estimator_->add(t_prev_, z_prev_, f, robot_.u_r(z_prev_), robot_.s_r);
    else
      estimator_->add(t_prev_, z_prev_, f, u_r_prev_, zref_prev_);
  }
  if (k > 0 && k % period_steps_ == 0) {
    const HumanEstimate& e = estimator_->estimate();
    if (e.identifiable) {
      stats_.identified = true;
      const bool moved = solved_K_.size() == 0 || min_change_ <= 0 ||
                         (e.K_h - solved_K_).norm() > min_change_ * solved_K_.norm() ||
                         (e.s_h - solved_s_).norm() > min_change_ * (solved_s_.norm() + 1e-3);
      if (moved && resolve(e.K_h, e.s_h)) {
        solved_K_ = e.K_h;
        solved_s_ = e.s_h;
      }
    }
  }
  z_prev_ = z;
  u_r_prev_ = robot_.u_r(z);
  zref_prev_ = robot_.s_h;  // the believed set-point of the human's law
  t_prev_ = t;
  have_prev_ = true;
}

bool EstimatedPolicy::resolve(const Mat& K_h, const Vec& s_h) {
  auto fail = [&](const std::string& why) {
    ++stats_.failed_updates;
    stats_.last_failure = why;
    return false;
  };
  if (!K_h.allFinite() || !s_h.allFinite()) return fail("the estimate is not finite");
  const Game& g = belief_game_;
  const CombinedWeights cw = combine_weights(g.w, alpha_);
  if (type_ != ControllerType::cgt) {
    const Mat Rrh = g.w.Rrh.size() ? g.w.Rrh : Mat::Zero(K_h.rows(), K_h.rows());
    const CareResult c =
        solve_care(g.A - g.Bh * K_h, g.Br, cw.Q_r + K_h.transpose() * Rrh * K_h, g.w.Rr);
    if (!c.ok()) return fail("the robot's best response: " + c.message);
    const Mat Acl = g.A - g.Bh * K_h - g.Br * c.K;
    if (!is_hurwitz(Acl)) return fail("the best response does not stabilise the estimated loop");
    robot_.K_h = K_h;
    robot_.K_r = c.K;
    robot_.P_r = c.P;
    robot_.s_h = s_h;
    robot_.s_r = g.ref_r;
    robot_.A_cl = Acl;
    belief_.ref_h = s_h;
  } else {
    // From K_h alone CGT cannot tell R_h from Qhh: R_h is the belief's (the prior's R_r); the
    // robot's gain of the same joint solution follows, and the inverse step gives Qhh.
    const Mat K_r = (alpha_ / (1 - alpha_)) * g.w.Rr.llt().solve(prior_Rh_ * K_h);
    Mat Qhh, Rh;
    try {
      fit_(g, alpha_, K_h, K_r, Qhh, Rh);
    } catch (const std::exception& e) {
      return fail(std::string("the inverse step: ") + e.what());
    }
    Game b = g;
    b.w.Qhh = Qhh;
    b.w.Rh = prior_Rh_;  // the assumption, not the fit's (an early estimate's would drift)
    const CombinedWeights bw = combine_weights(b.w, alpha_);
    b.ref_h = pinv_sym(bw.Q_h) * (bw.Q_gt * s_h - bw.Q_r * g.ref_r);
    ControllerGains solved = solve_cgt(b, alpha_);
    if (!solved.ok()) return fail("the cooperative solve: " + solved.message);
    robot_ = std::move(solved);
    belief_game_ = std::move(b);
    belief_.ref_h = belief_game_.ref_h;
  }
  belief_.K_h = K_h;
  belief_.K_r = robot_.K_r;
  ++stats_.updates;
  return true;
}

void EstimatedPolicy::set_references(const Vec& ref_h, const Vec& ref_r) {
  truth_.set_references(ref_h, ref_r);  // the human's own target: the robot is not told
  belief_game_.ref_r = ref_r;
  if (type_ == ControllerType::cgt)
    robot_.set_references(belief_game_.ref_h, ref_r);
  else
    robot_.s_r = ref_r;
}

}  // namespace phrisim
