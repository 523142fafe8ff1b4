#include "controllers/controllers.h"

#include <unsupported/Eigen/KroneckerProduct>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/numfmt.h"

namespace phrisim {
namespace {

constexpr double kMachineEps = std::numeric_limits<double>::epsilon();

Mat sized_or_zero(const Mat& M, Eigen::Index rows, Eigen::Index cols) {
  return M.size() == 0 ? Mat::Zero(rows, cols) : M;
}

std::string check_size(const Mat& M, Eigen::Index rows, Eigen::Index cols,
                       const std::string& name) {
  if (M.rows() != rows || M.cols() != cols)
    return name + " must be " + std::to_string(rows) + "x" + std::to_string(cols) + " (got " +
           dims(M) + ")";
  if (!M.allFinite()) return name + " has non-finite entries";
  return {};
}

// The game with every optional weight filled in, its sizes checked. R_hh = R_h, R_rr = R_r.
struct GameData {
  Mat A, Bh, Br;
  Mat Qh, Qr, Qgt;
  Mat Rh, Rr, Rhr, Rrh;
  std::string error;  // non-empty: invalid input
};

GameData prepare(const Game& g, double alpha) {
  GameData d;
  if (!(alpha > 0 && alpha < 1)) {
    d.error = "alpha must be in (0, 1) (got " + fmt_short(alpha) + ")";
    return d;
  }
  const auto ns = g.A.rows();
  if (ns < 1 || g.A.cols() != ns) {
    d.error = "A must be square and non-empty (got " + dims(g.A) + ")";
    return d;
  }
  const auto mh = g.Bh.cols(), mr = g.Br.cols();
  const Weights& w = g.w;
  for (const std::string& e :
       {check_size(g.A, ns, ns, "A"), check_size(g.Bh, ns, mh, "B_h"),
        check_size(g.Br, ns, mr, "B_r"), check_size(sized_or_zero(w.Qhh, ns, ns), ns, ns, "Q_hh"),
        check_size(sized_or_zero(w.Qhr, ns, ns), ns, ns, "Q_hr"),
        check_size(sized_or_zero(w.Qrh, ns, ns), ns, ns, "Q_rh"),
        check_size(sized_or_zero(w.Qrr, ns, ns), ns, ns, "Q_rr"), check_size(w.Rh, mh, mh, "R_h"),
        check_size(w.Rr, mr, mr, "R_r"), check_size(sized_or_zero(w.Rhr, mr, mr), mr, mr, "R_hr"),
        check_size(sized_or_zero(w.Rrh, mh, mh), mh, mh, "R_rh")}) {
    if (!e.empty()) {
      d.error = e;
      return d;
    }
  }
  if (mh < 1 || mr < 1) {
    d.error = "B_h and B_r need at least one column";
    return d;
  }
  if (g.ref_h.size() != ns || g.ref_r.size() != ns || !g.ref_h.allFinite() ||
      !g.ref_r.allFinite()) {
    d.error = "ref_h and ref_r must be finite vectors of " + std::to_string(ns) + " entries";
    return d;
  }
  d.A = g.A;
  d.Bh = g.Bh;
  d.Br = g.Br;
  Weights wf = w;
  wf.Qhh = sized_or_zero(w.Qhh, ns, ns);
  wf.Qhr = sized_or_zero(w.Qhr, ns, ns);
  wf.Qrh = sized_or_zero(w.Qrh, ns, ns);
  wf.Qrr = sized_or_zero(w.Qrr, ns, ns);
  const CombinedWeights c = combine_weights(wf, alpha);
  d.Qh = c.Q_h;
  d.Qr = c.Q_r;
  d.Qgt = c.Q_gt;
  d.Rh = w.Rh;
  d.Rr = w.Rr;
  d.Rhr = sized_or_zero(w.Rhr, mr, mr);
  d.Rrh = sized_or_zero(w.Rrh, mh, mh);
  for (const auto& [M, name] : {std::pair<const Mat&, const char*>{d.Rhr, "R_hr"},
                                std::pair<const Mat&, const char*>{d.Rrh, "R_rh"}}) {
    if ((M - M.transpose()).norm() > 1e-10 * M.norm() ||
        (M.norm() > 0 &&
         Eigen::SelfAdjointEigenSolver<Mat>(0.5 * (M + M.transpose()), Eigen::EigenvaluesOnly)
                 .eigenvalues()
                 .minCoeff() < -1e-10 * M.norm())) {
      d.error = std::string(name) + " must be symmetric positive semi-definite";
      return d;
    }
  }
  return d;
}

void fill_closed_loop(const GameData& d, ControllerGains& c) {
  c.A_cl = d.A - d.Bh * c.K_h - d.Br * c.K_r;
  const Eigen::EigenSolver<Mat> es(c.A_cl, false);
  c.eig_closed_loop = es.eigenvalues();
}

ControllerGains invalid(ControllerType t, double alpha, const std::string& why) {
  ControllerGains c;
  c.type = t;
  c.alpha = alpha;
  c.status = SolveStatus::invalid_input;
  c.message = why;
  return c;
}

// Rank-revealing pseudo-inverse of the symmetric PSD Q_gt: eigenvalues at or below
// n eps max|lambda| count as zero. Returns z_ref and the components with weight in the null
// space (their value is the minimum-norm choice, not determined by the weights).
void shared_reference(const GameData& d, const Vec& ref_h, const Vec& ref_r, Vec& z_ref, Mat& G_h,
                      Mat& G_r, std::vector<int>& undetermined) {
  const auto ns = d.Qgt.rows();
  const Eigen::SelfAdjointEigenSolver<Mat> es(0.5 * (d.Qgt + d.Qgt.transpose()));
  const Vec& lam = es.eigenvalues();
  const Mat& V = es.eigenvectors();
  const double thr = static_cast<double>(ns) * kMachineEps * lam.cwiseAbs().maxCoeff();
  Vec inv_lam = Vec::Zero(ns);
  Vec null_weight = Vec::Zero(ns);
  for (Eigen::Index k = 0; k < ns; ++k) {
    if (lam(k) > thr && lam(k) > 0)
      inv_lam(k) = 1.0 / lam(k);
    else
      null_weight += V.col(k).cwiseAbs2();
  }
  const Vec rhs = d.Qh * ref_h + d.Qr * ref_r;
  z_ref = V * inv_lam.asDiagonal() * (V.transpose() * rhs);
  const Mat pinv = V * inv_lam.asDiagonal() * V.transpose();
  G_h = pinv * d.Qh;
  G_r = pinv * d.Qr;
  undetermined.clear();
  for (Eigen::Index i = 0; i < ns; ++i)
    if (std::sqrt(null_weight(i)) > 1e-8) undetermined.push_back(static_cast<int>(i));
}

// The coupled equations of math.md at (P_h, P_r): residual matrices and relative residuals.
struct NcgtEval {
  Mat Kh, Kr, Acl, Fh, Fr;
  NcgtResiduals rel;
};

NcgtEval evaluate_ncgt(const GameData& d, const Mat& Ph, const Mat& Pr) {
  NcgtEval e;
  e.Kh = d.Rh.llt().solve(d.Bh.transpose() * Ph);
  e.Kr = d.Rr.llt().solve(d.Br.transpose() * Pr);
  e.Acl = d.A - d.Bh * e.Kh - d.Br * e.Kr;
  auto eq = [&](const Mat& P, const Mat& Q, const Mat& Kown, const Mat& Rown, const Mat& Kother,
                const Mat& Rcross, Mat& F) {
    const Mat t1 = e.Acl.transpose() * P;
    const Mat t2 = P * e.Acl;
    const Mat t3 = Kown.transpose() * Rown * Kown;
    const Mat t4 = Kother.transpose() * Rcross * Kother;
    F = t1 + t2 + Q + t3 + t4;
    const double den = t1.norm() + t2.norm() + Q.norm() + t3.norm() + t4.norm();
    const double nf = F.norm();
    if (!std::isfinite(nf)) return std::numeric_limits<double>::infinity();
    return den > 0 ? nf / den : (nf == 0 ? 0.0 : std::numeric_limits<double>::infinity());
  };
  e.rel.human = eq(Ph, d.Qh, e.Kh, d.Rh, e.Kr, d.Rhr, e.Fh);
  e.rel.robot = eq(Pr, d.Qr, e.Kr, d.Rr, e.Kh, d.Rrh, e.Fr);
  return e;
}

// One Newton step on the coupled equations. With S_i = B_i R_ii^-1 B_i',
// T_hr = B_r R_rr^-1 R_hr R_rr^-1 B_r', T_rh likewise, the derivative of F_h is
//   Acl' dPh + dPh Acl - dPr E_h - E_h' dPr,   E_h = S_r P_h - T_hr P_r
// (and symmetrically for F_r); solved in Kronecker form (at most 2 x 144 unknowns for 6 DOF).
bool newton_step(const GameData& d, const NcgtEval& e, const Mat& Ph, const Mat& Pr, Mat& dPh,
                 Mat& dPr) {
  const auto N = d.A.rows();
  const Mat Rh_inv_Bt = d.Rh.llt().solve(d.Bh.transpose());
  const Mat Rr_inv_Bt = d.Rr.llt().solve(d.Br.transpose());
  const Mat Sh = d.Bh * Rh_inv_Bt, Sr = d.Br * Rr_inv_Bt;
  const Mat Thr = Rr_inv_Bt.transpose() * d.Rhr * Rr_inv_Bt;
  const Mat Trh = Rh_inv_Bt.transpose() * d.Rrh * Rh_inv_Bt;
  const Mat Eh = Sr * Ph - Thr * Pr;
  const Mat Er = Sh * Pr - Trh * Ph;
  const Mat I = Mat::Identity(N, N);
  const Mat AclT = e.Acl.transpose();
  const Mat L = Eigen::kroneckerProduct(I, AclT) + Eigen::kroneckerProduct(AclT, I);
  const Mat Mh =
      Eigen::kroneckerProduct(Eh.transpose(), I) + Eigen::kroneckerProduct(I, Eh.transpose());
  const Mat Mr =
      Eigen::kroneckerProduct(Er.transpose(), I) + Eigen::kroneckerProduct(I, Er.transpose());
  const auto N2 = N * N;
  Mat J(2 * N2, 2 * N2);
  J << L, -Mh, -Mr, L;
  Vec rhs(2 * N2);
  rhs << -Eigen::Map<const Vec>(e.Fh.data(), N2), -Eigen::Map<const Vec>(e.Fr.data(), N2);
  const Eigen::PartialPivLU<Mat> lu(J);
  if (!(lu.rcond() > kMachineEps)) return false;
  const Vec x = lu.solve(rhs);
  if (!x.allFinite()) return false;
  dPh = Eigen::Map<const Mat>(x.data(), N, N);
  dPr = Eigen::Map<const Mat>(x.data() + N2, N, N);
  dPh = 0.5 * (dPh + dPh.transpose()).eval();
  dPr = 0.5 * (dPr + dPr.transpose()).eval();
  return true;
}

}  // namespace

NcgtResiduals ncgt_residuals(const Game& g, double alpha, const Mat& P_h, const Mat& P_r) {
  const GameData d = prepare(g, alpha);
  if (!d.error.empty()) throw std::invalid_argument("ncgt_residuals: " + d.error);
  return evaluate_ncgt(d, P_h, P_r).rel;
}

ControllerGains solve_cgt(const Game& g, double alpha) {
  const GameData d = prepare(g, alpha);
  if (!d.error.empty()) return invalid(ControllerType::cgt, alpha, d.error);
  const auto ns = d.A.rows(), mh = d.Bh.cols(), mr = d.Br.cols();
  Mat B(ns, mh + mr);
  B << d.Bh, d.Br;
  Mat Rgt = Mat::Zero(mh + mr, mh + mr);
  Rgt.topLeftCorner(mh, mh) = alpha * d.Rh;
  Rgt.bottomRightCorner(mr, mr) = (1 - alpha) * d.Rr;
  const CareResult care = solve_care(d.A, B, d.Qgt, Rgt);

  ControllerGains c;
  c.type = ControllerType::cgt;
  c.alpha = alpha;
  c.status = care.status;
  c.message = care.ok() ? "" : "joint CARE: " + care.message;
  c.residual = care.residual;
  c.iterations = 0;
  shared_reference(d, g.ref_h, g.ref_r, c.z_ref, c.G_h, c.G_r, c.z_ref_undetermined);
  c.s_h = c.z_ref;
  c.s_r = c.z_ref;
  if (care.K.size() > 0) {
    c.P_h = care.P;
    c.K_h = care.K.topRows(mh);  // full blocks, not their diagonals
    c.K_r = care.K.bottomRows(mr);
    fill_closed_loop(d, c);
  }
  return c;
}

ControllerGains solve_lqr(const Game& g, double alpha) {
  const GameData d = prepare(g, alpha);
  if (!d.error.empty()) return invalid(ControllerType::lqr, alpha, d.error);
  const CareResult ch = solve_care(d.A, d.Bh, d.Qh, d.Rh);
  const CareResult cr = solve_care(d.A, d.Br, d.Qr, d.Rr);
  ControllerGains c;
  c.type = ControllerType::lqr;
  c.alpha = alpha;
  c.s_h = g.ref_h;
  c.s_r = g.ref_r;
  c.residual = std::max(ch.residual, cr.residual);
  if (!ch.ok()) {
    c.status = ch.status;
    c.message = "human LQR: " + ch.message;
  } else if (!cr.ok()) {
    c.status = cr.status;
    c.message = "robot LQR: " + cr.message;
  } else {
    c.status = SolveStatus::ok;
  }
  if (ch.K.size() > 0 && cr.K.size() > 0) {
    c.P_h = ch.P;
    c.P_r = cr.P;
    c.K_h = ch.K;
    c.K_r = cr.K;
    fill_closed_loop(d, c);
    if (c.ok() && !is_hurwitz(c.A_cl)) {
      c.status = SolveStatus::not_stabilising;
      c.message =
          "each LQR is stabilising alone but the joint closed loop A - B_h K_h - B_r K_r is not "
          "Hurwitz";
    }
  }
  return c;
}

ControllerGains solve_ncgt(const Game& g, double alpha, const NcgtOptions& opt) {
  const GameData d = prepare(g, alpha);
  if (!d.error.empty()) return invalid(ControllerType::ncgt, alpha, d.error);
  const auto ns = d.A.rows();
  if ((opt.initial_Ph.size() > 0) != (opt.initial_Pr.size() > 0) ||
      (opt.initial_Ph.size() > 0 && (opt.initial_Ph.rows() != ns || opt.initial_Ph.cols() != ns ||
                                     opt.initial_Pr.rows() != ns || opt.initial_Pr.cols() != ns)))
    return invalid(ControllerType::ncgt, alpha,
                   "initial_Ph and initial_Pr must both be " + std::to_string(ns) + "x" +
                       std::to_string(ns) + " or both empty");

  Mat Ph, Pr;
  std::string start_note;
  if (opt.initial_Ph.size() > 0) {
    Ph = 0.5 * (opt.initial_Ph + opt.initial_Ph.transpose());
    Pr = 0.5 * (opt.initial_Pr + opt.initial_Pr.transpose());
  } else {
    // Start at the LQR solutions; a player whose LQR does not exist starts from zero.
    const CareResult ch = solve_care(d.A, d.Bh, d.Qh, d.Rh);
    const CareResult cr = solve_care(d.A, d.Br, d.Qr, d.Rr);
    Ph = ch.P.size() > 0 && ch.stabilising ? ch.P : Mat::Zero(ns, ns);
    Pr = cr.P.size() > 0 && cr.stabilising ? cr.P : Mat::Zero(ns, ns);
  }

  // 1) Riccati (Gauss-Seidel) iteration: each player's best response is the CARE with the
  // other's gain fixed. Linear convergence; stop once close enough for Newton to finish.
  constexpr double kSwitchToNewton = 1e-8;
  int iterations = 0;
  NcgtEval e = evaluate_ncgt(d, Ph, Pr);
  std::string iteration_failure;
  if (!opt.newton_only) {
    for (int k = 0; k < opt.max_iterations && e.rel.max() > kSwitchToNewton; ++k) {
      ++iterations;
      const CareResult ch =
          solve_care(d.A - d.Br * e.Kr, d.Bh, d.Qh + e.Kr.transpose() * d.Rhr * e.Kr, d.Rh);
      if (!ch.ok()) {
        iteration_failure = "human best response: " + ch.message;
        break;
      }
      const Mat Kh = ch.K;
      const CareResult cr =
          solve_care(d.A - d.Bh * Kh, d.Br, d.Qr + Kh.transpose() * d.Rrh * Kh, d.Rr);
      if (!cr.ok()) {
        iteration_failure = "robot best response: " + cr.message;
        break;
      }
      const NcgtEval en = evaluate_ncgt(d, ch.P, cr.P);
      if (!std::isfinite(en.rel.max())) {
        iteration_failure = "Riccati iteration diverged";
        break;
      }
      Ph = ch.P;
      Pr = cr.P;
      e = en;
    }
    if (iteration_failure.empty() && e.rel.max() > kSwitchToNewton)
      iteration_failure = "Riccati iteration reached its cap of " +
                          std::to_string(opt.max_iterations) + " iterations at residual " +
                          fmt_short(e.rel.max());
  }

  // 2) Newton on the coupled equations (damped by step halving so the residual decreases).
  std::string newton_failure;
  for (int k = 0; k < opt.max_newton && e.rel.max() > 1e-3 * opt.residual_tol; ++k) {
    Mat dPh, dPr;
    if (!newton_step(d, e, Ph, Pr, dPh, dPr)) {
      newton_failure = "Newton: singular Jacobian of the coupled equations";
      break;
    }
    ++iterations;
    bool improved = false;
    for (double step = 1.0; step > 1e-4; step *= 0.5) {
      const Mat Phn = Ph + step * dPh, Prn = Pr + step * dPr;
      NcgtEval en = evaluate_ncgt(d, Phn, Prn);
      if (en.rel.max() < e.rel.max()) {
        Ph = Phn;
        Pr = Prn;
        e = std::move(en);
        improved = true;
        break;
      }
    }
    if (!improved) {
      if (e.rel.max() > opt.residual_tol)
        newton_failure = "Newton: no decrease of the residual (" + fmt_short(e.rel.max()) + ")";
      break;
    }
  }

  ControllerGains c;
  c.type = ControllerType::ncgt;
  c.alpha = alpha;
  c.s_h = g.ref_h;
  c.s_r = g.ref_r;
  c.iterations = iterations;
  c.residual = e.rel.max();
  c.P_h = Ph;
  c.P_r = Pr;
  c.K_h = e.Kh;
  c.K_r = e.Kr;
  fill_closed_loop(d, c);
  if (!(c.residual <= opt.residual_tol)) {
    c.status = SolveStatus::no_convergence;
    c.message = "coupled AREs not solved: relative residual " + fmt_short(c.residual) + " > " +
                fmt_short(opt.residual_tol);
    if (!iteration_failure.empty()) c.message += "; " + iteration_failure;
    if (!newton_failure.empty()) c.message += "; " + newton_failure;
  } else if (!is_hurwitz(c.A_cl)) {
    c.status = SolveStatus::not_stabilising;
    c.message = "the Nash solution found does not give a Hurwitz A_cl (largest real part " +
                fmt_short(c.eig_closed_loop.real().maxCoeff()) + ")";
  } else {
    c.status = SolveStatus::ok;
  }
  return c;
}

void ControllerGains::set_references(const Vec& ref_h, const Vec& ref_r) {
  const Eigen::Index ns = K_h.cols();
  if (ref_h.size() != ns || ref_r.size() != ns)
    throw std::invalid_argument("set_references: references of " + std::to_string(ns) +
                                " entries expected");
  if (type != ControllerType::cgt) {
    s_h = ref_h;
    s_r = ref_r;
    return;
  }
  if (G_h.rows() != ns || G_r.rows() != ns)
    throw std::invalid_argument("set_references: CGT gains without G_h, G_r");
  z_ref = G_h * ref_h + G_r * ref_r;
  s_h = z_ref;
  s_r = z_ref;
}

ControllerGains solve_controller(const Game& g, ControllerType type, double alpha) {
  switch (type) {
    case ControllerType::cgt:
      return solve_cgt(g, alpha);
    case ControllerType::lqr:
      return solve_lqr(g, alpha);
    case ControllerType::ncgt:
      return solve_ncgt(g, alpha);
  }
  return invalid(type, alpha, "unknown controller type");
}

}  // namespace phrisim
