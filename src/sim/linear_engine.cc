#include "sim/linear_engine.h"

#include <unsupported/Eigen/MatrixFunctions>

namespace phrisim {

Mat expm(const Mat& F, double h) { return (F * h).exp(); }

ZohSystem zoh_discretise(const Mat& A, const Mat& B, double h) {
  // One exponential of [[A, B], [0, 0]] h = [[Ad, Bd], [0, I]] (exact zero-order hold).
  const auto nz = A.rows(), nu = B.cols();
  Mat F = Mat::Zero(nz + nu, nz + nu);
  F.topLeftCorner(nz, nz) = A;
  F.topRightCorner(nz, nu) = B;
  const Mat E = expm(F, h);
  return {E.topLeftCorner(nz, nz), E.topRightCorner(nz, nu)};
}

LinearEngine::LinearEngine(const Plant& plant, const Vec& z0, double dt)
    : n_(plant.dof()), z_(z0), last_u_h_(Vec::Zero(plant.dof())) {
  const PlantStateSpace ss = plant_state_space(plant);
  ZohSystem d = zoh_discretise(ss.A, ss.B, dt);
  Phi_ = std::move(d.Ad);
  Gamma_ = std::move(d.Bd);
}

namespace {
Plant with_arm_mass(Plant p, double arm_mass) {
  p.M += arm_mass * Mat::Identity(p.dof(), p.dof());
  return p;
}
}  // namespace

LinearEngine::LinearEngine(const Plant& plant, const Vec& z0, double dt, double arm_mass)
    : LinearEngine(arm_mass > 0 ? with_arm_mass(plant, arm_mass) : plant, z0, dt) {
  arm_mass_ = arm_mass;
  dt_ = dt;
}

bool LinearEngine::step(const Vec& u_h, const Vec& u_r) {
  if (arm_mass_ > 0) {
    const Vec v0 = z_.tail(n_);
    z_ = Phi_ * z_ + Gamma_ * (u_h + u_r);
    last_u_h_ = u_h - arm_mass_ * (z_.tail(n_) - v0) / dt_;
  } else {
    z_ = Phi_ * z_ + Gamma_ * (u_h + u_r);
    last_u_h_ = u_h;
  }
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
