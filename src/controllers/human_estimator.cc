#include "controllers/human_estimator.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace phrisim {

const char* to_string(EstimatorKind k) {
  switch (k) {
    case EstimatorKind::rls:
      return "rls";
    case EstimatorKind::observer:
      return "observer";
    case EstimatorKind::force:
      return "force";
  }
  return "?";
}

const char* to_string(ObserverUpdate u) {
  switch (u) {
    case ObserverUpdate::gradient:
      return "gradient";
    case ObserverUpdate::normalised_gradient:
      return "normalised_gradient";
    case ObserverUpdate::least_squares:
      return "least_squares";
  }
  return "?";
}

Vec law_setpoint(const Mat& K, const Vec& c) {
  const Eigen::Index n = K.rows();
  Vec s = Vec::Zero(K.cols());
  if (n == 1 && std::isfinite(K(0, 0)) && K(0, 0) != 0) {  // what the 1 x 1 QR computes
    s(0) = c(0) / K(0, 0);
    return s;
  }
  const Mat Kx = K.leftCols(n);
  const Eigen::ColPivHouseholderQR<Mat> qr(Kx);
  if (qr.rank() == n)
    s.head(n) = qr.solve(c);
  else
    s.head(n) = Kx.completeOrthogonalDecomposition().solve(c);
  return s;
}

Mat implied_human_cost(const Mat& A, const Mat& B, const Mat& Ph, const Mat& L_r, const Mat& R_h) {
  const Mat Ac = A - B * L_r;
  const Mat Rinv_Bt = R_h.size() == 0 ? Mat(B.transpose()) : Mat(R_h.llt().solve(B.transpose()));
  const Mat Q = -Ac.transpose() * Ph - Ph * Ac + Ph * B * Rinv_Bt * Ph;
  return 0.5 * (Q + Q.transpose());
}

namespace {

// Eigen types of an m-regressor estimator: m = Dynamic in general, 3 (one DOF, z in R^2 plus
// the intercept) fixed-size, so a sample's small products run unrolled and allocation-free.
template <int M>
using MatOf = Eigen::Matrix<double, M, M>;
template <int M>
using VecOf = Eigen::Matrix<double, M, 1>;

// The forgetting-weighted information matrix of a regressor and its scaled conditioning. The
// work vectors are members: a sample costs no allocation.
template <int M>
class Information {
 public:
  Information(Eigen::Index m, bool directional) : directional_(directional) {
    I_.setZero(m, m);
    Iphi_.setZero(m);
    d_.setZero(m);
    S_.setZero(m, m);
  }
  void add(const VecOf<M>& phi, double lambda) {
    forget(I_, phi, lambda, directional_, Iphi_);
    I_.noalias() += phi * phi.transpose();
  }
  // Forgetting of an information matrix before the sample phi: uniform (I *= lambda) or
  // directional (a fraction 1 - lambda of the information along I phi, the direction the new
  // sample informs, is removed; the other directions keep theirs). Iphi: work space, I phi
  // on return when directional; returns phi' I phi (0 when there was nothing to forget).
  static double forget(MatOf<M>& I, const VecOf<M>& phi, double lambda, bool directional,
                       VecOf<M>& Iphi) {
    if (lambda == 1) return 0;
    if (!directional) {
      I *= lambda;
      return 0;
    }
    Iphi.noalias() = I * phi;
    const double q = phi.dot(Iphi);
    if (q > 0) I.noalias() -= ((1 - lambda) / q) * Iphi * Iphi.transpose();
    return q;
  }
  // Smallest over largest eigenvalue of D^-1/2 I D^-1/2 (D = diag I); 0 when a regressor
  // never moved. 3 x 3 (one DOF): the closed form (its eigenvalues' error is ~1e-15 of the
  // largest, far below identifiable_rcond's range); otherwise the iterative solver.
  double rcond() const {
    d_ = I_.diagonal();
    if (!(d_.minCoeff() > 0)) return 0;
    d_ = d_.cwiseSqrt().cwiseInverse();
    S_.noalias() = d_.asDiagonal() * I_ * d_.asDiagonal();
    double lo = 0, hi = 0;
    if (S_.rows() == 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
      es.computeDirect(Eigen::Matrix3d(S_), Eigen::EigenvaluesOnly);
      lo = es.eigenvalues().minCoeff();
      hi = es.eigenvalues().maxCoeff();
    } else {
      const auto ev =
          Eigen::SelfAdjointEigenSolver<MatOf<M>>(S_, Eigen::EigenvaluesOnly).eigenvalues();
      lo = ev.minCoeff();
      hi = ev.maxCoeff();
    }
    return hi > 0 ? std::max(0.0, lo) / hi : 0.0;
  }

