// SO(3) helpers (sim/so3.h) against closed forms: elementary rotations, Rodrigues' formula,
// exp/log round trips, and the left Jacobian as the derivative of Exp by finite differences.
#include "sim/so3.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace phrisim {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;

// Rotation vectors of many sizes and directions: large angles, moderate, just above and below
// the series switch at 1e-4 rad, and tiny.
std::vector<Vector3d> rotation_vectors() {
  std::vector<Vector3d> out;
  const std::vector<Vector3d> dirs = {Vector3d(1, 0, 0),    Vector3d(0, -1, 0),
                                      Vector3d(0, 0, 1),    Vector3d(0.3, -0.5, 0.81),
                                      Vector3d(-2, 1, 0.5), Vector3d(0.1, 0.2, -0.97)};
  for (double th : {3.0, 2.2, 1.0, 0.31, 0.01, 1.1e-4, 0.9e-4, 1e-6})
    for (const Vector3d& d : dirs) out.push_back(th * d.normalized());
  return out;
}

// Elementary rotations written out, independent of the code under test.
Matrix3d rot_x(double t) {
  Matrix3d R;
  R << 1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t);
  return R;
}
Matrix3d rot_y(double t) {
  Matrix3d R;
  R << std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t);
  return R;
}
Matrix3d rot_z(double t) {
  Matrix3d R;
  R << std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1;
  return R;
}

TEST(So3, HatIsTheCrossProductAndVeeInvertsIt) {
  const Vector3d v(0.7, -1.3, 2.1);
  for (const Vector3d& w : rotation_vectors()) {
    EXPECT_LE((so3::hat(w) * v - w.cross(v)).norm(), 1e-15 * (1 + w.norm()));
    EXPECT_EQ(so3::vee(so3::hat(w)), w);
    EXPECT_EQ(so3::hat(w).transpose(), -so3::hat(w));
  }
  // vee reads only the skew-symmetric part.
  const Vector3d u(0.4, -2, 1.5);
  const Matrix3d S = so3::hat(Vector3d(1, 2, 3)) + 5 * Matrix3d::Identity() + u * u.transpose();
  EXPECT_LE((so3::vee(S) - Vector3d(1, 2, 3)).norm(), 1e-15);
}

TEST(So3, ExpGivesTheElementaryRotations) {
  EXPECT_EQ(so3::exp(Vector3d::Zero()), Matrix3d::Identity());
  for (double t : {0.3, -1.2, kPi / 2, 3.0, -kPi}) {
    EXPECT_LE((so3::exp(Vector3d(t, 0, 0)) - rot_x(t)).norm(), 1e-15) << t;
    EXPECT_LE((so3::exp(Vector3d(0, t, 0)) - rot_y(t)).norm(), 1e-15) << t;
    EXPECT_LE((so3::exp(Vector3d(0, 0, t)) - rot_z(t)).norm(), 1e-15) << t;
  }
  // A quarter turn about z takes x to y.
  EXPECT_LE((so3::exp(Vector3d(0, 0, kPi / 2)) * Vector3d::UnitX() - Vector3d::UnitY()).norm(),
            1e-15);
}

TEST(So3, ExpIsRodriguesFormula) {
  for (const Vector3d& phi : rotation_vectors()) {
    const double th = phi.norm();
    const Matrix3d P = so3::hat(phi);
    const Matrix3d rodrigues =
        Matrix3d::Identity() + std::sin(th) / th * P + (1 - std::cos(th)) / (th * th) * P * P;
    const Matrix3d R = so3::exp(phi);
    EXPECT_LE((R - rodrigues).norm(), 1e-14) << phi.transpose();
    EXPECT_LE((R * R.transpose() - Matrix3d::Identity()).norm(), 1e-15);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-15);
    EXPECT_LE((R * phi - phi).norm(), 4e-15 * (1 + th));  // the axis is fixed
  }
}

