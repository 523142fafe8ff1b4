// The MuJoCo engine on n-DOF tasks (sim.axes): the human's wrench on the handle measured back,
// the orientation coordinates (rotation vector and its exact rate), agreement with the exact
// 6-DOF linear model, tasks on a subset of the axes, and the start pose.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

#include "common/error.h"
#include "controllers/controllers.h"
#include "sim/mujoco/mujoco_engine.h"
#include "support/games.h"
#include "support/ur5_scene.h"

namespace phrisim {
namespace {

using support::coupled_spd;
using support::vec;

// The 6-DOF Cartesian game of the arbitration tests, with targets inside the UR5's reach from
// its home pose: translational mass 10 kg, rotational inertia 0.5 kg m^2, every matrix coupled.
Scenario cartesian6_ur5() {
  Scenario sc = support::cartesian6_scenario();
  sc.task.ref_h.head(6) = vec({0.25, 0.1, -0.1, 0.2, -0.1, 0.3});
  sc.task.ref_r.head(6) = vec({0.1, -0.05, 0.05, 0.0, 0.1, 0.0});
  sc.sim.engine = "mujoco";
  sc.sim.axes = {"x", "y", "z", "rx", "ry", "rz"};
  sc.sim.duration = 3;
  sc.sim.dt = 1e-3;
  return sc;
}

struct SixDof : support::Ur5SceneTest {};

// Runs the engine in closed loop with constant gains; returns z at every step.
std::vector<Vec> run(MujocoEngine& e, const ControllerGains& k, long steps, std::string* reason) {
  std::vector<Vec> zs;
  for (long i = 0; i <= steps; ++i) {
    const Vec z = e.z();
    zs.push_back(z);
    if (i == steps) break;
    if (!e.step(k.u_h(z), k.u_r(z))) {
      *reason = e.failure_reason();
      break;
    }
  }
  return zs;
}

// The exact closed loop of the linear plant on the step grid (matrix exponential).
std::vector<Vec> exact_states(const Scenario& sc, const ControllerGains& k, long steps) {
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  const auto nz = static_cast<Eigen::Index>(sc.task.z0.size());
  Mat F = Mat::Zero(nz + 1, nz + 1);
  F.topLeftCorner(nz, nz) = g.A - g.Bh * k.K_h - g.Br * k.K_r;
  F.topRightCorner(nz, 1) = g.Bh * k.K_h * k.s_h + g.Br * k.K_r * k.s_r;
  const Mat E = (F * sc.sim.dt).exp();
  Vec v(nz + 1);
  v << sc.task.z0, 1;
  std::vector<Vec> zs;
  for (long i = 0; i <= steps; ++i) {
    zs.push_back(v.head(nz));
    v = E * v;
  }
  return zs;
}

TEST_F(SixDof, SensorMeasuresTheWrenchMuJoCoApplied) {
  // Whatever the arm does, the reading after step k is the human's force and torque of step k
  // (the handle's weight and inertia compensated), and the pose coordinates move with the arm.
  Scenario sc = cartesian6_ur5();
  MujocoEngine e(scene, sc);
  ASSERT_EQ(e.dof(), 6);
  EXPECT_TRUE(e.f_meas().isZero(0));
  for (int k = 0; k < 400; ++k) {
    Vec u_h(6), u_r(6);
    for (int i = 0; i < 6; ++i) {
      const double scale = i < 3 ? 10.0 : 0.5;  // N, N m
      u_h(i) = scale * std::sin(0.03 * k + i);
      u_r(i) = -scale * 5 * e.z()(i);
    }
    ASSERT_TRUE(e.step(u_h, u_r)) << e.failure_reason();
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(e.f_meas()(i), u_h(i), 1e-7) << k << " " << i;
    // The world wrench is the same thing along the base axes (base = world rotation here or not).
    EXPECT_NEAR(
        (e.measured_force() - (u_h(0) * e.axis(0) + u_h(1) * e.axis(1) + u_h(2) * e.axis(2)))
            .norm(),
        0.0, 1e-7);
    EXPECT_NEAR(
        (e.measured_torque() - (u_h(3) * e.axis(3) + u_h(4) * e.axis(4) + u_h(5) * e.axis(5)))
            .norm(),
        0.0, 1e-7);
  }
  // Every coordinate moved.
  for (int i = 0; i < 6; ++i) EXPECT_GT(std::abs(e.z()(i)), 1e-4) << i;
}

TEST_F(SixDof, RotationCoordinatesAndTheirRatesAreConsistent) {
  // A large, curved rotation (from 0.6 rad about x to 0.9 rad about z, so phi and its rate are
  // not parallel): the reported rate of phi equals the backward difference of the reported phi
  // (MuJoCo's semi-implicit Euler makes q_k - q_k-1 = h qd_k exact; the rate is dphi/dt, not the
  // angular velocity omega, which differs by far more here), and the
  // reported pose is the admittance's reference within the tracking tolerance.
  Scenario sc = cartesian6_ur5();
  sc.task.z0(3) = 0.6;
  sc.task.ref_h.head(6) = vec({0, 0, 0, 0, 0, 0.9});
  sc.task.ref_r.head(6) = sc.task.ref_h.head(6);
  // Efforts of a few N m: a hundred times the paper's effort weight on the rotations.
  sc.weights.Rh = sc.weights.Rr = vec({5e-4, 5e-4, 5e-4, 5e-2, 5e-2, 5e-2}).asDiagonal();
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  const ControllerGains k = solve_controller(g, ControllerType::cgt, 0.5);
  ASSERT_TRUE(k.ok()) << k.message;
  MujocoEngine e(scene, sc);
  const long steps = 3000;
  const double h = sc.sim.dt;
  const Eigen::Matrix3d base = (Eigen::Matrix3d() << e.axis(3), e.axis(4), e.axis(5)).finished();
  std::vector<Vec> zs, refs;
  std::vector<Eigen::Matrix3d> Rs;
  for (long i = 0; i <= steps; ++i) {
    zs.push_back(e.z());
    refs.push_back(e.admittance().state());
    Rs.push_back(e.site_orientation());
    if (i == steps) break;
    ASSERT_TRUE(e.step(k.u_h(e.z()), k.u_r(e.z()))) << e.failure_reason();
  }
  double max_rate_err = 0, max_rate = 0, max_omega_gap = 0, max_pose_err = 0;
  for (size_t i = 10; i + 1 < zs.size(); ++i) {  // after the start's one-step-late reading
    const Vec fd = (zs[i] - zs[i - 1]) / h;
    const Eigen::AngleAxisd turn(Rs[i] * Rs[i - 1].transpose());
    const Eigen::Vector3d omega_b = base.transpose() * (turn.angle() / h * turn.axis());
    const Eigen::Vector3d rate = zs[i].segment(9, 3);
    max_rate_err = std::max(max_rate_err, (fd.segment(3, 3) - rate).cwiseAbs().maxCoeff());
    max_omega_gap = std::max(max_omega_gap, (omega_b - rate).cwiseAbs().maxCoeff());
    max_rate = std::max(max_rate, rate.cwiseAbs().maxCoeff());
    max_pose_err = std::max(max_pose_err, (zs[i].head(6) - refs[i].head(6)).cwiseAbs().maxCoeff());
  }
  std::printf("rate %.3g rad/s: |dphi/dt - backward difference| %.3g, |dphi/dt - omega| %.3g\n",
              max_rate, max_rate_err, max_omega_gap);
  EXPECT_GT(zs.back()(5), 0.8);  // it really turned (rad)
  EXPECT_LT(std::abs(zs.back()(3)), 0.1);
  EXPECT_GT(max_rate, 0.5);  // rad/s
  EXPECT_LT(max_rate_err, 2e-3 * max_rate);
  EXPECT_GT(max_omega_gap, 20 * max_rate_err);  // the check can tell dphi/dt from omega
  EXPECT_LT(max_pose_err, 1e-4);                // m or rad
}

TEST_F(SixDof, AgreesWithTheExactSixDofLinearModel) {
  Scenario sc = cartesian6_ur5();
  const long steps = std::lround(sc.sim.duration / sc.sim.dt);
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  for (ControllerType type : {ControllerType::cgt, ControllerType::lqr, ControllerType::ncgt}) {
    const ControllerGains k = solve_controller(g, type, 0.5);
    ASSERT_TRUE(k.ok()) << to_string(type) << ": " << k.message;
    MujocoEngine e(scene, sc);
    std::string reason;
    const std::vector<Vec> ur5 = run(e, k, steps, &reason);
    ASSERT_EQ(ur5.size(), static_cast<size_t>(steps + 1)) << to_string(type) << ": " << reason;
    const std::vector<Vec> lin = exact_states(sc, k, steps);
    double max_p = 0, max_r = 0, travel = 0;
    for (size_t i = 0; i < ur5.size(); ++i) {
      max_p = std::max(max_p, (ur5[i] - lin[i]).head(3).cwiseAbs().maxCoeff());
      max_r = std::max(max_r, (ur5[i] - lin[i]).segment(3, 3).cwiseAbs().maxCoeff());
      travel = std::max(travel, lin[i].head(6).cwiseAbs().maxCoeff());
    }
    std::printf("%-5s max position error %.3g mm, max rotation error %.3g mrad (travel %.3g)\n",
                to_string(type), 1e3 * max_p, 1e3 * max_r, travel);
    // The same bound as in 1 DOF (the measured force comes one step late): below 1 mm and
    // 1 mrad over a travel of 0.1-0.3 m and rad.
    EXPECT_LT(max_p, 1e-3) << to_string(type);
    EXPECT_LT(max_r, 1e-3) << to_string(type);
    EXPECT_GT(travel, 0.09);
  }
}

TEST_F(SixDof, ATaskOnSomeAxesHoldsTheOthers) {
  // [x, rz]: the handle moves along x and turns about z; y, z and the other two rotations stay
  // at the start pose, and the 2-DOF run agrees with the 2-DOF linear model.
  Scenario sc;
  sc.plant = Plant{vec({10, 0.5}).asDiagonal(), vec({25, 1.25}).asDiagonal(), Mat::Zero(2, 2)};
  sc.task.z0 = Vec::Zero(4);
  sc.task.ref_h = vec({0.3, 0.5, 0, 0});
  sc.task.ref_r = vec({0.1, 0.2, 0, 0});
  sc.weights.Qhh = sc.weights.Qrr = vec({1, 1, 1e-4, 1e-4}).asDiagonal();
  sc.weights.Qhr = sc.weights.Qrh = Mat::Zero(4, 4);
  sc.weights.Rh = sc.weights.Rr = Mat::Identity(2, 2) * 5e-4;
  sc.sim.engine = "mujoco";
  sc.sim.axes = {"x", "rz"};
  sc.sim.duration = 3;
  const Game g = make_game(sc.plant, sc.weights, sc.task.ref_h, sc.task.ref_r);
  const ControllerGains k = solve_controller(g, ControllerType::ncgt, 0.4);
  ASSERT_TRUE(k.ok()) << k.message;
  MujocoEngine e(scene, sc);
  ASSERT_TRUE(e.is_rotation(1));
  ASSERT_FALSE(e.is_rotation(0));
  const long steps = 3000;
  const std::vector<Vec> lin = exact_states(sc, k, steps);
  double max_err = 0, max_off = 0, max_off_rot = 0;
  for (long i = 0; i <= steps; ++i) {
    max_err =
        std::max(max_err, (e.z() - lin[static_cast<size_t>(i)]).head(2).cwiseAbs().maxCoeff());
    const Eigen::Vector3d dp = e.site_position() - e.start_position();
    max_off = std::max(max_off, (dp - dp.dot(e.axis(0)) * e.axis(0)).norm());
    const Eigen::AngleAxisd turn(e.site_orientation() * e.start_orientation().transpose());
    const Eigen::Vector3d phi = turn.angle() * turn.axis();
    max_off_rot = std::max(max_off_rot, (phi - phi.dot(e.axis(1)) * e.axis(1)).norm());
    if (i == steps) break;
    ASSERT_TRUE(e.step(k.u_h(e.z()), k.u_r(e.z()))) << e.failure_reason();
  }
  EXPECT_GT(std::abs(e.z()(1)), 0.2);  // it turned
  EXPECT_LT(max_err, 1e-3);
  EXPECT_LT(max_off, 1e-4);      // m
  EXPECT_LT(max_off_rot, 1e-3);  // rad
  EXPECT_EQ(e.extra_columns().size(), 6u + 6u + 3u + 3u + 2u + 2u + 6u);
  std::vector<double> v;
  e.extra_values(v);
  EXPECT_EQ(v.size(), e.extra_columns().size());
}

TEST_F(SixDof, StartsAtTheRequestedPoseAndRate) {
  Scenario sc = cartesian6_ur5();
  sc.task.z0 << 0.05, -0.03, 0.02, 0.1, -0.2, 0.3, 0.01, 0.02, -0.01, 0.05, 0.1, -0.05;
  MujocoEngine e(scene, sc);
  EXPECT_LT((e.z() - sc.task.z0).cwiseAbs().maxCoeff(), 1e-9) << e.z().transpose();
  // The pose as an independent check: position in the base frame, orientation R = Exp(phi) R0.
  const Eigen::Matrix3d base = (Eigen::Matrix3d() << e.axis(0), e.axis(1), e.axis(2)).finished();
  EXPECT_LT(
      (base.transpose() * (e.site_position() - e.start_position()) - sc.task.z0.head(3)).norm(),
      1e-9);
  const Eigen::Vector3d phi = base * sc.task.z0.segment(3, 3);
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(phi.norm(), phi.normalized()).toRotationMatrix() * e.start_orientation();
  EXPECT_LT((R - e.site_orientation()).norm(), 1e-9);
}

TEST_F(SixDof, RejectsAxesThatDoNotFitTheTask) {
  Scenario sc = cartesian6_ur5();
  Scenario few = sc;
  few.sim.axes = {"x", "y", "z"};
  EXPECT_THROW(MujocoEngine(scene, few), InputError);
  Scenario twice = sc;
  twice.sim.axes = {"x", "y", "z", "rx", "ry", "x"};
  EXPECT_THROW(MujocoEngine(scene, twice), InputError);
  Scenario unknown = sc;
  unknown.sim.axes = {"x", "y", "z", "rx", "ry", "w"};
  EXPECT_THROW(MujocoEngine(scene, unknown), InputError);
  Scenario far = sc;
  far.task.z0(5) = 2.0;  // beyond the rotation limit
  EXPECT_THROW(MujocoEngine(scene, far), RunError);
}

}  // namespace
}  // namespace phrisim