 private:
  MatOf<M> I_;
  VecOf<M> Iphi_;
  mutable VecOf<M> d_;
  mutable MatOf<M> S_;
  bool directional_;
};

void check_setup(const EstimatorSpec& spec, const EstimatorSetup& s) {
  const Eigen::Index ns = s.A.rows(), n = s.B.cols();
  auto bad = [](const std::string& why) { throw std::invalid_argument("human estimator: " + why); };
  if (ns < 2 || s.A.cols() != ns || s.B.rows() != ns || n < 1) bad("A, B sizes do not fit");
  if (s.prior_K.rows() != n || s.prior_K.cols() != ns) bad("the prior gain must be n x 2n");
  if (s.prior_s.size() != ns) bad("the prior set-point must have 2n entries");
  if (!s.prior_K.allFinite() || !s.prior_s.allFinite()) bad("the prior has non-finite entries");
  if (!(s.dt > 0) || !std::isfinite(s.dt)) bad("dt must be positive");
  if (const Problems p = check(spec); !p.empty()) bad(p.front().message);
  if (!(spec.jump_threshold >= 0) || !std::isfinite(spec.jump_threshold))
    bad("jump_threshold must be >= 0");
  if (!(spec.initial_covariance > 0) || !std::isfinite(spec.initial_covariance))
    bad("initial_covariance must be positive");
  if (!(spec.gamma >= 0) || !std::isfinite(spec.gamma)) bad("gamma must be >= 0");
  if (spec.gamma_matrix.size() > 0 &&
      (spec.gamma_matrix.rows() != ns || spec.gamma_matrix.cols() != ns ||
       !spec.gamma_matrix.allFinite()))
    bad("the adaptation gain matrix must be 2n x 2n and finite");
  if (spec.observer_gain.size() > 0 &&
      (spec.observer_gain.rows() != ns || spec.observer_gain.cols() != ns ||
       !spec.observer_gain.allFinite()))
    bad("the observer gain must be 2n x 2n and finite");
  if (!(spec.observer_pole > 0) || !std::isfinite(spec.observer_pole))
    bad("observer_pole must be positive");
  if (!(spec.bias_gain >= 0) || !std::isfinite(spec.bias_gain)) bad("bias_gain must be >= 0");
  if (!std::isfinite(spec.force_gain)) bad("force_gain must be finite");
  if (!(spec.identifiable_rcond > 0 && spec.identifiable_rcond < 1))
    bad("identifiable_rcond must be in (0, 1)");
  if (s.R_h.size() > 0 && (s.R_h.rows() != n || s.R_h.cols() != n)) bad("R_h must be n x n");
}

bool finite_all(const Vec& z, const Vec& u_h, const Vec& u_r, Eigen::Index ns, Eigen::Index n) {
  return z.size() == ns && u_h.size() == n && u_r.size() == n && z.allFinite() && u_h.allFinite() &&
         u_r.allFinite();
}

// What rls and observer share: the information matrix of their regressor, the sample count,
// and the estimate filled in from the parameters only when asked after new samples.
template <int M>
class LazyEstimatorOf : public HumanEstimator {
 public:
  const HumanEstimate& estimate() const final {
    if (dirty_) {
      fill(est_);
      est_.rcond = info_.rcond();
      est_.identifiable = est_.rcond > tol_;
      est_.samples = samples_;
      dirty_ = false;
    }
    return est_;
  }

