#include "human_models/ioc.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>

#include "common/error.h"
#include "common/numfmt.h"
#include "controllers/controllers.h"

namespace phrisim {

// ---------------------------------------------------------------------------------------------
// (a) gain and set-point
GainFit fit_gain(const Mat& z, const Mat& u, const IocOptions& opt, const std::string& what,
                 const std::vector<long>& segment_starts) {
  const long N = z.rows();
  const int nz = static_cast<int>(z.cols());
  const int nu = static_cast<int>(u.cols());
  if (N < opt.min_rows)
    throw InputError(what + ": error: " + std::to_string(N) + " rows, fewer than " +
                     std::to_string(opt.min_rows) + ": the data do not determine the gain");
  // Segment j = rows [starts[j], starts[j+1]): one intercept each (u = -K z + c_j), i.e. the
  // regression on data centred within each segment. One segment is the plain regression.
  std::vector<long> starts = {0};
  for (long r : segment_starts) {
    if (!(r > starts.back() && r < N))
      throw std::invalid_argument("fit_gain: segment starts must increase within (0, rows)");
    starts.push_back(r);
  }
  starts.push_back(N);
  const int m = static_cast<int>(starts.size()) - 1;
  Mat z_means(m, nz), u_means(m, nu);
  Mat Zs(N, nz), Uc(N, nu);
  for (int j = 0; j < m; ++j) {
    const long r0 = starts[static_cast<size_t>(j)], len = starts[static_cast<size_t>(j) + 1] - r0;
    z_means.row(j) = z.middleRows(r0, len).colwise().mean();
    u_means.row(j) = u.middleRows(r0, len).colwise().mean();
    Zs.middleRows(r0, len) = z.middleRows(r0, len).rowwise() - z_means.row(j);
    Uc.middleRows(r0, len) = u.middleRows(r0, len).rowwise() - u_means.row(j);
  }
  const Eigen::RowVectorXd z_mean = z.colwise().mean();  // the level, for the variation check
  Vec scale(nz);
  for (int j = 0; j < nz; ++j) {
    scale(j) = Zs.col(j).norm() / std::sqrt(static_cast<double>(N));
    const double level = std::abs(z_mean(j)) + scale(j);
    if (!(scale(j) > 1e-12 * level) || !(scale(j) > 0))
      throw InputError(what + ": error: state component " + std::to_string(j + 1) +
                       " does not vary: the regression is ill-conditioned and does not "
                       "determine the gain (excite the system)");
    Zs.col(j) /= scale(j);
  }
  const Mat G = Zs.transpose() * Zs;
  Eigen::SelfAdjointEigenSolver<Mat> eig(G);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  const double cond = lmin > 0 ? std::sqrt(lmax / lmin) : kInf;
  if (!(cond <= opt.max_condition))
    throw InputError(what + ": error: ill-conditioned regression (condition number " +
                     fmt_double(cond) + " > " + fmt_double(opt.max_condition) +
                     "): the state components are nearly collinear, the data do not "
                     "determine the gain");
  Eigen::ColPivHouseholderQR<Mat> qr(Zs);
  const Mat B = qr.solve(Uc);  // nz x nu, Uc ~ Zs B
  GainFit g;
  g.K = -(scale.cwiseInverse().asDiagonal() * B).transpose();
  for (int j = 0; j < m; ++j)
    g.c_segments.push_back(u_means.row(j).transpose() + g.K * z_means.row(j).transpose());
  g.c = g.c_segments.front();
  const Mat E = Uc - Zs * B;
  const double un = u.norm();
  g.residual = un > 0 ? E.norm() / un : 0.0;
  g.condition = cond;
  const double dof_left = std::max<double>(1.0, static_cast<double>(N - nz - m));
  const Mat Su = E.transpose() * E / dof_left;  // nu x nu
  const Mat Ginv = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                   eig.eigenvectors().transpose();
  // vec(K) column-major: K(i, j) at i + nu * j; K(i, j) = -B(j, i) / scale(j).
  g.cov_vecK.resize(nu * nz, nu * nz);
  for (int j = 0; j < nz; ++j)
    for (int i = 0; i < nu; ++i)
      for (int l = 0; l < nz; ++l)
        for (int k = 0; k < nu; ++k)
          g.cov_vecK(i + nu * j, k + nu * l) = Su(i, k) * Ginv(j, l) / (scale(j) * scale(l));
  return g;
}

// ---------------------------------------------------------------------------------------------
// (b) the inverse problem
namespace {

// Unknowns x = [diag Q (ns), upper(R) (n(n+1)/2), upper(P) (ns(ns+1)/2)].
struct Layout {
  int n = 0, ns = 0;
  int nq() const { return ns; }
  int nr() const { return n * (n + 1) / 2; }
  int np() const { return ns * (ns + 1) / 2; }
  int size() const { return nq() + nr() + np(); }
};

Mat sym_from(const Vec& x, int off, int dim) {
  Mat S(dim, dim);
  int k = off;
  for (int i = 0; i < dim; ++i)
    for (int j = i; j < dim; ++j) S(i, j) = S(j, i) = x(k++);
  return S;
}

void append_upper(std::vector<double>& out, const Mat& S) {
  for (int i = 0; i < S.rows(); ++i)
    for (int j = i; j < S.cols(); ++j) out.push_back(S(i, j));
}
void append_all(std::vector<double>& out, const Mat& S) {
  for (int j = 0; j < S.cols(); ++j)
    for (int i = 0; i < S.rows(); ++i) out.push_back(S(i, j));
}

Mat or_zero(const Mat& m, int r, int c) { return m.size() == 0 ? Mat::Zero(r, c) : m; }

// The affine optimality conditions of the assumed game, evaluated at x.
struct Conditions {
  const Game& g;
  ControllerType type;
  double alpha;
  Mat K, K_r;
  Layout L;
  Mat F;      // the matrix of the Lyapunov part
  Mat known;  // the state-weight terms that do not depend on the unknowns

