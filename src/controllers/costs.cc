#include "controllers/costs.h"

#include <unsupported/Eigen/MatrixFunctions>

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

// Van Loan (1978): exp([[-F', S], [0, F]] h) = [[E11, E12], [0, E22]] with E22 = e^{Fh} and
// E12 = int_0^h e^{-F'(h-s)} S e^{Fs} ds, so E22' E12 = int_0^h e^{F's} S e^{Fs} ds.
Mat quadratic_integral(const Mat& F, const Mat& S, double h) {
  const auto n = F.rows();
  if (F.cols() != n || S.rows() != n || S.cols() != n)
    throw std::invalid_argument("quadratic_integral: F and S must be square of the same size");
  if (!(h >= 0) || !std::isfinite(h))
    throw std::invalid_argument("quadratic_integral: h must be finite and >= 0");
  Mat C = Mat::Zero(2 * n, 2 * n);
  C.topLeftCorner(n, n) = -F.transpose() * h;
  C.topRightCorner(n, n) = S * h;
  C.bottomRightCorner(n, n) = F * h;
  const Mat E = C.exp();
  const Mat W = E.bottomRightCorner(n, n).transpose() * E.topRightCorner(n, n);
  return 0.5 * (W + W.transpose());
}

}  // namespace phrisim
