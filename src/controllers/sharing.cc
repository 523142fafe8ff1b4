#include "controllers/sharing.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/numfmt.h"
#include "controllers/care.h"
#include "controllers/human_estimator.h"

namespace phrisim {

namespace {

class SharingPolicy : public RobotPolicy {
 public:
  SharingPolicy(const ControllerSpec& c, const Game& g, double dt) : spec_(c.sharing) {
    const int ns = g.n_state(), n = g.dof();
    const SharingSpec& s = spec_;
    throw_problems_of("sharing rule", check(c, dt));  // a Nash game, update_period on the grid
    auto bad = [](const std::string& what) { throw InputError("sharing rule: " + what); };
    if (s.C.rows() != ns || s.C.cols() != ns)
      bad("C must be " + std::to_string(ns) + " x " + std::to_string(ns));
    for (const auto& [t, d] : s.C_schedule)
      if (d.rows() != ns || d.cols() != ns || !std::isfinite(t))
        bad("C_schedule entries need a " + std::to_string(ns) + " x " + std::to_string(ns) + " C");
    period_ = std::lround(s.update_period / dt);
    A_ = g.A;
    B_ = g.Br;
    Rh_ = g.w.Rh;
    Rr_ = g.w.Rr;
    Qh_ = c.alpha * g.w.Qhh;  // the human's own NCGT weight (no cross weights under sharing)
    gains_ = solve_controller(g, ControllerType::ncgt, c.alpha);
    if (!gains_.ok())
      throw RunError("sharing rule: the ncgt game at t = 0 cannot be solved: " + gains_.message);
    EstimatorSpec es;
    es.kind = EstimatorKind::observer;
    es.gamma_matrix = s.gamma;
    es.observer_gain = s.observer_gain;
    es.forgetting = 1.0;
    es.update = ObserverUpdate::gradient;  // Li's own update
    EstimatorSetup setup;
    setup.A = A_;
    setup.B = B_;
    setup.R_h = Rh_;
    setup.dt = dt;
    setup.prior_K = Mat::Zero(n, ns);  // Li: Ph_est(0) = 0
    setup.prior_s = Vec::Zero(ns);
    est_ = make_human_estimator(es, setup);
    resolve(0.0);
    changed_ = true;
  }

  void update(long k, double t, const Vec& z, const Vec& u_h_prev) override {
    changed_ = false;
    // The last step's sample: its state, the human's applied effort, the robot's effort
    // -K_r (z - s_r) with that step's gain and set-point.
    if (k > 0)
      est_->add(t_prev_, z_prev_, u_h_prev, -Kr_prev_ * (z_prev_ - zref_prev_), zref_prev_);
    if (k > 0 && k % period_ == 0) {
      resolve(t);
      changed_ = true;
    }
    t_prev_ = t;
    z_prev_ = z;
    Kr_prev_ = gains_.K_r;
    zref_prev_ = gains_.s_r;  // set_references (moving references) updates it for this step
  }
  Vec effort(const Vec& z) const override { return gains_.u_r(z); }
  const ControllerGains& gains() const override { return gains_; }
  bool gains_changed() const override { return changed_; }
  void set_references(const Vec& ref_h, const Vec& ref_r) override {
    gains_.set_references(ref_h, ref_r);
    zref_prev_ = gains_.s_r;  // the error the observer sees is taken against the reference now
  }
  double alpha() const override { return gains_.alpha; }
  ControllerType active() const override { return ControllerType::ncgt; }
  bool fixed() const override { return false; }
  std::vector<std::string> extra_columns() const override {
    std::vector<std::string> c;
    for (const char* p : {"kr_", "kh_", "kh_est_"})
      for (Eigen::Index i = 0; i < gains_.K_r.rows(); ++i)
        for (Eigen::Index j = 0; j < gains_.K_r.cols(); ++j)
          c.push_back(p + std::to_string(i + 1) + "_" + std::to_string(j + 1));
    c.push_back("sharing_projected");
    c.push_back("sharing_failures");
    return c;
  }
  void extra_values(std::vector<double>& out) const override {
    for (const Mat* m : {&gains_.K_r, &gains_.K_h, &Lh_est_})
      for (Eigen::Index i = 0; i < m->rows(); ++i)
        for (Eigen::Index j = 0; j < m->cols(); ++j) out.push_back((*m)(i, j));
    out.push_back(static_cast<double>(projected_));
    out.push_back(static_cast<double>(failures_));
  }

 private:
  Mat C_at(double t) const {
    Mat C = spec_.C;
    for (const auto& [ti, d] : spec_.C_schedule)
      if (t >= ti - 1e-12) C = d;
    return C;
  }
  // The sharing rule's solve at time t: the estimate now, Q_r = C(t) - Qh_est, the robot's
  // best response; the human's best response under `human: best_response`. A solve that fails
  // keeps the previous gains and is counted (column sharing_failures).
  void resolve(double t) {
    const HumanEstimate& e = est_->estimate();
    const Mat Ph = e.Ph.size() ? e.Ph : Mat::Zero(A_.rows(), A_.cols());
    Lh_est_ = Rh_.llt().solve(B_.transpose() * Ph);
    const Mat Kr_now = first_ ? Mat::Zero(B_.cols(), A_.rows()) : gains_.K_r;
    const Mat Qh_est = implied_human_cost(A_, B_, Ph, Kr_now, Rh_);
    // Li's reference code keeps the diagonal of Qh_est (qh_est: diagonal, the default).
    const Mat Qh_used = spec_.qh_est == "full" ? Qh_est : Mat(Qh_est.diagonal().asDiagonal());
    Mat Qr = C_at(t) - Qh_used;
    Qr = 0.5 * (Qr + Qr.transpose());
    // phrisim's CARE needs Q_r >= 0 (Li's code hands an indefinite one to scipy): an
    // indefinite C - Qh_est is projected onto the PSD cone (negative eigenvalues set to 0) and
    // the solve counted in column sharing_projected.
    Eigen::SelfAdjointEigenSolver<Mat> eig(Qr);
    if (eig.eigenvalues().minCoeff() < 0) {
      Qr = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() *
           eig.eigenvectors().transpose();
      Qr = 0.5 * (Qr + Qr.transpose());
      ++projected_;
    }
    const CareResult r = solve_care(A_ - B_ * Lh_est_, B_, Qr, Rr_);
    if (!r.ok() || !r.K.allFinite()) {
      ++failures_;
      first_ = false;
      return;
    }
    gains_.K_r = r.K;
    gains_.P_r = r.P;
    if (spec_.human == "best_response") {
      const CareResult h = solve_care(A_ - B_ * gains_.K_r, B_, Qh_, Rh_);
      if (h.ok() && h.K.allFinite()) {
        gains_.K_h = h.K;
        gains_.P_h = h.P;
      } else {
        ++failures_;
      }
    }
    gains_.A_cl = A_ - B_ * (gains_.K_h + gains_.K_r);
    first_ = false;
  }

  SharingSpec spec_;
  long period_ = 1;
  Mat A_, B_, Rh_, Rr_, Qh_;
  ControllerGains gains_;
  std::unique_ptr<HumanEstimator> est_;
  Mat Lh_est_;
  bool changed_ = false, first_ = true;
  long failures_ = 0, projected_ = 0;
  double t_prev_ = 0;
  Vec z_prev_, zref_prev_;
  Mat Kr_prev_;
};

}  // namespace

std::unique_ptr<RobotPolicy> make_sharing_policy(const ControllerSpec& c, const Game& g,
                                                 double dt) {
  return std::make_unique<SharingPolicy>(c, g, dt);
}

}  // namespace phrisim