 protected:
  LazyEstimatorOf(const EstimatorSpec& spec, Eigen::Index regressors)
      : lambda_(spec.forgetting),
        tol_(spec.identifiable_rcond),
        info_(regressors, spec.directional) {}
  // A sample with regressor phi went into the parameters: the estimate is stale.
  void sampled(const VecOf<M>& phi) {
    info_.add(phi, lambda_);
    ++samples_;
    dirty_ = true;
  }
  long samples() const { return samples_; }
  // The kind's part of the estimate: K_h, c, s_h and its extras.
  virtual void fill(HumanEstimate& e) const = 0;

  const double lambda_;

 private:
  double tol_;
  Information<M> info_;
  long samples_ = 0;
  mutable HumanEstimate est_;
  mutable bool dirty_ = true;
};
using LazyEstimator = LazyEstimatorOf<Eigen::Dynamic>;

// M regressors (M = 2n + 1), N = n outputs: Dynamic, or fixed for one DOF (3, 1).
template <int M, int N>
class Rls : public LazyEstimatorOf<M> {
  using Base = LazyEstimatorOf<M>;
  using Base::lambda_;
  using Base::sampled;
  using Base::samples;

 public:
  Rls(const EstimatorSpec& spec, const EstimatorSetup& s)
      : Base(spec, s.A.rows() + 1), directional_(spec.directional), jump_k_(spec.jump_threshold) {
    const Eigen::Index ns = s.A.rows(), n = s.B.cols(), m = ns + 1;
    P_ = spec.initial_covariance * MatOf<M>::Identity(m, m);
    H_ = MatOf<M>::Identity(m, m) / spec.initial_covariance;
    trace_max_ = P_.trace();
    p_max_ = spec.initial_covariance;
    theta_.setZero(m, n);  // u' = phi' theta, phi = [-z; 1]
    theta_.topRows(ns) = s.prior_K.transpose();
    theta_.bottomRows(1) = (s.prior_K * s.prior_s).transpose();
    phi_.setZero(m);
    w_.setZero(m);
    g_.setZero(m);
    err_.setZero(n);
  }
  void add(double, const Vec& z, const Vec& u_h, const Vec& u_r, const Vec&) override {
    const Eigen::Index ns = theta_.rows() - 1, n = theta_.cols();
    if (!finite_all(z, u_h, u_r, ns, n)) return;
    phi_.head(ns) = -z;
    phi_(ns) = 1.0;
    err_ = u_h.transpose();
    err_.noalias() -= phi_.transpose() * theta_;
    // A jump of the intercept (the human changed its target): the prediction error far above
    // its running level (the mean square error over the last ~20 samples, jumps left out).
    const double e2 = err_.squaredNorm() / static_cast<double>(n);
    const double floor = 1e-12 * (1 + u_h.squaredNorm());
    const bool jump = jump_k_ > 0 && samples() > 0 && e2 > jump_k_ * jump_k_ * (mse_ + floor);
    if (jump)
      ++jumps_;
    else
      mse_ = samples() == 0 ? e2 : 0.95 * mse_ + 0.05 * e2;
    if (directional_)
      directional_step(jump);
    else
      uniform_step(jump);
    sampled(phi_);
  }
  EstimatorKind kind() const override { return EstimatorKind::rls; }

