#include "controllers/game.h"

#include <algorithm>
#include <stdexcept>

#include "common/numfmt.h"

namespace phrisim {
namespace {

void require_size(const Mat& M, Eigen::Index rows, Eigen::Index cols, const std::string& name) {
  if (M.rows() != rows || M.cols() != cols)
    throw std::invalid_argument(name + " must be " + std::to_string(rows) + "x" +
                                std::to_string(cols) + " (got " + dims(M) + ")");
  if (!M.allFinite()) throw std::invalid_argument(name + " has non-finite entries");
}

// Optional weights: empty means zero.
Mat or_zero(const Mat& M, Eigen::Index rows, Eigen::Index cols) {
  return M.size() == 0 ? Mat::Zero(rows, cols) : M;
}

}  // namespace

const char* to_string(ControllerType t) {
  switch (t) {
    case ControllerType::cgt:
      return "cgt";
    case ControllerType::lqr:
      return "lqr";
    case ControllerType::ncgt:
      return "ncgt";
  }
  return "unknown";
}

std::optional<ControllerType> controller_type_from_string(std::string_view s) {
  for (ControllerType t : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt})
    if (s == to_string(t)) return t;
  return std::nullopt;
}

PlantStateSpace plant_state_space(const Plant& plant) {
  const auto n = plant.M.rows();
  if (n < 1 || n > 6)
    throw std::invalid_argument("M must be n x n with 1 <= n <= 6 (got " + dims(plant.M) + ")");
  require_size(plant.M, n, n, "M");
  require_size(plant.D, n, n, "D");
  require_size(plant.K, n, n, "K");
  const Eigen::LLT<Mat> M_llt(plant.M);
  if ((plant.M - plant.M.transpose()).norm() > 1e-12 * plant.M.norm() ||
      M_llt.info() != Eigen::Success)
    throw std::invalid_argument("M must be symmetric positive definite");
  const Mat Minv = M_llt.solve(Mat::Identity(n, n));
  PlantStateSpace ss;
  ss.A = Mat::Zero(2 * n, 2 * n);
  ss.A.topRightCorner(n, n).setIdentity();
  ss.A.bottomLeftCorner(n, n) = -Minv * plant.K;
  ss.A.bottomRightCorner(n, n) = -Minv * plant.D;
  ss.B = Mat::Zero(2 * n, n);
  ss.B.bottomRows(n) = Minv;
  return ss;
}

Game make_game(const Plant& plant, const Weights& w, const Vec& ref_h, const Vec& ref_r) {
  PlantStateSpace ss = plant_state_space(plant);
  const auto n = plant.M.rows();
  const auto ns = 2 * n;
  Game g;
  g.w = w;
  g.w.Qhh = or_zero(w.Qhh, ns, ns);
  g.w.Qhr = or_zero(w.Qhr, ns, ns);
  g.w.Qrh = or_zero(w.Qrh, ns, ns);
  g.w.Qrr = or_zero(w.Qrr, ns, ns);
  g.w.Rhr = or_zero(w.Rhr, n, n);
  g.w.Rrh = or_zero(w.Rrh, n, n);
  require_size(g.w.Qhh, ns, ns, "Qhh");
  require_size(g.w.Qhr, ns, ns, "Qhr");
  require_size(g.w.Qrh, ns, ns, "Qrh");
  require_size(g.w.Qrr, ns, ns, "Qrr");
  require_size(w.Rh, n, n, "Rh");
  require_size(w.Rr, n, n, "Rr");
  require_size(g.w.Rhr, n, n, "Rhr");
  require_size(g.w.Rrh, n, n, "Rrh");
  if (ref_h.size() != ns)
    throw std::invalid_argument("ref_h must have " + std::to_string(ns) + " entries (got " +
                                std::to_string(ref_h.size()) + ")");
  if (ref_r.size() != ns)
    throw std::invalid_argument("ref_r must have " + std::to_string(ns) + " entries (got " +
                                std::to_string(ref_r.size()) + ")");
  if (!ref_h.allFinite() || !ref_r.allFinite())
    throw std::invalid_argument("references have non-finite entries");

  g.A = std::move(ss.A);
  g.Bh = std::move(ss.B);
  g.Br = g.Bh;
  g.ref_h = ref_h;
  g.ref_r = ref_r;
  return g;
}

CombinedWeights combine_weights(const Weights& w, double alpha) {
  const auto ns = std::max({w.Qhh.rows(), w.Qhr.rows(), w.Qrh.rows(), w.Qrr.rows()});
  CombinedWeights c;
  c.Q_h = alpha * or_zero(w.Qhh, ns, ns) + (1 - alpha) * or_zero(w.Qrh, ns, ns);
  c.Q_r = alpha * or_zero(w.Qhr, ns, ns) + (1 - alpha) * or_zero(w.Qrr, ns, ns);
  c.Q_gt = c.Q_h + c.Q_r;
  return c;
}

}  // namespace phrisim
