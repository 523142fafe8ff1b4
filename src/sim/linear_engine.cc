#include "sim/linear_engine.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace phrisim {

Mat expm(const Mat& F, double h) { return (F * h).exp(); }

LinearEngine::LinearEngine(const Plant& plant, const Vec& z0, double dt)
    : n_(plant.dof()), z_(z0), last_u_h_(Vec::Zero(plant.dof())) {
  // Phi and Gamma from one exponential of [[A, B], [0, 0]] (exact ZOH discretisation).
  const int n = n_;
  const Mat Minv = plant.M.inverse();
  Mat F = Mat::Zero(3 * n, 3 * n);
  F.block(0, n, n, n).setIdentity();
  F.block(n, 0, n, n) = -Minv * plant.K;
  F.block(n, n, n, n) = -Minv * plant.D;
  F.block(n, 2 * n, n, n) = Minv;
  const Mat E = expm(F, dt);
  Phi_ = E.topLeftCorner(2 * n_, 2 * n_);
  Gamma_ = E.topRightCorner(2 * n_, n_);
}

bool LinearEngine::step(const Vec& u_h, const Vec& u_r) {
  z_ = Phi_ * z_ + Gamma_ * (u_h + u_r);
  last_u_h_ = u_h;
  if (!z_.allFinite()) {
    reason_ = "the state became NaN or infinite";
    return false;
  }
  if (z_.cwiseAbs().maxCoeff() > kDivergenceBound) {
    reason_ = "diverged: |z| exceeded 1e6";
    return false;
  }
  return true;
}

}  // namespace phrisim