 private:
  // H (prior included) forgets along the sample's direction only, so nothing winds up at rest.
  // Kept in covariance form too (P = H^-1, rank-one updates: no factorisation per sample); H
  // is carried for the forgetting's weight q = phi' H phi.
  void directional_step(bool jump) {
    const Eigen::Index ns = theta_.rows() - 1;
    const double q = Information<M>::forget(H_, phi_, lambda_, true, w_);
    // Sherman-Morrison of H - (1 - l)/q (H phi)(H phi)': P + (1 - l)/(l q) phi phi'.
    if (q > 0) P_.noalias() += ((1 - lambda_) / (lambda_ * q)) * phi_ * phi_.transpose();
    if (jump) {  // c forgets everything, K_h keeps what it knew
      P_.row(ns).setZero();
      P_.col(ns).setZero();
      P_(ns, ns) = p_max_;
      H_ = P_.ldlt().solve(MatOf<M>::Identity(ns + 1, ns + 1));
      H_ = 0.5 * (H_ + H_.transpose()).eval();
    }
    H_.noalias() += phi_ * phi_.transpose();
    // Data: P - (P phi)(P phi)' / (1 + phi' P phi); theta moves by P_new phi err.
    w_.noalias() = P_ * phi_;
    const double s = 1 + phi_.dot(w_);
    g_ = w_ / s;
    P_.noalias() -= g_ * w_.transpose();
    symmetrise(P_);
    theta_.noalias() += g_ * err_;
  }
  void uniform_step(bool jump) {
    const Eigen::Index ns = theta_.rows() - 1;
    if (jump) {
      P_.row(ns).setZero();
      P_.col(ns).setZero();
      P_(ns, ns) = p_max_;
    }
    w_.noalias() = P_ * phi_;
    g_ = w_ / (lambda_ + phi_.dot(w_));
    P_.noalias() -= g_ * w_.transpose();
    P_ /= lambda_;
    // Wind-up guard: uniform forgetting makes P grow as lambda^-k in the directions the data
    // no longer excite (at rest); its eigenvalues are then held at the initial covariance.
    if (lambda_ < 1 && P_.trace() > trace_max_) {
      const Eigen::SelfAdjointEigenSolver<MatOf<M>> es(0.5 * (P_ + P_.transpose()));
      const VecOf<M> ev = es.eigenvalues().cwiseMin(p_max_);
      P_ = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    }
    theta_.noalias() += g_ * err_;
    symmetrise(P_);
  }
  // 0.5 (P + P') in place, no temporary.
  static void symmetrise(MatOf<M>& P) {
    for (Eigen::Index j = 0; j < P.cols(); ++j)
      for (Eigen::Index i = j + 1; i < P.rows(); ++i) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
  }
  void fill(HumanEstimate& e) const override {
    const Eigen::Index ns = theta_.rows() - 1;
    e.K_h = theta_.topRows(ns).transpose();
    e.c = theta_.bottomRows(1).transpose();
    e.s_h = law_setpoint(e.K_h, e.c);
    e.jumps = jumps_;
  }
  bool directional_;
  double jump_k_;
  double mse_ = 0;
  long jumps_ = 0;
  double trace_max_ = 0, p_max_ = 0;
  MatOf<M> P_, H_;
  Eigen::Matrix<double, M, N> theta_;
  VecOf<M> phi_, w_, g_;  // the regressor, work space, the gain
  Eigen::Matrix<double, 1, N> err_;
};

class Observer : public LazyEstimator {
 public:
  Observer(const EstimatorSpec& spec, const EstimatorSetup& s)
      : LazyEstimator(spec, s.A.rows() + 1),
        bias_gain_(spec.bias_gain),
        dt_(s.dt),
        setpoint_law_(s.setpoint_law),
        update_(spec.update),
        jump_k_(spec.jump_threshold),
        p0_(spec.initial_covariance) {
    const Eigen::Index ns = s.A.rows(), n = s.B.cols();
    B_ = s.B;
    Rh_inv_ = s.R_h.size() == 0 ? Mat(Mat::Identity(n, n)) : Mat(s.R_h.inverse());
    G_ = spec.gamma_matrix.size() > 0 ? spec.gamma_matrix : Mat(spec.gamma * Mat::Identity(ns, ns));
    const Mat Gam = spec.observer_gain.size() > 0 ? spec.observer_gain
                                                  : Mat(spec.observer_pole * Mat::Identity(ns, ns));
    // Exact ZOH of [A, B, Gam] over dt: Phi, and the integrals of e^(A s) times B and Gam.
    Mat F = Mat::Zero(ns + n + ns, ns + n + ns);
    F.topLeftCorner(ns, ns) = s.A;
    F.block(0, ns, ns, n) = s.B;
    F.block(0, ns + n, ns, ns) = Gam;
    const Mat E = (F * s.dt).exp();
    Phi_ = E.topLeftCorner(ns, ns);
    Bd_ = E.block(0, ns, ns, n);
    Gd_ = E.block(0, ns + n, ns, ns);
    // Actuated rows: those where B is non-zero (the velocity rows of the impedance plant).
    actuated_.assign(ns, false);
    for (Eigen::Index i = 0; i < ns; ++i) actuated_[i] = B_.row(i).norm() > 0;
    // Ph consistent with the prior: R_h^-1 B' Ph = K, symmetric, zero elsewhere.
    Ph_ = prior_ph(s.prior_K);
    cb_ = s.prior_K * s.prior_s;  // with z_ref = 0: u = -K z + c
    have_x_ = false;
    xh_ = Vec::Zero(ns);
    z_ref_last_ = Vec::Zero(ns);
    phi_ = Vec(ns + 1);
    if (update_ == ObserverUpdate::least_squares) {
      theta_ = Mat(ns + 1, n);  // u = psi' theta, psi = [-e; 1]: theta = [L'; cb']
      theta_.topRows(ns) = s.prior_K.transpose();
      theta_.bottomRows(1) = cb_.transpose();
      H_ = Mat::Identity(ns + 1, ns + 1) / p0_;
      Bd_pinv_ = Bd_.completeOrthogonalDecomposition().pseudoInverse();
      PhiG_ = Phi_ - Gd_;
      psi_prev_ = Vec(ns + 1);
    }
  }
  void add(double, const Vec& z, const Vec& u_h, const Vec& u_r, const Vec& z_ref) override {
    const Eigen::Index ns = Ph_.rows(), n = B_.cols();
    if (!finite_all(z, u_h, u_r, ns, n)) return;
    const Vec zr = z_ref.size() == ns && z_ref.allFinite() ? z_ref : Vec(Vec::Zero(ns));
    if (!have_x_) {
      xh_ = z;  // the observer starts on the measured state
      have_x_ = true;
    }
    const bool ls = update_ == ObserverUpdate::least_squares;
    const Vec xt = xh_ - z;  // observer error at t_k
    // least_squares: the last sample's step (in its own error coordinates) before re-basing.
    if (ls && have_prev_) ls_step(-(Bd_pinv_ * (xt - PhiG_ * xt_prev_)));
    const Mat L = ls ? Mat(theta_.topRows(ns).transpose()) : Mat(Rh_inv_ * B_.transpose() * Ph_);
    // A set-point law keeps its intercept when the centre of the error moves.
    if (setpoint_law_) rebase(L, zr - z_ref_last_);
    const Vec e = z - zr;
    const Vec uh_est = -L * e + (ls ? Vec(theta_.bottomRows(1).transpose()) : cb_);
    // Observer step (exact ZOH with z held), then the gradient steps at t_k's values.
    xh_ = Phi_ * xh_ + Bd_ * (u_r + uh_est) - Gd_ * xt;
    if (!ls) {
      const double norm = update_ == ObserverUpdate::normalised_gradient ? 1 + e.squaredNorm() : 1;
      Ph_.noalias() += (dt_ / norm) * G_ * xt * e.transpose();
      symmetrise();
      if (bias_gain_ > 0) cb_.noalias() -= dt_ * bias_gain_ * (B_.transpose() * xt);
    } else {
      xt_prev_ = xt;
      psi_prev_.head(ns) = -e;
      psi_prev_(ns) = 1.0;
      uh_prev_ = uh_est;
      have_prev_ = true;
    }
    phi_.head(ns) = e;
    phi_(ns) = 1.0;
    z_ref_last_ = zr;
    sampled(phi_);
  }
  EstimatorKind kind() const override { return EstimatorKind::observer; }

