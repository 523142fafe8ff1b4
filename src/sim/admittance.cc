#include "sim/admittance.h"

#include "common/error.h"
#include "controllers/game.h"
#include "sim/linear_engine.h"

namespace phrisim {

namespace {
void check_square(const Mat& X, int n, const char* name) {
  if (X.rows() != n || X.cols() != n)
    throw InputError(std::string("admittance: ") + name + " must be " + std::to_string(n) + "x" +
                     std::to_string(n) + " (got " + std::to_string(X.rows()) + "x" +
                     std::to_string(X.cols()) + ")");
  if (!X.allFinite()) throw InputError(std::string("admittance: ") + name + " is not finite");
}
}  // namespace

Admittance::Admittance(const Mat& M, const Mat& D, const Mat& K, double dt)
    : n_(static_cast<int>(M.rows())), dt_(dt) {
  if (n_ < 1 || n_ > 6)
    throw InputError("admittance: dof must be 1..6 (got " + std::to_string(n_) + ")");
  check_square(M, n_, "M");
  check_square(D, n_, "D");
  check_square(K, n_, "K");
  if (!(dt > 0) || !std::isfinite(dt))
    throw InputError("admittance: dt must be positive and finite");
  if ((M - M.transpose()).norm() > 1e-12 * M.norm())
    throw InputError("admittance: M must be symmetric");
  if (Eigen::LLT<Mat>(M).info() != Eigen::Success)
    throw InputError("admittance: M must be positive definite");
  const PlantStateSpace ss = plant_state_space(Plant{M, D, K});
  ZohSystem d = zoh_discretise(ss.A, ss.B, dt);
  Ad_ = std::move(d.Ad);
  Bd_ = std::move(d.Bd);
  s_ = Vec::Zero(2 * n_);
  next_ = Vec::Zero(2 * n_);
}

void Admittance::reset() { s_.setZero(); }

void Admittance::reset(const Vec& x, const Vec& v) {
  if (x.size() != n_ || v.size() != n_)
    throw InputError("admittance: reset state must have " + std::to_string(n_) + " entries each");
  s_ << x, v;
}

const Vec& Admittance::update(const Vec& force) {
  next_.noalias() = Ad_ * s_;
  next_.noalias() += Bd_ * force;
  s_.swap(next_);
  return s_;
}

}  // namespace phrisim
