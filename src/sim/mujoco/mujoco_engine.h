// phrisim's `mujoco` engine: the UR5 in MuJoCo moved in admittance (impedance) mode.
//
// Each step (sim.dt, MuJoCo's timestep):
//  1. the human's effort u_h is applied as a real force on the handle (xfrc_applied, at the
//     handle's centre of mass = the sensor site), along sim.axis of the base frame;
//  2. the admittance law M a + D v + K x = F_meas + u_r integrates the reference along the axis
//     exactly over the step (Admittance, zero-order hold); F_meas is the force sensor's reading,
//     which MuJoCo produces one step late (it is computed with the accelerations);
//  3. the Cartesian target at the end of the step is the start pose moved by the reference
//     along the axis, the other five directions held at the start pose;
//  4. the joint velocity that reaches it, through a damped pseudo-inverse of the site Jacobian,
//     is integrated into the joint reference; computed-torque control (mass matrix and bias
//     forces from MuJoCo, the measured wrench compensated) puts the joints on that reference at
//     the end of the step (deadbeat: MuJoCo's semi-implicit Euler step is known exactly);
//  5. torque motors apply it within the UR5's ratings; MuJoCo steps.
// z() is the handle's displacement from its start pose along the axis and its velocity, as
// MuJoCo reports them (not the admittance's own state).
#pragma once
#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "scenario/scenario.h"
#include "sim/admittance.h"
#include "sim/engine.h"
#include "sim/mujoco/mujoco_messages.h"
#include "sim/mujoco/mujoco_scene.h"

namespace phrisim {

// Limits beyond which a run stops with a reason.
struct MujocoLimits {
  double max_travel = 0.8;           // m, |displacement| along the axis (workspace)
  double joint_margin = 0.01;        // rad, distance kept from each joint's range limits
  double min_manipulability = 0.2;   // fraction of the start pose's sqrt(det(J J')) (singularity)
  double max_position_error = 2e-3;  // m, tracking error of the Cartesian target
  double max_orientation_error = 0.01;  // rad
  double torque_tolerance = 0.0;        // fraction above the rating before a step fails
  double damping_lambda = 0.01;         // damped pseudo-inverse J'(JJ' + lambda^2 I)^-1
};

class MujocoEngine : public Engine {
 public:
  // Throws InputError for a scenario this engine cannot run (dof != 1, bad axis, bad sensor
  // keys) and RunError when the start state cannot be reached.
  MujocoEngine(std::shared_ptr<const MujocoScene> scene, const Scenario& sc,
               const MujocoLimits& limits = {});

  int dof() const override { return 1; }
  Vec z() const override { return z_; }
  Vec f_meas() const override { return f_axis_; }
  bool step(const Vec& u_h, const Vec& u_r) override;
  std::string failure_reason() const override { return failure_; }
  std::vector<std::string> extra_columns() const override;
  void extra_values(std::vector<double>& out) const override;
  std::vector<double> joint_positions() const override;
  std::vector<std::string> warnings() const override { return messages_.all(); }

  // For tests and tools.
  const mjModel* model() const { return m_; }
  const mjData* data() const { return d_.get(); }
  const Admittance& admittance() const { return admittance_; }
  const Eigen::Vector3d& axis() const { return axis_; }
  const Eigen::Vector3d& start_position() const { return p0_; }
  const Eigen::Matrix3d& start_orientation() const { return R0_; }
  Eigen::Vector3d site_position() const { return pos_; }
  Eigen::Matrix3d site_orientation() const { return R_; }
  const Eigen::Vector3d& measured_force() const { return f_world_; }  // base frame
  const Eigen::Matrix<double, 6, 1>& torques() const { return tau_; }
  long steps() const { return steps_; }

 private:
  void read_state();   // kinematics at the current state (after mj_step1)
  void read_force();   // the sensor's reading (after mj_step2)
  bool check_state();  // limits, NaN, MuJoCo warnings
  bool fail(std::string reason);

  std::shared_ptr<const MujocoScene> scene_;
  MjModelPtr own_model_;  // a copy when sim.dt differs from the scene's timestep
  const mjModel* m_ = nullptr;
  MjDataPtr d_;
  Ur5Ids ids_;
  MujocoLimits limits_;
  MujocoMessages messages_;
  Admittance admittance_;
  double h_ = 0.001;

  Eigen::Vector3d axis_ = Eigen::Vector3d::UnitX();
  std::string axis_name_ = "x";
  Eigen::Vector3d p0_, base_pos_;
  Eigen::Matrix3d R0_, base_R_;
  double manip0_ = 1;

  // The current state, as read after mj_step1.
  Eigen::Vector3d pos_, vel_;
  Eigen::Matrix3d R_;
  Eigen::Matrix<double, 6, 6> J_;  // handle site: rows linear (world), angular (world)
  Eigen::Matrix<double, 6, 1> q_, qd_, tau_;
  Vec z_ = Vec::Zero(2);

  // The measured force (base frame) and its imperfections.
  SensorSpec sensor_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> noise_{0.0, 1.0};
  double filter_gain_ = 1;  // 1 - exp(-dt / tau), or 1 without a filter
  double filtered_ = 0;
  bool filter_started_ = false;
  Eigen::Vector3d f_world_ = Eigen::Vector3d::Zero();
  Vec f_axis_ = Vec::Zero(1);
  Vec f_in_ = Vec::Zero(1);  // admittance input

  std::string failure_;
  long steps_ = 0;
};

std::unique_ptr<Engine> make_mujoco_engine(std::shared_ptr<const MujocoScene> scene,
                                           const Scenario& sc);

}  // namespace phrisim