TEST(So3, LogInvertsExpAndExpInvertsLog) {
  for (const Vector3d& phi : rotation_vectors())
    EXPECT_LE((so3::log(so3::exp(phi)) - phi).norm(), 1e-13 * (1 + phi.norm())) << phi.transpose();
  // Rotations built from Euler angles, angles up to pi.
  for (double a : {-2.0, 0.4, 1.3})
    for (double b : {-0.7, 0.0, 1.1})
      for (double c : {-3.0, 0.2, 2.5}) {
        const Matrix3d R = rot_z(a) * rot_y(b) * rot_x(c);
        const Vector3d phi = so3::log(R);
        EXPECT_LE(phi.norm(), kPi + 1e-15);
        EXPECT_LE((so3::exp(phi) - R).norm(), 1e-14) << a << " " << b << " " << c;
      }
  // Known rotations: a half turn about x, a third of a turn about (1, 1, 1).
  const Vector3d half = so3::log(rot_x(kPi));
  EXPECT_NEAR(half.norm(), kPi, 1e-12);
  EXPECT_NEAR(std::abs(half(0)), kPi, 1e-12);
  Matrix3d cycle;  // x -> y -> z -> x
  cycle << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  EXPECT_LE((so3::log(cycle) - 2 * kPi / 3 * Vector3d(1, 1, 1).normalized()).norm(), 1e-14);
}

TEST(So3, LeftJacobianIsTheDerivativeOfExp) {
  // Exp(phi + e d) Exp(phi)' = Exp(e J_l(phi) d + O(e^2)): a central difference of the log.
  const double e = 1e-5;
  const std::vector<Vector3d> ds = {Vector3d(1, 0, 0), Vector3d(0.2, -0.9, 0.4)};
  for (const Vector3d& phi : rotation_vectors()) {
    const Matrix3d Rt = so3::exp(phi).transpose();
    for (const Vector3d& d : ds) {
      const Vector3d fd =
          (so3::log(so3::exp(phi + e * d) * Rt) - so3::log(so3::exp(phi - e * d) * Rt)) / (2 * e);
      EXPECT_LE((so3::left_jacobian(phi) * d - fd).norm(), 1e-8) << phi.transpose();
    }
    // Along the axis, the rotation only grows: J_l(phi) phi = phi.
    EXPECT_LE((so3::left_jacobian(phi) * phi - phi).norm(), 1e-15 * (1 + phi.norm()));
  }
}

TEST(So3, LeftJacobianInverseInvertsItOnBothSidesOfTheSeriesSwitch) {
  // Just above the switch the closed forms' cancellations (1 - cos(theta)) cost eps / theta.
  for (const Vector3d& phi : rotation_vectors()) {
    const Matrix3d I = so3::left_jacobian_inverse(phi) * so3::left_jacobian(phi);
    const double tol = 1e-13 + 1e-16 / std::max(phi.norm(), 1e-4);
    EXPECT_LE((I - Matrix3d::Identity()).norm(), tol) << phi.transpose();
  }
  // The series and the closed forms meet at 1e-4 rad.
  const Vector3d d = Vector3d(0.3, -0.5, 0.81).normalized();
  const Vector3d below = (1e-4 * (1 - 1e-12)) * d, above = 1e-4 * d;
  EXPECT_LE((so3::left_jacobian(below) - so3::left_jacobian(above)).norm(), 1e-12);
  EXPECT_LE((so3::left_jacobian_inverse(below) - so3::left_jacobian_inverse(above)).norm(), 1e-12);
}

TEST(So3, SmallRotationIsSinThetaTimesTheAxis) {
  const Vector3d a = Vector3d(-2, 1, 0.5).normalized();
  for (double th : {1e-6, 1e-3, 0.1, 1.0, 2.0}) {
    EXPECT_LE((so3::small_rotation(so3::exp(th * a)) - std::sin(th) * a).norm(), 1e-15) << th;
  }
  EXPECT_EQ(so3::small_rotation(Matrix3d::Identity()), Vector3d::Zero());
}

}  // namespace
}  // namespace phrisim
