// SO(3) helpers on rotation vectors (Eigen only): hat/vee, the exponential and logarithm, the
// left Jacobian and its inverse, and the small-angle rotation vector the engine tracks with.
// Conventions as in Sola et al., "A micro Lie theory" (2018): R = Exp(phi), and
// d/dt Exp(phi) = hat(J_l(phi) dphi/dt) Exp(phi).
#pragma once
#include <cmath>

#include <Eigen/Geometry>

namespace phrisim::so3 {

// The skew-symmetric matrix of w: hat(w) v = w x v.
inline Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return W;
}

// The inverse of hat on the skew-symmetric part of S: vee(hat(w)) = w.
inline Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

// The rotation by |phi| about phi / |phi|.
inline Eigen::Matrix3d exp(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  if (th == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

// The rotation vector of R, angle in [0, pi].
inline Eigen::Vector3d log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

// The left Jacobian J_l(phi) and its inverse. Series below 1e-4 rad, where the closed forms
// lose digits.
inline Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi) {
  const double th = phi.norm(), t2 = th * th;
  const double a = th < 1e-4 ? 0.5 - t2 / 24 : (1 - std::cos(th)) / t2;
  const double b = th < 1e-4 ? 1.0 / 6 - t2 / 120 : (th - std::sin(th)) / (t2 * th);
  const Eigen::Matrix3d P = hat(phi);
  return Eigen::Matrix3d::Identity() + a * P + b * P * P;
}

inline Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double th = phi.norm(), t2 = th * th;
  const double c = th < 1e-4 ? 1.0 / 12 + t2 / 720
                             : (1 - 0.5 * th * std::cos(0.5 * th) / std::sin(0.5 * th)) / t2;
  const Eigen::Matrix3d P = hat(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * P + c * P * P;
}

// Rotation vector of R for small angles: vee(R - R')/2 = sin(theta) * axis. The engine holds
// the orientation within milliradians, where this differs from theta * axis by theta^3 / 6.
inline Eigen::Vector3d small_rotation(const Eigen::Matrix3d& R) { return vee(R); }

}  // namespace phrisim::so3
