#include "controllers/care.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/numfmt.h"
#include "controllers/fortran.h"
#include "controllers/small_gemm.h"

namespace phrisim {
namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
// Symmetry and semi-definiteness are checked relative to the matrix norm: hand-written weights
// are exactly symmetric, computed ones (Q + K'RK) to rounding.
constexpr double kSymmetryTol = 1e-10;

// In place, exactly symmetric (0.5 * (P + P') assigned to P itself would alias).
void symmetrize(Mat& P) {
  for (Eigen::Index j = 0; j < P.cols(); ++j)
    for (Eigen::Index i = j + 1; i < P.rows(); ++i) P(i, j) = P(j, i) = 0.5 * (P(i, j) + P(j, i));
}

bool symmetric(const Mat& M) { return (M - M.transpose()).norm() <= kSymmetryTol * M.norm(); }

bool llt_ok(const Mat& R) {
  return Eigen::LLT<Mat>(0.5 * (R + R.transpose())).info() == Eigen::Success;
}

// Sufficient for validate's test (smallest eigenvalue >= -kSymmetryTol max |eigenvalue|) at a
// fraction of an eigensolver's cost: a Cholesky factor of Qs + s I with s = kSymmetryTol times a
// lower bound of max |eigenvalue| (the largest |diagonal entry|, ||Qs||_F / sqrt(n)) exists only
// when no eigenvalue is below -s. When it fails, the eigenvalues decide.
bool psd_by_cholesky(const Mat& Qs) {
  const double lower =
      std::max(Qs.diagonal().cwiseAbs().maxCoeff(), Qs.norm() / std::sqrt(double(Qs.rows())));
  Mat S = Qs;
  S.diagonal().array() += kSymmetryTol * lower;
  return lower > 0 && Eigen::LLT<Mat>(S).info() == Eigen::Success;
}

// An empty string when the inputs are acceptable, else what is wrong, naming the matrix.
std::string validate(const Mat& A, const Mat& B, const Mat& Q, const Mat& R) {
  const auto n = A.rows();
  if (n < 1 || A.cols() != n) return "A must be square and non-empty (got " + dims(A) + ")";
  if (B.rows() != n || B.cols() < 1)
    return "B must have " + std::to_string(n) + " rows and at least one column (got " + dims(B) +
           ")";
  const auto m = B.cols();
  if (Q.rows() != n || Q.cols() != n)
    return "Q must be " + std::to_string(n) + "x" + std::to_string(n) + " (got " + dims(Q) + ")";
  if (R.rows() != m || R.cols() != m)
    return "R must be " + std::to_string(m) + "x" + std::to_string(m) + " (got " + dims(R) + ")";
  if (!A.allFinite()) return "A has non-finite entries";
  if (!B.allFinite()) return "B has non-finite entries";
  if (!Q.allFinite()) return "Q has non-finite entries";
  if (!R.allFinite()) return "R has non-finite entries";
  if (!symmetric(Q)) return "Q must be symmetric";
  if (!symmetric(R)) return "R must be symmetric";
  const Mat Qs = 0.5 * (Q + Q.transpose());
  if (psd_by_cholesky(Qs)) return llt_ok(R) ? std::string() : "R must be positive definite";
  const Eigen::SelfAdjointEigenSolver<Mat> eq(Qs, Eigen::EigenvaluesOnly);
  const double qmax = eq.eigenvalues().cwiseAbs().maxCoeff();
  if (eq.eigenvalues().minCoeff() < -kSymmetryTol * qmax)
    return "Q must be positive semi-definite (smallest eigenvalue " +
           fmt_short(eq.eigenvalues().minCoeff()) + ")";
  if (!llt_ok(R)) return "R must be positive definite";
  return {};
}

double max_real_part(const Mat& M);

// Cheap certificate that M is Hurwitz: the Cayley transform C = (M - cI)^-1 (M + cI) has its
// eigenvalues in the unit disc exactly when M's are in the open left half plane, and
// ||C^(2^k)|| < 1/2 proves it. Inconclusive after a few squarings: eigenvalues decide.
bool certainly_hurwitz(const Mat& M) {
  const auto n = M.rows();
  const double c = M.cwiseAbs().colwise().sum().maxCoeff();
  if (!(c > 0)) return false;
  const Mat I = Mat::Identity(n, n);
  Mat C;
  if (small_kernels_apply(n)) {
    C = M + c * I;
    Mat Mc = M - c * I;
    if (!small_solve_in_place(Mc, C)) return false;
  } else {
    const Eigen::PartialPivLU<Mat> lu(M - c * I);
    C = lu.solve(M + c * I);
  }
  Mat C2;
  for (int k = 0; k < 8; ++k) {
    if (C.cwiseAbs().colwise().sum().maxCoeff() < 0.5) return true;
    small_product(C, C, C2);
    C.swap(C2);
  }
  return false;
}

double max_real_part(const Mat& M) {
  const Eigen::EigenSolver<Mat> es(M, /*computeEigenvectors=*/false);
  if (es.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return es.eigenvalues().real().maxCoeff();
}

// Relative residual of 0 = A'P + PA - PGP + Q (definition in care.h) and the residual matrix.
double residual_g(const Mat& A, const Mat& G, const Mat& Q, const Mat& P, Mat* res = nullptr) {
  Mat AtP, PG, PGP;
  small_product(A.transpose(), P, AtP);
  const Mat PA = AtP.transpose();  // P symmetric
  small_product(P, G, PG);
  small_product(PG, P, PGP);
  Mat Rm = AtP + PA - PGP + Q;
  const double num_norm = Rm.norm();
  const double den = AtP.norm() + PA.norm() + PGP.norm() + Q.norm();
  if (res) *res = std::move(Rm);
  if (!std::isfinite(num_norm)) return std::numeric_limits<double>::infinity();
  if (den == 0) return num_norm == 0 ? 0.0 : std::numeric_limits<double>::infinity();
  return num_norm / den;
}

// Bartels-Stewart for A'X + XA = C: real Schur A = U T U' (LAPACK dgees), the quasi-triangular
// T'Y + YT = U'CU by dtrsyl, X = U Y U'. Returns false (with why) when the equation is singular.
bool lyapunov_solve(const Mat& A, const Mat& C, Mat& X, std::string* why) {
  const int n = static_cast<int>(A.rows());
  Mat T = A;
  Mat U(n, n);
  std::vector<double> wr(n), wi(n), work(std::max(1, 4 * n));
  const int lwork = static_cast<int>(work.size());
  int sdim = 0, info = 0;
  lapack_logical bwork_dummy[1] = {0};
  LAPACK_dgees("V", "N", nullptr, &n, T.data(), &n, &sdim, wr.data(), wi.data(), U.data(), &n,
               work.data(), &lwork, bwork_dummy, &info);
  if (info != 0) {
    if (why)
      *why =
          "real Schur form of the Lyapunov matrix failed (dgees info " + std::to_string(info) + ")";
    return false;
  }
  Mat Y = U.transpose() * C * U;
  const int isgn = 1;
  double scale = 1.0;
  LAPACK_dtrsyl("T", "N", &isgn, &n, &n, T.data(), &n, T.data(), &n, Y.data(), &n, &scale, &info);
  if (info != 0 || !(scale > 0)) {
    if (why)
      *why = info == 1 ? "Lyapunov equation singular: A and -A have (nearly) common eigenvalues"
                       : "dtrsyl failed (info " + std::to_string(info) + ")";
    return false;
  }
  X = U * Y * U.transpose();
  if (scale != 1.0) X /= scale;
  symmetrize(X);
  return X.allFinite();
}

lapack_logical select_stable(const double* wr, const double* /*wi*/) { return *wr < 0.0; }

// The data every path shares: G = B R^-1 B' and the Cholesky factor of R.
struct CareProblem {
  const Mat& A;
  const Mat& B;
  Mat Q, R;  // symmetric parts
  Eigen::LLT<Mat> R_llt;
  Mat G;
};

// Componentwise relative residual max_ij |E_ij| / (|A'||P| + |P||A| + |P||G||P| + |Q|)_ij: it
// sees errors in small entries of P that the normwise residual (dominated by the large terms)
// cannot, so refinement is driven by both.
double componentwise_residual(const CareProblem& pb, const Mat& P, const Mat& E) {
  const Mat Pa = P.cwiseAbs();
  Mat AtPa, PaGa, PaGaPa;
  small_product(pb.A.cwiseAbs().transpose(), Pa, AtPa);
  small_product(Pa, pb.G.cwiseAbs(), PaGa);
  small_product(PaGa, Pa, PaGaPa);
  const Mat S = AtPa + AtPa.transpose() + PaGaPa + pb.Q.cwiseAbs();
  double w = 0;
  for (Eigen::Index j = 0; j < S.cols(); ++j)
    for (Eigen::Index i = 0; i < S.rows(); ++i)
      if (S(i, j) > 0) w = std::max(w, std::abs(E(i, j)) / S(i, j));
  return w;
}

// Newton (Kleinman) refinement in correction form: (A - GP)' dP + dP (A - GP) = -Res(P). A step
// is kept when it lowers the residual (normwise, or componentwise without raising the normwise
// one); returns the number of steps kept.
int newton_refine(const CareProblem& pb, Mat& P, double& residual, const CareOptions& opt) {
  int steps = 0;
  Mat Rm;
  residual = residual_g(pb.A, pb.G, pb.Q, P, &Rm);
  double cw = componentwise_residual(pb, P, Rm);
  const double cw_target = 100 * opt.refine_below;
  for (int k = 0; k < opt.newton_steps && (residual > opt.refine_below || cw > cw_target); ++k) {
    const Mat Ac = pb.A - pb.G * P;
    Mat dP;
    if (!lyapunov_solve(Ac, -Rm, dP, nullptr)) break;
    const Mat Pn = P + dP;
    Mat Rn;
    const double rn = residual_g(pb.A, pb.G, pb.Q, Pn, &Rn);
    const double cwn = componentwise_residual(pb, Pn, Rn);
    if (!(rn < residual || (cwn < cw && rn <= 2 * residual + 1e-16))) break;
    P = Pn;
    residual = rn;
    cw = cwn;
    Rm = std::move(Rn);
    ++steps;
  }
  return steps;
}

// K, residual, stabilising and status from a candidate P.
void finish(const CareProblem& pb, CareResult& r, const CareOptions& opt) {
  symmetrize(r.P);
  if (!r.P.allFinite()) {
    r.status = SolveStatus::not_stabilising;
    r.message = r.method + ": non-finite solution";
    r.stabilising = false;
    return;
  }
  r.K = pb.R_llt.solve(pb.B.transpose() * r.P);
  r.residual = residual_g(pb.A, pb.G, pb.Q, r.P);
  const Mat Acl = pb.A - pb.B * r.K;
  const bool certified = certainly_hurwitz(Acl);
  const double re = certified ? 0.0 : max_real_part(Acl);
  r.stabilising = certified || re < -1e3 * kEps * Acl.norm();
  if (!r.stabilising) {
    r.status = SolveStatus::not_stabilising;
    // The margin scales with ||A - B K||: an eigenvalue within rounding of the axis does not count.
    r.message = r.method + ": A - B K has an eigenvalue with real part " + fmt_short(re) +
                " (not left of -1e3 eps ||A - B K|| = " + fmt_short(-1e3 * kEps * Acl.norm()) +
                "): (A, B) is not stabilisable, (Q, A) not detectable, or the problem is too "
                "badly scaled";
  } else if (!(r.residual <= opt.residual_tol)) {
    r.status = SolveStatus::inaccurate;
    r.message = r.method + ": relative residual " + fmt_short(r.residual) + " above tolerance " +
                fmt_short(opt.residual_tol);
  } else {
    r.status = SolveStatus::ok;
    r.message.clear();
  }
}

CareResult failed(const std::string& method, SolveStatus s, const std::string& why) {
  CareResult r;
  r.method = method;
  r.status = s;
  r.message = method + ": " + why;
  return r;
}

void refine_and_finish(const CareProblem& pb, CareResult& r, const CareOptions& opt) {
  symmetrize(r.P);
  if (r.P.allFinite() && opt.newton_steps > 0) {
    double res = 0;
    if (newton_refine(pb, r.P, res, opt) > 0) r.method += "+newton";
  }
  finish(pb, r, opt);
}

// Symplectic balancing diag(D, D^-1) of the Hamiltonian [[A, -G], [-Q, -A']] (keeps it
// Hamiltonian). The similarity scales column i and row n+i of H (entries of A(:,i), Q(:,i)) by
// d_i and row i and column n+i (entries of A(i,:), G(i,:)) by 1/d_i; Osborne-style sweeps
// equalise the two 1-norms, d_i rounded to a power of two so the scaling is exact (LAPACK's
// dgebal does not keep the structure and was 10 % of a 12-state solve). The balanced problem
// is (D^-1 A D, D^-1 G D^-1, D Q D) with solution D P D.
Vec symplectic_balance(const CareProblem& pb) {
  const auto n = pb.A.rows();
  Vec d = Vec::Ones(n);
  for (int sweep = 0; sweep < 4; ++sweep) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      double grow = 0, shrink = 0;  // scale with d_i and with 1 / d_i
      for (Eigen::Index k = 0; k < n; ++k) {
        if (k != i) {
          grow += std::abs(pb.A(k, i)) * d(i) / d(k);
          shrink += std::abs(pb.A(i, k)) * d(k) / d(i);
        }
        grow += std::abs(pb.Q(k, i)) * d(i) * d(k);
        shrink += std::abs(pb.G(i, k)) / (d(i) * d(k));
      }
      if (!(grow > 0 && shrink > 0)) continue;
      const double e = std::round(0.25 * std::log2(shrink / grow));  // d_i^2 change, halved
      if (e != 0 && std::isfinite(e)) {
        d(i) *= std::exp2(std::clamp(e, -20.0, 20.0));
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

enum class Doubling { converged, ill_conditioned, no_convergence };

// The doubling below on the AVX2/FMA kernels (small_kernels_apply): each step's solve with
// I + G_k H_k is one Gauss-Jordan pass over [I + G_k H_k | E_k G_k] instead of an LU, an
// inverse and a product, and nothing is allocated inside the loop. Same iteration, same stopping
// rule; rounding differs in the last bits.
Doubling doubling_kernel(const Mat& A, const Mat& G, const Mat& Q, double gamma, Mat& Hk) {
  const auto n = A.rows();
  Mat Ag = A;
  Ag.diagonal().array() -= gamma;
  Mat X(n, 2 * n);  // [A_g^-1, A_g^-1 G]
  X.leftCols(n).setIdentity();
  X.rightCols(n) = G;
  Mat M = Ag;
  if (!small_solve_in_place(M, X)) return Doubling::ill_conditioned;
  Mat W;
  small_product(Q, X.rightCols(n), W);
  W += Ag.transpose();  // A_g' + Q A_g^-1 G
  const double w1 = W.cwiseAbs().colwise().sum().maxCoeff();
  Mat Wi = Mat::Identity(n, n);
  if (!small_solve_in_place(W, Wi)) return Doubling::ill_conditioned;
  // The exact 1-norm reciprocal condition number (Eigen's rcond estimates the same).
  if (!(1.0 / (w1 * Wi.cwiseAbs().colwise().sum().maxCoeff()) > 1e3 * kEps))
    return Doubling::ill_conditioned;
  Mat E = 2 * gamma * Wi.transpose();
  E.diagonal().array() += 1.0;
  Mat Gk, QA;
  small_product(X.rightCols(n), Wi, Gk);
  Gk *= 2 * gamma;  // G_0 = 2 gamma A_g^-1 G W^-1
  small_product(Q, X.leftCols(n), QA);
  small_product(Wi, QA, Hk);
  Hk *= 2 * gamma;  // H_0 = 2 gamma W^-1 Q A_g^-1
  constexpr int kMaxDoublings = 60;
  Mat S(n, 2 * n), Et(n, n), EtH(n, n), dH(n, n), Y(n, n), dG(n, n), E_next(n, n);
  for (int k = 0; k < kMaxDoublings; ++k) {
    small_product(Gk, Hk, M);
    M.diagonal().array() += 1.0;  // I + G_k H_k
    S.leftCols(n) = E;
    S.rightCols(n) = Gk;
    if (!small_solve_in_place(M, S)) return Doubling::no_convergence;  // (I + G H)^-1 [E, G]
    Et = E.transpose();
    small_product(Et, Hk, EtH);
    small_product(EtH, S.leftCols(n), dH);  // E' H (I + G H)^-1 E
    small_product(E, S.rightCols(n), Y);
    small_product(Y, Et, dG);  // E (I + G H)^-1 G E'
    small_product(E, S.leftCols(n), E_next);
    Gk += dG;
    Hk += dH;
    E.swap(E_next);
    const double hn = Hk.norm();
    if (!std::isfinite(hn)) return Doubling::no_convergence;
    const double e1 = E.cwiseAbs().colwise().sum().maxCoeff();
    if (dH.norm() <= 1e-15 * hn || e1 * e1 <= 1e-17) return Doubling::converged;
  }
  return Doubling::no_convergence;
}

// Structure-preserving doubling (Chu, Fan, Lin 2005): the Cayley transform with shift gamma
// maps the Hamiltonian's stable eigenvalues into the unit disc; doubling squares them each step,
// so H_k -> P quadratically with only n x n products and one n x n LU per step (no 2n x 2n
// Schur form). gamma > max Re eig(A) keeps A - gamma I and W invertible.
CareResult sda(const CareProblem& pb, const CareOptions& opt) {
  const auto n = pb.A.rows();
  const Mat I = Mat::Identity(n, n);
  // Work on the balanced problem (badly scaled states otherwise cost digits in small entries).
  const Vec d = symplectic_balance(pb);
  const Vec di = d.cwiseInverse();
  const Mat A = di.asDiagonal() * pb.A * d.asDiagonal();
  const Mat G = di.asDiagonal() * pb.G * di.asDiagonal();
  const Mat Q = d.asDiagonal() * pb.Q * d.asDiagonal();
  const double a1 = A.cwiseAbs().colwise().sum().maxCoeff();
  double gamma = std::max(1.25 * a1, std::sqrt(G.norm() * Q.norm()));
  if (!(gamma > 0)) gamma = 1.0;
  const std::string method = "sda";
  if (small_kernels_apply(n)) {
    Mat Hk;
    switch (doubling_kernel(A, G, Q, gamma, Hk)) {
      case Doubling::ill_conditioned:
        return failed(method, SolveStatus::no_convergence, "ill-conditioned initial pencil");
      case Doubling::no_convergence:
        return failed(method, SolveStatus::no_convergence,
                      "doubling did not converge (eigenvalues close to the imaginary axis?)");
      case Doubling::converged:
        break;
    }
    CareResult r;
    r.method = method;
    r.P = di.asDiagonal() * Hk * di.asDiagonal();
    refine_and_finish(pb, r, opt);
    return r;
  }
  const Mat Agi = (A - gamma * I).partialPivLu().inverse();  // A_g^-1
  const Mat Agi_G = Agi * G;
  const Mat W = (A - gamma * I).transpose() + Q * Agi_G;  // A_g' + Q A_g^-1 G
  const Eigen::PartialPivLU<Mat> W_lu(W);
  if (!(W_lu.rcond() > 1e3 * kEps))
    return failed(method, SolveStatus::no_convergence, "ill-conditioned initial pencil");
  const Mat Wi = W_lu.inverse();
  Mat E = I + 2 * gamma * Wi.transpose();
  Mat Gk = 2 * gamma * Agi_G * Wi;    // G_0 = 2 gamma A_g^-1 G W^-1
  Mat Hk = 2 * gamma * Wi * Q * Agi;  // H_0 = 2 gamma W^-1 Q A_g^-1
  constexpr int kMaxDoublings = 60;
  bool converged = false;
  // The products go through small_product (an AVX2/FMA kernel where the CPU has one); the
  // buffers (the LU's too) are reused across steps: the same arithmetic, fewer allocations.
  Mat EG(n, 2 * n), M, Mi(n, n), Mi_EG, Et, EtH, dH, MiG_Et, dG, E_next;
  Eigen::PartialPivLU<Mat> M_lu(n);
  for (int k = 0; k < kMaxDoublings; ++k) {
    small_product(Gk, Hk, M);
    M.diagonal().array() += 1.0;  // I + G_k H_k
    M_lu.compute(M);
    EG << E, Gk;
    Mi = M_lu.inverse();
    small_product(Mi, EG, Mi_EG);  // (I + G_k H_k)^-1 [E_k, G_k]
    const auto Mi_E = Mi_EG.leftCols(n);
    const auto Mi_G = Mi_EG.rightCols(n);
    Et = E.transpose();
    small_product(Et, Hk, EtH);
    small_product(EtH, Mi_E, dH);  // E' H (I + G H)^-1 E
    small_product(Mi_G, Et, MiG_Et);
    small_product(E, MiG_Et, dG);  // E (I + G H)^-1 G E'
    small_product(E, Mi_E, E_next);
    Gk += dG;
    Hk += dH;
    E.swap(E_next);
    if (!Hk.allFinite()) break;
    // Quadratic convergence: the next update is O(||E_{k+1}||^2) relative, so stop once that
    // is below rounding, or when this update already was.
    const double e1 = E.cwiseAbs().colwise().sum().maxCoeff();
    if (dH.norm() <= 1e-15 * Hk.norm() || e1 * e1 <= 1e-17) {
      converged = true;
      break;
    }
  }
  if (!converged)
    return failed(method, SolveStatus::no_convergence,
                  "doubling did not converge (eigenvalues close to the imaginary axis?)");
  CareResult r;
  r.method = method;
  r.P = di.asDiagonal() * Hk * di.asDiagonal();
  refine_and_finish(pb, r, opt);
  return r;
}

// Ordered real Schur form of the (balanced, scaled) Hamiltonian [[A, -G], [-Q, -A']]: the
// stable invariant subspace span [U11; U21] gives P = U21 U11^-1.
CareResult schur_newton(const CareProblem& pb, const CareOptions& opt) {
  const int n = static_cast<int>(pb.A.rows());
  const int n2 = 2 * n;
  Mat H(n2, n2);
  H << pb.A, -pb.G, -pb.Q, -pb.A.transpose();

  const Vec d = symplectic_balance(pb);
  // Norm scaling of the two off-diagonal blocks: solve for P/sigma with G*sigma and Q/sigma.
  Mat Gb = d.cwiseInverse().asDiagonal() * pb.G * d.cwiseInverse().asDiagonal();
  Mat Qb = d.asDiagonal() * pb.Q * d.asDiagonal();
  const double gn = Gb.norm(), qn = Qb.norm();
  const double sigma = (gn > 0 && qn > 0) ? std::sqrt(qn / gn) : 1.0;
  H.topLeftCorner(n, n) = d.cwiseInverse().asDiagonal() * pb.A * d.asDiagonal();
  H.topRightCorner(n, n) = -sigma * Gb;
  H.bottomLeftCorner(n, n) = -(1.0 / sigma) * Qb;
  H.bottomRightCorner(n, n) = -H.topLeftCorner(n, n).transpose();

  Mat U(n2, n2);
  std::vector<double> wr(n2), wi(n2), work(std::max(1, 8 * n2));
  std::vector<lapack_logical> bwork(n2);
  const int lwork = static_cast<int>(work.size());
  int sdim = 0, info = 0;
  LAPACK_dgees("V", "S", select_stable, &n2, H.data(), &n2, &sdim, wr.data(), wi.data(), U.data(),
               &n2, work.data(), &lwork, bwork.data(), &info);
  const std::string method = "schur+newton";
  if (info != 0 && info <= n2)
    return failed(method, SolveStatus::no_convergence, "QR algorithm on the Hamiltonian failed");
  if (info != 0)
    return failed(method, SolveStatus::not_stabilising,
                  "reordering the Hamiltonian's Schur form failed (eigenvalues too close to the "
                  "imaginary axis)");
  if (sdim != n)
    return failed(method, SolveStatus::not_stabilising,
                  "the Hamiltonian has " + std::to_string(sdim) +
                      " stable eigenvalues instead of " + std::to_string(n) +
                      " (eigenvalues on the imaginary axis: (A, B) not stabilisable or (Q, A) not "
                      "detectable)");
  const Eigen::PartialPivLU<Mat> lu(U.topLeftCorner(n, n).transpose());
  const double rcond = lu.rcond();
  if (!(rcond > 10 * n * kEps))
    return failed(method, SolveStatus::not_stabilising,
                  "the stable invariant subspace is not a graph (U11 singular, rcond " +
                      fmt_short(rcond) + "): (A, B) not stabilisable or (Q, A) not detectable");
  const Mat Phat = lu.solve(U.bottomLeftCorner(n, n).transpose()).transpose();
  CareResult r;
  r.method = "schur";
  r.P = sigma * (d.cwiseInverse().asDiagonal() * Phat * d.cwiseInverse().asDiagonal());
  refine_and_finish(pb, r, opt);
  return r;
}

CareResult slicot_sb02od(const CareProblem& pb, const CareOptions& opt) {
  const int n = static_cast<int>(pb.A.rows());
  const int m = static_cast<int>(pb.B.cols());
  const int p = 0, ldl = 1;
  const int lds = 2 * n + m, ldu = 2 * n;
  Mat A = pb.A, B = pb.B, Q = pb.Q, R = pb.R;
  double L_dummy = 0, rcond = 0, tol = 0;
  Mat X(n, n), S(lds, lds), T(lds, 2 * n), U(ldu, 2 * n);
  std::vector<double> alfar(2 * n), alfai(2 * n), beta(2 * n);
  std::vector<int> iwork(std::max({1, m, 2 * n}));
  const int ldwork = std::max({7 * (2 * n + 1) + 16, 16 * n, 2 * n + m, 3 * m, 64 * lds});
  std::vector<double> dwork(ldwork);
  std::vector<int> bwork(2 * n);
  int info = 0;
  sb02od_("C", "B", "N", "U", "Z", "S", &n, &m, &p, A.data(), &n, B.data(), &n, Q.data(), &n,
          R.data(), &m, &L_dummy, &ldl, &rcond, X.data(), &n, alfar.data(), alfai.data(),
          beta.data(), S.data(), &lds, T.data(), &lds, U.data(), &ldu, &tol, iwork.data(),
          dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  const std::string method = "slicot-sb02od";
  switch (info) {
    case 0:
      break;
    case 1:
      return failed(method, SolveStatus::not_stabilising, "the extended matrix pencil is singular");
    case 2:
      return failed(method, SolveStatus::no_convergence, "the QZ algorithm failed");
    case 3:
    case 4:
      return failed(method, SolveStatus::not_stabilising,
                    "reordering the generalized eigenvalues failed (eigenvalues too close to the "
                    "imaginary axis)");
    case 5:
      return failed(method, SolveStatus::not_stabilising,
                    "the stable deflating subspace does not have dimension n: (A, B) not "
                    "stabilisable or (Q, A) not detectable");
    case 6:
      return failed(method, SolveStatus::not_stabilising,
                    "singular U11 (rcond " + fmt_short(rcond) +
                        "): (A, B) not stabilisable or (Q, A) not detectable");
    default:
      return failed(method, SolveStatus::invalid_input,
                    "SB02OD rejected argument " + std::to_string(-info));
  }
  CareResult r;
  r.method = method;
  r.P = X;
  refine_and_finish(pb, r, opt);
  return r;
}

// Stabilising beats not stabilising; then the smaller residual.
const CareResult& better(const CareResult& a, const CareResult& b) {
  if (a.P.size() == 0) return b;
  if (b.P.size() == 0) return a;
  if (a.stabilising != b.stabilising) return a.stabilising ? a : b;
  return b.residual < a.residual ? b : a;
}

}  // namespace

const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::ok:
      return "ok";
    case SolveStatus::invalid_input:
      return "invalid_input";
    case SolveStatus::not_stabilising:
      return "not_stabilising";
    case SolveStatus::no_convergence:
      return "no_convergence";
    case SolveStatus::inaccurate:
      return "inaccurate";
  }
  return "unknown";
}

bool is_hurwitz(const Mat& A_cl) {
  return A_cl.size() > 0 && A_cl.allFinite() && max_real_part(A_cl) < -1e3 * kEps * A_cl.norm();
}

double care_residual(const Mat& A, const Mat& B, const Mat& Q, const Mat& R, const Mat& P) {
  const Eigen::LLT<Mat> llt(R);
  const Mat W = llt.matrixL().solve(B.transpose());
  return residual_g(A, W.transpose() * W, Q, P);
}

CareResult solve_care(const Mat& A, const Mat& B, const Mat& Q, const Mat& R,
                      const CareOptions& opt) {
  if (const std::string why = validate(A, B, Q, R); !why.empty()) {
    CareResult r;
    r.status = SolveStatus::invalid_input;
    r.message = why;
    return r;
  }
  CareProblem pb{A, B, 0.5 * (Q + Q.transpose()), 0.5 * (R + R.transpose()), {}, {}};
  pb.R_llt.compute(pb.R);
  const Mat W = pb.R_llt.matrixL().solve(B.transpose());  // L^-1 B'
  pb.G = W.transpose() * W;                               // B R^-1 B', symmetric by construction

  switch (opt.method) {
    case CareMethod::schur_newton:
      return schur_newton(pb, opt);
    case CareMethod::slicot:
      return slicot_sb02od(pb, opt);
    case CareMethod::sda:
      return sda(pb, opt);
    case CareMethod::automatic:
      break;
  }
  // Measured order (bench_controllers, test corpus): doubling is 5-20x cheaper than a 2n x 2n
  // Schur form and as accurate when it converges; the Schur path (balanced, Newton-refined) is
  // the robust one; SLICOT last. The first result that is ok wins, else the best of all.
  CareResult attempts[3];
  attempts[0] = sda(pb, opt);
  if (attempts[0].ok()) return attempts[0];
  attempts[1] = schur_newton(pb, opt);
  if (attempts[1].ok()) return attempts[1];
  attempts[2] = slicot_sb02od(pb, opt);
  if (attempts[2].ok()) return attempts[2];
  CareResult best = better(better(attempts[0], attempts[1]), attempts[2]);
  best.message = attempts[0].message + "; " + attempts[1].message + "; " + attempts[2].message;
  return best;
}

LyapunovResult solve_lyapunov(const Mat& A, const Mat& Q) {
  LyapunovResult r;
  auto invalid = [&](const std::string& why) {
    r.message = "solve_lyapunov: " + why;
    return r;
  };
  if (A.rows() != A.cols() || A.rows() < 1)
    return invalid("A must be square and non-empty (got " + dims(A) + ")");
  if (Q.rows() != A.rows() || Q.cols() != A.cols())
    return invalid("Q must be " + dims(A) + " (got " + dims(Q) + ")");
  if (!A.allFinite() || !Q.allFinite()) return invalid("non-finite entries");
  if (!symmetric(Q)) return invalid("Q must be symmetric");
  std::string why;
  const Mat C = -0.5 * (Q + Q.transpose());
  if (!lyapunov_solve(A, C, r.X, &why)) {
    r.X.resize(0, 0);
    r.status = SolveStatus::no_convergence;
    r.message = "solve_lyapunov: " + why;
    return r;
  }
  r.status = SolveStatus::ok;
  return r;
}

}  // namespace phrisim