 private:
  // The recursive least-squares step of [L'; cb'] on the last sample's regressor psi and its
  // effort error err = u_h - uh_est (from the observer's one-step prediction error), with
  // directional forgetting and rls's intercept-jump detection (a new target resets c's
  // covariance, L_h keeps what it knew).
  void ls_step(const Vec& err) {
    const Eigen::Index m = theta_.rows(), n = theta_.cols();
    const double e2 = err.squaredNorm() / static_cast<double>(n);
    const double floor = 1e-12 * (1 + (uh_prev_ + err).squaredNorm());
    const bool jump = jump_k_ > 0 && ls_samples_ > 0 && e2 > jump_k_ * jump_k_ * (mse_ + floor);
    if (jump)
      ++jumps_;
    else
      mse_ = ls_samples_ == 0 ? e2 : 0.95 * mse_ + 0.05 * e2;
    ++ls_samples_;
    Information<Eigen::Dynamic>::forget(H_, psi_prev_, lambda_, true, Hpsi_);
    if (jump) {
      Mat P = H_.ldlt().solve(Mat::Identity(m, m));
      P.row(m - 1).setZero();
      P.col(m - 1).setZero();
      P(m - 1, m - 1) = p0_;
      H_ = P.ldlt().solve(Mat::Identity(m, m));
      H_ = 0.5 * (H_ + H_.transpose()).eval();
    }
    H_.noalias() += psi_prev_ * psi_prev_.transpose();
    theta_.noalias() += H_.ldlt().solve(psi_prev_) * err.transpose();
  }
  // The error's centre moved by dz: the same law in the new coordinates (c_b -= L dz; for
  // least_squares also the information, psi_new = M psi with M = [I, dz; 0, 1]).
  void rebase(const Mat& L, const Vec& dz) {
    if (update_ != ObserverUpdate::least_squares) {
      cb_.noalias() -= L * dz;
      return;
    }
    if (dz.isZero(0)) return;
    const Eigen::Index ns = dz.size();
    theta_.bottomRows(1) -= (L * dz).transpose();
    Mat M = Mat::Identity(ns + 1, ns + 1);
    M.topRightCorner(ns, 1) = dz;
    H_ = M * H_ * M.transpose();
  }
  Mat prior_ph(const Mat& K) const {
    const Eigen::Index ns = K.cols();
    // Solve R_h^-1 B' Ph = K on the actuated rows: B_a' Ph_a = R_h K (B_a square).
    std::vector<Eigen::Index> rows;
    for (Eigen::Index i = 0; i < ns; ++i)
      if (actuated_[i]) rows.push_back(i);
    Mat P = Mat::Zero(ns, ns);
    const Eigen::Index na = static_cast<Eigen::Index>(rows.size());
    Mat Ba(na, B_.cols());
    for (Eigen::Index r = 0; r < na; ++r) Ba.row(r) = B_.row(rows[r]);
    const Mat Pa = Ba.transpose().completeOrthogonalDecomposition().solve(
        Mat(Rh_inv_.inverse() * K));  // na x ns
    for (Eigen::Index r = 0; r < na; ++r) P.row(rows[r]) = Pa.row(r);
    return sym_keep_actuated(P);
  }
  // Symmetric, the actuated rows' entries kept: P(i, j) for actuated i and unactuated j is
  // mirrored to P(j, i); blocks among actuated (or among unactuated) rows are averaged.
  Mat sym_keep_actuated(const Mat& P) const {
    const Eigen::Index ns = P.rows();
    Mat S = P;
    for (Eigen::Index i = 0; i < ns; ++i)
      for (Eigen::Index j = 0; j < ns; ++j) {
        if (actuated_[i] == actuated_[j])
          S(i, j) = 0.5 * (P(i, j) + P(j, i));
        else if (!actuated_[i])
          S(i, j) = P(j, i);
      }
    return S;
  }
  void symmetrise() { Ph_ = sym_keep_actuated(Ph_); }
  void fill(HumanEstimate& e) const override {
    const bool ls = update_ == ObserverUpdate::least_squares;
    const Eigen::Index ns = Ph_.rows();
    const Mat L = ls ? Mat(theta_.topRows(ns).transpose()) : Mat(Rh_inv_ * B_.transpose() * Ph_);
    e.K_h = L;
    e.c = L * z_ref_last_ + (ls ? Vec(theta_.bottomRows(1).transpose()) : cb_);
    e.s_h = law_setpoint(e.K_h, e.c);
    e.Ph = ls ? prior_ph(L) : Ph_;
    e.jumps = jumps_;
  }
  double bias_gain_, dt_;
  bool setpoint_law_;
  ObserverUpdate update_;
  double jump_k_, p0_;
  Mat B_, Rh_inv_, G_, Phi_, Bd_, Gd_, Ph_;
  std::vector<bool> actuated_;
  Vec cb_, xh_, z_ref_last_, phi_;
  bool have_x_ = false;
  // least_squares: the parameters, their information, the last sample's values.
  Mat theta_, H_, Bd_pinv_, PhiG_;
  Vec psi_prev_, xt_prev_, uh_prev_;
  Vec Hpsi_;  // ls_step's work space: no allocation per sample once sized
  bool have_prev_ = false;
  double mse_ = 0;
  long ls_samples_ = 0, jumps_ = 0;
};

class ForceTarget : public HumanEstimator {
 public:
  ForceTarget(const EstimatorSpec& spec, const EstimatorSetup& s) : k_(spec.force_gain), dt_(s.dt) {
    est_.K_h = s.prior_K;
    est_.s_h = s.prior_s;
    est_.s_h.tail(s.prior_s.size() - s.B.cols()).setZero();
    est_.c = est_.K_h * est_.s_h;
  }
  void add(double, const Vec& z, const Vec& u_h, const Vec& u_r, const Vec&) override {
    const Eigen::Index n = est_.K_h.rows();
    if (!finite_all(z, u_h, u_r, est_.K_h.cols(), n)) return;
    est_.s_h.head(n) += dt_ * k_ * u_h;
    est_.c = est_.K_h * est_.s_h;
    if (u_h.cwiseAbs().maxCoeff() > 0) est_.identifiable = true;  // the target has moved
    est_.rcond = est_.identifiable ? 1.0 : 0.0;
    ++est_.samples;
  }
  const HumanEstimate& estimate() const override { return est_; }
  EstimatorKind kind() const override { return EstimatorKind::force; }

