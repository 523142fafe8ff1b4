#include "controllers/costs.h"

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>
#include <stdexcept>

namespace phrisim {
namespace {

Mat or_zero(const Mat& M, Eigen::Index n) { return M.size() == 0 ? Mat::Zero(n, n) : M; }

double quad(const Mat& Q, const Vec& x) { return x.dot(Q * x); }

}  // namespace

double cost_rate_h(const Game& g, const Vec& z, const Vec& u_h) {
  const auto ns = z.size();
  const Vec eh = z - g.ref_h, er = z - g.ref_r;
  return quad(or_zero(g.w.Qhh, ns), eh) + quad(or_zero(g.w.Qhr, ns), er) + quad(g.w.Rh, u_h);
}

double cost_rate_r(const Game& g, const Vec& z, const Vec& u_r) {
  const auto ns = z.size();
  const Vec eh = z - g.ref_h, er = z - g.ref_r;
  return quad(or_zero(g.w.Qrh, ns), eh) + quad(or_zero(g.w.Qrr, ns), er) + quad(g.w.Rr, u_r);
}

// Van Loan (1978): exp([[-F', S], [0, F]] t) = [[E11, E12], [0, E22]] with E22 = e^{Ft} and
// E12 = int_0^t e^{-F'(t-s)} S e^{Fs} ds, so E22' E12 = int_0^t e^{F's} S e^{Fs} ds.
// For long horizons E12 grows like e^{-F't} while E22 shrinks, and the product loses digits, so
// the exponential is taken over t = h / 2^k with ||F t||_1 <= 1/2 and the horizon is doubled k
// times: W(2t) = W(t) + e^{F't} W(t) e^{Ft} (each a sum of well-scaled terms).
Mat quadratic_integral(const Mat& F, const Mat& S, double h) {
  const auto n = F.rows();
  if (F.cols() != n || S.rows() != n || S.cols() != n)
    throw std::invalid_argument("quadratic_integral: F and S must be square of the same size");
  if (!(h >= 0) || !std::isfinite(h))
    throw std::invalid_argument("quadratic_integral: h must be finite and >= 0");
  if (!F.allFinite() || !S.allFinite())
    throw std::invalid_argument("quadratic_integral: non-finite entries");
  const double size = F.cwiseAbs().colwise().sum().maxCoeff() * h;
  const int k = size > 0.5 ? static_cast<int>(std::ceil(std::log2(size / 0.5))) : 0;
  const double t = std::ldexp(h, -k);
  Mat C = Mat::Zero(2 * n, 2 * n);
  C.topLeftCorner(n, n) = -F.transpose() * t;
  C.topRightCorner(n, n) = S * t;
  C.bottomRightCorner(n, n) = F * t;
  const Mat E = C.exp();
  Mat Phi = E.bottomRightCorner(n, n);
  Mat W = Phi.transpose() * E.topRightCorner(n, n);
  for (int i = 0; i < k; ++i) {
    W += Phi.transpose() * W * Phi;
    Phi = (Phi * Phi).eval();
  }
  return 0.5 * (W + W.transpose());
}

}  // namespace phrisim
