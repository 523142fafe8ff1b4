// phrisim's `mujoco` engine: the UR5 in MuJoCo moved in admittance (impedance) mode.
//
// Task coordinates (sim.axis in 1 DOF, sim.axes otherwise; base frame): x, y, z are the handle
// site's displacement from its start pose; rx, ry, rz the rotation vector phi of its orientation
// relative to the start pose, R = Exp(phi) R0. Their rates are the linear velocity and
// dphi/dt = J_l(phi)^-1 omega (J_l the left Jacobian of SO(3)), so z = [x; dx/dt] exactly.
// The efforts along x, y, z are forces (N) and along rx, ry, rz torques (N m) on the handle.
//
// Each step (sim.dt, MuJoCo's timestep):
//  1. the human's effort u_h is applied as a real wrench on the handle (xfrc_applied, at the
//     handle's centre of mass = the sensor site), along the task axes;
//  2. the admittance law M a + D v + K x = F_meas + u_r integrates the reference exactly over
//     the step (Admittance, zero-order hold); F_meas is the force/torque sensor's reading in the
//     task coordinates, which MuJoCo produces one step late (it is computed with the
//     accelerations);
//  3. the Cartesian target at the end of the step is the start pose moved by the reference
//     along the task axes, every other direction held at the start pose;
//  4. the joint velocity that reaches it, through a damped pseudo-inverse of the site Jacobian,
//     is integrated into the joint reference; computed-torque control (mass matrix and bias
//     forces from MuJoCo, the measured wrench compensated) puts the joints on that reference at
//     the end of the step (deadbeat: MuJoCo's semi-implicit Euler step is known exactly);
//  5. torque motors apply it within the UR5's ratings; MuJoCo steps.
// z() is the handle's pose and rate in task coordinates as MuJoCo reports them (not the
// admittance's own state).
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sim/admittance.h"
#include "sim/engine.h"
#include "sim/force_sensor.h"
#include "sim/mujoco/mujoco_messages.h"
#include "sim/mujoco/mujoco_scene.h"
#include "sim/sim_spec.h"

namespace phrisim {

// Limits beyond which a run stops with a reason.
struct MujocoLimits {
  double max_travel = 0.8;           // m, |displacement| along the task axes (workspace)
  double max_rotation = 1.5;         // rad, |phi| along the task's rotation axes
  double joint_margin = 0.01;        // rad, distance kept from each joint's range limits
  double min_manipulability = 0.2;   // fraction of the start pose's sqrt(det(J J')) (singularity)
  double max_position_error = 2e-3;  // m, tracking error of the Cartesian target
  double max_orientation_error = 0.01;  // rad
  double torque_tolerance = 0.0;        // fraction above the rating before a step fails
  double damping_lambda = 0.01;         // damped pseudo-inverse J'(JJ' + lambda^2 I)^-1
};

class MujocoEngine : public Engine {
 public:
  // Throws InputError for a scenario this engine cannot run (axes that do not match the DOF,
  // bad sensor keys) and RunError when the start state cannot be reached.
  MujocoEngine(std::shared_ptr<const MujocoScene> scene, const SimSetup& sc,
               const MujocoLimits& limits = {});

  int dof() const override { return n_; }
  Vec z() const override { return z_; }
  Vec f_meas() const override { return f_task_; }
  // human.arm_mass (kg): the human's hand on the handle; its inertia acts on the handle along
  // the task's translation axes as -arm_mass * a (a the handle's acceleration of the previous
  // step), so the sensor measures u_h - arm_mass * a. 0 (the default) applies nothing.
  void set_arm_mass(double kg) { arm_mass_ = kg; }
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
  // The world direction of task axis i (position or rotation axis, see is_rotation).
  const Eigen::Vector3d& axis(int i = 0) const { return axes_[static_cast<size_t>(i)]; }
  bool is_rotation(int i) const { return rotation_[static_cast<size_t>(i)]; }
  const Eigen::Vector3d& start_position() const { return p0_; }
  const Eigen::Matrix3d& start_orientation() const { return R0_; }
  Eigen::Vector3d site_position() const { return pos_; }
  Eigen::Matrix3d site_orientation() const { return R_; }
  // The measured human wrench at the handle site (world frame), sensor imperfections included.
  const Eigen::Vector3d& measured_force() const { return f_world_; }
  const Eigen::Vector3d& measured_torque() const { return t_world_; }
  const Eigen::Matrix<double, 6, 1>& torques() const { return tau_; }
  long steps() const { return steps_; }

 private:
  // The constructor's steps, in order.
  std::vector<int> parse_axes(const SimSetup& sc);        // ids in [x y z rx ry rz]; axes_text_
  void make_data();                                       // model (with sim.dt), mjData at "home"
  void read_home_pose(const std::vector<int>& axis_ids);  // base frame, task axes, p0, R0
  void move_to_start_pose(const Vec& x0);  // Newton's method on the pose (RunError if out)
  void set_start_velocity(const Vec& v0);  // joint velocities giving the task rates v0
  void read_state();                       // kinematics at the current state (after mj_step1)
  void read_force();                       // the sensor's reading (after mj_step2)
  bool check_state();                      // limits, NaN, MuJoCo warnings
  bool fail(std::string reason);
  // The Cartesian target for task coordinates x (n): position and orientation.
  void target_pose(const Vec& x, Eigen::Vector3d& p, Eigen::Matrix3d& R) const;

  std::shared_ptr<const MujocoScene> scene_;
  MjModelPtr own_model_;  // a copy when sim.dt differs from the scene's timestep
  const mjModel* m_ = nullptr;
  MjDataPtr d_;
  Ur5Ids ids_;
  MujocoLimits limits_;
  MujocoMessages messages_;
  Admittance admittance_;
  double h_ = 0.001;

  int n_ = 1;
  std::vector<Eigen::Vector3d> axes_;  // world directions of the task axes
  std::vector<bool> rotation_;         // task axis i is a rotation axis
  std::vector<int> base_coord_;        // its base-frame coordinate: 0..2 (x, y, z or rx, ry, rz)
  bool has_rotation_ = false;
  std::string axes_text_ = "x";  // for messages
  Eigen::Vector3d p0_, base_pos_;
  Eigen::Matrix3d R0_, base_R_;
  double manip0_ = 1;

  // The current state, as read after mj_step1.
  Eigen::Vector3d pos_, vel_, omega_;
  double arm_mass_ = 0;
  Eigen::Vector3d acc_ = Eigen::Vector3d::Zero();  // the handle's last acceleration (world)
  Eigen::Matrix3d R_;
  Eigen::Matrix<double, 6, 6> J_;  // handle site: rows linear (world), angular (world)
  Eigen::Matrix<double, 6, 1> q_, qd_, tau_;
  Vec z_ = Vec::Zero(2);

  // The measured force (base frame) and its imperfections.
  ForceSensor sensor_;         // bias, noise (portable Gaussian), filter, deadband
  Vec f_true_ = Vec::Zero(1);  // the human's wrench along the task axes, before the sensor
  Eigen::Vector3d f_world_ = Eigen::Vector3d::Zero(), t_world_ = Eigen::Vector3d::Zero();
  Vec f_task_ = Vec::Zero(1);  // the measured wrench in task coordinates
  Vec f_in_ = Vec::Zero(1);    // admittance input

  std::string failure_;
  long steps_ = 0;
};

std::unique_ptr<Engine> make_mujoco_engine(std::shared_ptr<const MujocoScene> scene,
                                           const SimSetup& sc, double arm_mass = 0.0);

}  // namespace phrisim