 private:
  double k_, dt_;
  HumanEstimate est_;
};

// rls on the tracking error: the wrapped estimator sees z - z_ref as the state.
class OnTrackingError : public HumanEstimator {
 public:
  explicit OnTrackingError(std::unique_ptr<HumanEstimator> e) : e_(std::move(e)) {}
  void add(double t, const Vec& z, const Vec& u_h, const Vec& u_r, const Vec& z_ref) override {
    e_->add(t, z_ref.size() == z.size() ? Vec(z - z_ref) : z, u_h, u_r, Vec());
  }
  const HumanEstimate& estimate() const override { return e_->estimate(); }
  EstimatorKind kind() const override { return e_->kind(); }

 private:
  std::unique_ptr<HumanEstimator> e_;
};

}  // namespace

std::unique_ptr<HumanEstimator> make_human_estimator(const EstimatorSpec& spec,
                                                     const EstimatorSetup& setup) {
  check_setup(spec, setup);
  switch (spec.kind) {
    case EstimatorKind::rls:
      if (spec.tracking)  // the general-size RLS behind the tracking-error wrapper
        return std::make_unique<OnTrackingError>(
            std::make_unique<Rls<Eigen::Dynamic, Eigen::Dynamic>>(spec, setup));
      if (setup.A.rows() == 2 && setup.B.cols() == 1)
        return std::make_unique<Rls<3, 1>>(spec, setup);  // one DOF: fixed-size
      return std::make_unique<Rls<Eigen::Dynamic, Eigen::Dynamic>>(spec, setup);
    case EstimatorKind::observer:
      return std::make_unique<Observer>(spec, setup);
    case EstimatorKind::force:
      return std::make_unique<ForceTarget>(spec, setup);
  }
  throw std::invalid_argument("human estimator: unknown kind");
}

}  // namespace phrisim