  Conditions(const Game& game, ControllerType t, double a, const Mat& Kh, const Mat& Kr)
      : g(game), type(t), alpha(a), K(Kh), K_r(Kr) {
    L.n = game.dof();
    L.ns = game.n_state();
    const int n = L.n, ns = L.ns;
    const Mat Qrh = or_zero(g.w.Qrh, ns, ns);
    F = g.A;
    known = (1 - alpha) * Qrh;
    if (type == ControllerType::ncgt) {
      F = g.A - g.Bh * K - g.Br * K_r;
      known += K_r.transpose() * or_zero(g.w.Rhr, n, n) * K_r;
    } else if (type == ControllerType::cgt) {
      known += alpha * or_zero(g.w.Qhr, ns, ns) + (1 - alpha) * or_zero(g.w.Qrr, ns, ns) -
               (1 - alpha) * K_r.transpose() * g.w.Rr * K_r;
    }
  }

  // Residual blocks and the sum of the Frobenius norms of their terms.
  std::vector<double> eval(const Vec& x, double* term_norms = nullptr) const {
    const Mat Q = x.head(L.nq()).asDiagonal();
    const Mat R = sym_from(x, L.nq(), L.n);
    const Mat P = sym_from(x, L.nq() + L.nr(), L.ns);
    const double cR = type == ControllerType::lqr    ? -1.0
                      : type == ControllerType::ncgt ? 1.0
                                                     : -alpha;
    const double cB = type == ControllerType::cgt ? alpha : 1.0;
    const Mat FP = F.transpose() * P, KRK = K.transpose() * R * K, BP = g.Bh.transpose() * P;
    const Mat E1 = FP + FP.transpose() + cR * KRK + alpha * Q + known;
    const Mat E2 = BP - cB * R * K;
    std::vector<double> out;
    append_upper(out, E1);
    append_all(out, E2);
    double norms = 2 * FP.norm() + std::abs(cR) * KRK.norm() + alpha * Q.norm() + known.norm() +
                   BP.norm() + cB * (R * K).norm();
    if (type == ControllerType::cgt) {
      const Mat BrP = g.Br.transpose() * P, RrKr = (1 - alpha) * g.w.Rr * K_r;
      append_all(out, BrP - RrKr);
      norms += BrP.norm() + RrKr.norm();
    }
    if (term_norms) *term_norms = norms;
    return out;
  }
};

struct LinearSystem {
  Mat G;  // rows: equations, cols: unknowns
  Vec g0;
};

LinearSystem build(const Conditions& c) {
  const int m = c.L.size();
  const Vec zero = Vec::Zero(m);
  std::vector<double> base = c.eval(zero);
  LinearSystem s;
  s.g0 = Eigen::Map<const Vec>(base.data(), static_cast<long>(base.size()));
  s.G.resize(static_cast<long>(base.size()), m);
  for (int j = 0; j < m; ++j) {
    Vec e = zero;
    e(j) = 1;
    std::vector<double> r = c.eval(e);
    s.G.col(j) = Eigen::Map<const Vec>(r.data(), static_cast<long>(r.size())) - s.g0;
  }
  return s;
}

struct Solution {
  Vec x;
  bool normalised = false;
  std::vector<int> zero_q;  // q components held at 0 by the active set
};

// Least squares of G x + g0 = 0 with x_q[0] = 1 (when normalised) and the q components of
// `zero_q` held at 0; rows and columns equilibrated.
Vec solve_with(const LinearSystem& s, const Layout& L, bool normalised,
               const std::vector<int>& zero_q, int* rank, int* n_free) {
  std::vector<int> free;
  for (int j = 0; j < L.size(); ++j) {
    if (normalised && j == 0) continue;
    if (j < L.nq() && std::find(zero_q.begin(), zero_q.end(), j) != zero_q.end()) continue;
    free.push_back(j);
  }
  Vec rhs = -s.g0;
  if (normalised) rhs -= s.G.col(0);
  Mat A(s.G.rows(), static_cast<long>(free.size()));
  for (size_t k = 0; k < free.size(); ++k) A.col(static_cast<long>(k)) = s.G.col(free[k]);
  // Row equilibration: each condition counts in relative terms.
  for (long i = 0; i < A.rows(); ++i) {
    const double rn = A.row(i).norm();
    if (rn > 0) {
      A.row(i) /= rn;
      rhs(i) /= rn;
    }
  }
  Vec cs(A.cols());
  for (long j = 0; j < A.cols(); ++j) {
    cs(j) = A.col(j).norm();
    if (cs(j) > 0) A.col(j) /= cs(j);
  }
  Eigen::ColPivHouseholderQR<Mat> qr(A);
  qr.setThreshold(1e-11);
  *rank = static_cast<int>(qr.rank());
  *n_free = static_cast<int>(A.cols());
  const Vec y = qr.solve(rhs);
  Vec x = Vec::Zero(L.size());
  if (normalised) x(0) = 1;
  for (size_t k = 0; k < free.size(); ++k)
    x(free[k]) =
        cs(static_cast<long>(k)) > 0 ? y(static_cast<long>(k)) / cs(static_cast<long>(k)) : 0.0;
  return x;
}

const char* game_name(ControllerType t) { return to_string(t); }

Solution solve_weights_system(const LinearSystem& s, const Layout& L, ControllerType type,
                              std::vector<int> zero_q, bool fixed_active_set) {
  Solution sol;
  sol.normalised = s.g0.cwiseAbs().maxCoeff() == 0.0;
  while (true) {
    int rank = 0, n_free = 0;
    sol.x = solve_with(s, L, sol.normalised, zero_q, &rank, &n_free);
    if (rank < n_free)
      throw RunError(std::string("the ") + game_name(type) +
                     " optimality conditions do not determine the weights (rank " +
                     std::to_string(rank) + " of " + std::to_string(n_free) + " unknowns)");
    if (fixed_active_set) break;
    // Active set for diag Qhh >= 0: hold the most negative at 0 and solve again.
    int worst = -1;
    double worst_val = 0;
    for (int j = 0; j < L.nq(); ++j)
      if (sol.x(j) < worst_val) {
        worst_val = sol.x(j);
        worst = j;
      }
    if (worst < 0) break;
    zero_q.push_back(worst);
  }
  sol.zero_q = zero_q;
  return sol;
}

Vec weights_vector(const Vec& x, const Layout& L) { return x.head(L.nq() + L.nr()); }

}  // namespace

WeightFit fit_weights(const Game& game, ControllerType type, double alpha, const Mat& K_h,
                      const Mat& K_r) {
  const int n = game.dof(), ns = game.n_state();
  if (K_h.rows() != n || K_h.cols() != ns)
    throw RunError("fit_weights: K_h must be " + std::to_string(n) + "x" + std::to_string(ns));
  if (type != ControllerType::lqr && (K_r.rows() != n || K_r.cols() != ns))
    throw RunError("fit_weights: the robot gain K_r must be " + std::to_string(n) + "x" +
                   std::to_string(ns));
  if (!(alpha > 0 && alpha < 1)) throw RunError("fit_weights: alpha must be in (0, 1)");
  const Conditions c(game, type, alpha, K_h, type == ControllerType::lqr ? Mat() : K_r);
  const LinearSystem s = build(c);
  const Solution sol = solve_weights_system(s, c.L, type, {}, false);
  WeightFit w;
  w.normalised = sol.normalised;
  w.Qhh = sol.x.head(c.L.nq()).asDiagonal();
  w.Rh = sym_from(sol.x, c.L.nq(), n);
  double terms = 0;
  const std::vector<double> r = c.eval(sol.x, &terms);
  w.residual =
      terms > 0 ? Eigen::Map<const Vec>(r.data(), static_cast<long>(r.size())).norm() / terms : 0.0;
  Eigen::SelfAdjointEigenSolver<Mat> er(w.Rh);
  if (!(er.eigenvalues().minCoeff() > 0))
    throw RunError(std::string("no positive definite R_h makes this gain optimal in the ") +
                   game_name(type) + " game (smallest eigenvalue of the least-squares R_h: " +
                   fmt_double(er.eigenvalues().minCoeff()) + ")");
  if (!w.Qhh.allFinite() || !w.Rh.allFinite())
    throw RunError("the inverse problem produced non-finite weights");
  return w;
}

namespace {

// Standard errors by the delta method (see ioc.h).
void standard_errors(const Game& game, ControllerType type, double alpha, const GainFit& gh,
                     const Mat& K_r, double step, IocFit& fit) {
  const Conditions c0(game, type, alpha, gh.K, K_r);
  const Layout L = c0.L;
  const int nk = static_cast<int>(gh.K.size());
  const int nw = L.nq() + L.nr();
  Mat J(nw, nk);
  const double kscale = gh.K.cwiseAbs().maxCoeff();
  for (int k = 0; k < nk; ++k) {
    Mat Kp = gh.K, Km = gh.K;
    const double h = step * std::max(std::abs(gh.K(k)), 1e-3 * kscale);
    Kp(k) += h;  // column-major linear index, the order of cov_vecK
    Km(k) -= h;
    const Conditions cp(game, type, alpha, Kp, K_r), cm(game, type, alpha, Km, K_r);
    // Without the sign constraints: a weight held at 0 by the active set still reports how
    // well the data determine it.
    const Vec xp = solve_weights_system(build(cp), L, type, {}, true).x;
    const Vec xm = solve_weights_system(build(cm), L, type, {}, true).x;
    J.col(k) = (weights_vector(xp, L) - weights_vector(xm, L)) / (2 * h);
  }
  const Mat cov = J * gh.cov_vecK * J.transpose();
  const Vec se = cov.diagonal().cwiseMax(0.0).cwiseSqrt();
  fit.Qhh_std_error = se.head(L.nq()).asDiagonal();
  fit.Rh_std_error = sym_from(se, L.nq(), L.n);
}

}  // namespace

IocFit fit_ioc(const IocData& data, const Game& game, ControllerType type, double alpha,
               const IocOptions& opt) {
  const int n = game.dof(), ns = game.n_state();
  if (data.dof != n)
    throw InputError(data.source + ": error: the data have " + std::to_string(data.dof) +
                     " DOF, the scenario " + std::to_string(n));
  if (!(alpha > 0 && alpha < 1))
    throw InputError("ioc: error: alpha must be in (0, 1) (got " + fmt_double(alpha) + ")");
  IocFit fit;
  fit.game = type;
  fit.alpha = alpha;
  fit.samples = data.rows();
  // Rows at or after a set-point change time start a new segment (the loop's rule: the first
  // sample at or after t is under the new target).
  std::vector<long> starts;
  for (double tc : opt.setpoint_changes) {
    const double tol = 1e-9 * std::max(1.0, std::abs(tc));
    long r = 0;
    while (r < data.rows() && data.t(r) < tc - tol) ++r;
    if (r == 0 || r >= data.rows() || (!starts.empty() && r <= starts.back()))
      throw InputError(data.source + ": error: the set-point change at t = " + fmt_double(tc) +
                       " s has no rows of its own in the data (t from " + fmt_double(data.t(0)) +
                       " to " + fmt_double(data.t(data.rows() - 1)) + " s)");
    starts.push_back(r);
  }
  const GainFit gh = fit_gain(data.z, data.u_h, opt, data.source + " (uh_*)", starts);
  fit.gain = gh.K;
  fit.gain_residual = gh.residual;
  fit.condition = gh.condition;
  // s = [K_x^-1 c; 0]: the set-point's velocity components are 0.
  const Mat Kx = gh.K.leftCols(n);
  Eigen::JacobiSVD<Mat> svd(Kx, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec sv = svd.singularValues();
  if (!(sv.minCoeff() > 1e-12 * std::max(sv.maxCoeff(), 1e-300)))
    throw RunError(
        "the position block of the fitted gain is singular: the human's set-point "
        "is not determined by the data");
  fit.setpoint = Vec::Zero(ns);
  fit.setpoint.head(n) = svd.solve(gh.c);
  for (size_t j = 1; j < gh.c_segments.size(); ++j) {
    Vec s = Vec::Zero(ns);
    s.head(n) = svd.solve(gh.c_segments[j]);
    fit.setpoint_schedule.emplace_back(opt.setpoint_changes[j - 1], s);
  }

  if (type != ControllerType::lqr) {
    if (opt.K_r.size() != 0) {
      fit.K_r = opt.K_r;
      fit.K_r_source = "given";
    } else if (data.u_r.cols() == n) {
      fit.K_r = fit_gain(data.z, data.u_r, opt, data.source + " (ur_*)", starts).K;
      fit.K_r_source = "data";
    } else {
      const ControllerGains robot = solve_controller(game, type, alpha);
      if (!robot.ok())
        throw RunError(std::string("the robot's ") + to_string(type) +
                       " controller of the scenario cannot be solved: " + robot.message);
      fit.K_r = robot.K_r;
      fit.K_r_source = "scenario";
    }
  }
  const WeightFit w = fit_weights(game, type, alpha, gh.K, fit.K_r);
  fit.Qhh = w.Qhh;
  fit.Rh = w.Rh;
  fit.weight_residual = w.residual;
  fit.normalised = w.normalised;
  standard_errors(game, type, alpha, gh, fit.K_r, opt.fd_step, fit);

  // Forward check: the game solved with the fitted weights against the fitted gain.
  Game fitted = game;
  fitted.w.Qhh = fit.Qhh;
  fitted.w.Rh = fit.Rh;
  const ControllerGains again = solve_controller(fitted, type, alpha);
  fit.reproduced_gain_error = again.ok() ? (again.K_h - gh.K).norm() / gh.K.norm() : kInf;
  return fit;
}

std::string identifiability_problem(const IocFit& fit) {
  constexpr double kMaxGainError = 0.05, kMaxCondition = 1e6;
  std::string why;
  if (!(fit.reproduced_gain_error <= kMaxGainError) && fit.reproduced_gain_error != -1)
    why = "the fitted weights reproduce the gain only to " +
          fmt_short(100 * fit.reproduced_gain_error) + " % (expected at most 5 %)";
  if (!(fit.condition <= kMaxCondition))
    why += std::string(why.empty() ? "" : "; ") + "the regression's condition number is " +
           fmt_short(fit.condition) +
           " (expected at most 1e6: the data cannot tell every gain apart)";
  return why;
}

}  // namespace phrisim
