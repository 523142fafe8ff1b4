#include "sim/mujoco/mujoco_engine.h"

#include <cmath>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {

namespace {
using Mat36 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

Eigen::Vector3d axis_vector(const std::string& axis) {
  if (axis == "x") return Eigen::Vector3d::UnitX();
  if (axis == "y") return Eigen::Vector3d::UnitY();
  if (axis == "z") return Eigen::Vector3d::UnitZ();
  throw InputError("sim.axis: error: must be x, y or z for the mujoco engine (got '" + axis + "')");
}

// Rotation vector of R for small angles: vee(R - R')/2 = sin(theta) * axis. phrisim holds the
// orientation within milliradians, where this differs from theta * axis by theta^3 / 6.
Eigen::Vector3d small_rotation(const Eigen::Matrix3d& R) {
  return 0.5 * Eigen::Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
}

void check_sensor(const SensorSpec& s) {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw InputError(std::string("sim.sensor.") + what);
  };
  need(std::isfinite(s.noise_std) && s.noise_std >= 0, "noise_std: error: must be >= 0 (N)");
  need(std::isfinite(s.bias), "bias: error: must be finite (N)");
  need(std::isfinite(s.filter_tau) && s.filter_tau >= 0, "filter_tau: error: must be >= 0 (s)");
  need(std::isfinite(s.deadband) && s.deadband >= 0, "deadband: error: must be >= 0 (N)");
}

const Plant& one_dof_plant(const Scenario& sc) {
  if (sc.dof() != 1)
    throw InputError("plant.dof: error: the mujoco engine runs a 1-DOF task along sim.axis (got " +
                     std::to_string(sc.dof()) + " DOF)");
  return sc.plant;
}
}  // namespace

MujocoEngine::MujocoEngine(std::shared_ptr<const MujocoScene> scene, const Scenario& sc,
                           const MujocoLimits& limits)
    : scene_(std::move(scene)),
      limits_(limits),
      admittance_(one_dof_plant(sc).M, sc.plant.D, sc.plant.K, sc.sim.dt),
      h_(sc.sim.dt),
      sensor_(sc.sim.sensor),
      rng_(sc.sim.sensor.seed) {
  if (!scene_) throw RunError("mujoco engine: no scene");
  install_mujoco_handlers();
  ScopedMujocoMessages route(messages_);
  check_sensor(sensor_);
  axis_name_ = sc.sim.axis;
  const Eigen::Vector3d axis_base = axis_vector(sc.sim.axis);
  if (sc.task.z0.size() != 2 || !sc.task.z0.allFinite())
    throw InputError("task.z0: error: must be 2 finite numbers for a 1-DOF task");
  ids_ = scene_->ids();

  // The shared model stays untouched; a run with another timestep gets its own copy.
  m_ = scene_->model();
  if (m_->opt.timestep != h_) {
    own_model_.reset(mj_copyModel(nullptr, m_));
    if (!own_model_) throw RunError("mujoco engine: cannot copy the model");
    own_model_->opt.timestep = h_;
    m_ = own_model_.get();
  }
  d_.reset(mj_makeData(m_));
  if (!d_) throw RunError("mujoco engine: cannot allocate mjData");
  mjData* d = d_.get();
  mj_resetDataKeyframe(m_, d, ids_.home_key);

  // The start pose: the keyframe's handle pose. The base frame gives the task axis.
  mj_fwdPosition(m_, d);
  base_pos_ = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * ids_.base_body);
  base_R_ =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * ids_.base_body);
  axis_ = base_R_ * axis_base;
  read_state();
  p0_ = pos_;
  R0_ = R_;
  {
    const Mat6 A = J_ * J_.transpose();
    manip0_ = std::sqrt(std::max(A.determinant(), 0.0));
  }

  // A start displaced by z0: Newton's method on the pose, then the velocity through J^-1.
  const double x0 = sc.task.z0(0), v0 = sc.task.z0(1);
  if (x0 != 0.0) {
    const Eigen::Vector3d target = p0_ + x0 * axis_;
    for (int it = 0; it < 50; ++it) {
      Vec6 e;
      e.head<3>() = target - pos_;
      e.tail<3>() = small_rotation(R0_ * R_.transpose());
      if (e.norm() < 1e-13) break;
      const Vec6 dq = J_.fullPivLu().solve(e);
      for (int i = 0; i < kUr5Joints; ++i) d->qpos[ids_.qpos_adr[static_cast<size_t>(i)]] += dq(i);
      mj_fwdPosition(m_, d);
      read_state();
    }
    if ((pos_ - target).norm() > 1e-9)
      throw RunError("task.z0: the start displacement " + fmt_double(x0) + " m along " +
                     axis_name_ + " is outside the UR5's workspace");
  }
  if (v0 != 0.0) {
    Vec6 tw = Vec6::Zero();
    tw.head<3>() = v0 * axis_;
    const Vec6 qd = J_.fullPivLu().solve(tw);
    for (int i = 0; i < kUr5Joints; ++i) d->qvel[ids_.dof_adr[static_cast<size_t>(i)]] = qd(i);
  }
  mj_step1(m_, d);
  read_state();
  admittance_.reset(sc.task.z0.head(1), sc.task.z0.tail(1));

  filter_gain_ = sensor_.filter_tau > 0 ? -std::expm1(-h_ / sensor_.filter_tau) : 1.0;
  tau_.setZero();
  if (!check_state()) throw RunError("mujoco engine: the start state is invalid: " + failure_);
}

void MujocoEngine::read_state() {
  const mjData* d = d_.get();
  Mat36 jp, jr;
  mj_jacSite(m_, d, jp.data(), jr.data(), ids_.handle_site);
  J_.topRows<3>() = jp;
  J_.bottomRows<3>() = jr;
  pos_ = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ids_.handle_site);
  R_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                      9 * ids_.handle_site);
  for (int i = 0; i < kUr5Joints; ++i) {
    const auto k = static_cast<size_t>(i);
    q_(i) = d->qpos[ids_.qpos_adr[k]];
    qd_(i) = d->qvel[ids_.dof_adr[k]];
  }
  vel_ = J_.topRows<3>() * qd_;
  z_(0) = axis_.dot(pos_ - p0_);
  z_(1) = axis_.dot(vel_);
}

void MujocoEngine::read_force() {
  const mjData* d = d_.get();
  // The sensor gives the force of the wrist on the handle in the site frame; the handle's own
  // weight and inertia are removed with its acceleration (MuJoCo's cacc carries -gravity), so
  // what remains is the human's force: m (a - g) = F_wrist + F_human.
  const Eigen::Vector3d f_site(d->sensordata + ids_.force_adr);
  const Eigen::Vector3d f_wrist = R_ * f_site;  // R_ is still the orientation the sensor used
  // The handle's acceleration from MuJoCo's com-based cacc/cvel (what mj_objectAcceleration
  // computes, without its cost in MuJoCo 2.2): a = a_c + alpha x r + omega x (v_c + omega x r).
  const int b = ids_.handle_body;
  const Eigen::Vector3d r = pos_ - Eigen::Vector3d(d->subtree_com + 3 * m_->body_rootid[b]);
  const Eigen::Vector3d omega(d->cvel + 6 * b), v_c(d->cvel + 6 * b + 3);
  const Eigen::Vector3d alpha(d->cacc + 6 * b), a_c(d->cacc + 6 * b + 3);
  const Eigen::Vector3d acc = a_c + alpha.cross(r) + omega.cross(v_c + omega.cross(r));
  const Eigen::Vector3d f_human = ids_.handle_mass * acc - f_wrist;

  const double raw = axis_.dot(f_human);
  double f = raw + sensor_.bias;
  if (sensor_.noise_std > 0) f += sensor_.noise_std * noise_(rng_);
  if (sensor_.filter_tau > 0) {
    if (!filter_started_) filtered_ = 0.0;  // the filter starts at rest, like the sensor
    filter_started_ = true;
    filtered_ += filter_gain_ * (f - filtered_);
    f = filtered_;
  }
  if (sensor_.deadband > 0)
    f = std::abs(f) <= sensor_.deadband ? 0.0 : f - std::copysign(sensor_.deadband, f);
  f_axis_(0) = f;
  f_world_ = f_human + (f - raw) * axis_;
}

bool MujocoEngine::fail(std::string reason) {
  failure_ = std::move(reason);
  return false;
}

bool MujocoEngine::check_state() {
  const mjData* d = d_.get();
  for (int w : {mjWARN_BADQACC, mjWARN_BADQVEL, mjWARN_BADQPOS, mjWARN_BADCTRL})
    if (d->warning[w].number > 0)
      return fail("MuJoCo found NaN, Inf or a huge value in its state (warning " +
                  std::to_string(w) + ") and reset the simulation");
  if (!q_.allFinite() || !qd_.allFinite() || !pos_.allFinite())
    return fail("the simulation produced NaN or Inf");
  for (int i = 0; i < kUr5Joints; ++i) {
    const auto k = static_cast<size_t>(i);
    if (q_(i) < ids_.q_min[k] + limits_.joint_margin ||
        q_(i) > ids_.q_max[k] - limits_.joint_margin)
      return fail(std::string("joint ") + kUr5JointNames[k] +
                  " reached its limit (q = " + fmt_double(q_(i)) + " rad)");
    if (std::abs(qd_(i)) > kUr5VelocityLimits[k])
      return fail(std::string("joint ") + kUr5JointNames[k] + " exceeded its velocity limit (" +
                  fmt_double(qd_(i)) + " rad/s, limit " + fmt_double(kUr5VelocityLimits[k]) + ")");
  }
  if (std::abs(z_(0)) > limits_.max_travel)
    return fail("left the workspace: displacement " + fmt_double(z_(0)) + " m along " + axis_name_ +
                " (limit " + fmt_double(limits_.max_travel) + " m)");
  return true;
}

bool MujocoEngine::step(const Vec& u_h, const Vec& u_r) {
  if (!failure_.empty()) return false;
  if (u_h.size() != 1 || u_r.size() != 1) return fail("efforts must have 1 entry each");
  if (!std::isfinite(u_h(0)) || !std::isfinite(u_r(0))) return fail("an effort is NaN or Inf");
  mjData* d = d_.get();
  ScopedMujocoMessages route(messages_);
  try {
    // 1. The human pushes the handle (the force acts at its centre of mass = the sensor site).
    mjtNum* xf = d->xfrc_applied + 6 * ids_.handle_body;
    for (int i = 0; i < 3; ++i) {
      xf[i] = u_h(0) * axis_(i);
      xf[3 + i] = 0.0;
    }
    // 2. The admittance reference over this step, from the measured force and the robot's effort.
    f_in_(0) = f_axis_(0) + u_r(0);
    const Vec& s = admittance_.update(f_in_);
    // 3. The Cartesian target at the end of the step: moved along the axis, all else held.
    const Eigen::Vector3d p_target = p0_ + s(0) * axis_;
    Vec6 e;
    e.head<3>() = p_target - pos_;
    e.tail<3>() = small_rotation(R0_ * R_.transpose());
    // 4. Joint velocity reference through the damped pseudo-inverse J'(JJ' + lambda^2 I)^-1.
    Mat6 A = J_ * J_.transpose();
    A.diagonal().array() += limits_.damping_lambda * limits_.damping_lambda;
    const Eigen::LLT<Mat6> llt(A);
    if (llt.info() != Eigen::Success) return fail("the Jacobian became singular");
    const double manip = llt.matrixLLT().diagonal().prod();  // ~ sqrt(det(JJ'))
    if (manip < limits_.min_manipulability * manip0_)
      return fail("near a singularity: manipulability fell to " + fmt_double(manip / manip0_) +
                  " of the start pose's");
    const Vec6 qd_ref = J_.transpose() * llt.solve(e) / h_;
    // 5. Computed torque that lands on qd_ref after MuJoCo's semi-implicit Euler step, with the
    //    measured human force compensated (it acts at the site: J' f).
    Vec6 qdd = (qd_ref - qd_) / h_;
    Vec6 Mqdd;
    mj_mulM(m_, d, Mqdd.data(), qdd.data());
    const Vec6 bias =
        Eigen::Map<const Vec6>(d->qfrc_bias) - Eigen::Map<const Vec6>(d->qfrc_passive);
    tau_ = Mqdd + bias - J_.topRows<3>().transpose() * f_world_;
    for (int i = 0; i < kUr5Joints; ++i) {
      const auto k = static_cast<size_t>(i);
      if (!std::isfinite(tau_(i))) return fail("the joint torques became NaN or Inf");
      if (std::abs(tau_(i)) > ids_.torque_limit[k] * (1 + limits_.torque_tolerance))
        return fail(std::string("torque saturation: joint ") + kUr5JointNames[k] + " needs " +
                    fmt_double(tau_(i)) + " Nm, rating " + fmt_double(ids_.torque_limit[k]) +
                    " Nm");
      d->ctrl[ids_.actuator[k]] = tau_(i);
    }
    mj_step2(m_, d);
    read_force();
    mj_step1(m_, d);
    read_state();
    ++steps_;
    if (!check_state()) return false;
    const double pos_err = (p_target - pos_).norm();
    if (pos_err > limits_.max_position_error)
      return fail("lost track of the reference: position error " + fmt_double(pos_err) + " m");
    const double rot_err = small_rotation(R0_ * R_.transpose()).norm();
    if (rot_err > limits_.max_orientation_error)
      return fail("lost the orientation: error " + fmt_double(rot_err) + " rad");
    return true;
  } catch (const MujocoError& err) {
    return fail(err.what());
  }
}

std::vector<std::string> MujocoEngine::extra_columns() const {
  std::vector<std::string> c;
  for (int i = 1; i <= kUr5Joints; ++i) c.push_back("q_" + std::to_string(i));
  for (int i = 1; i <= kUr5Joints; ++i) c.push_back("qd_" + std::to_string(i));
  for (const char* a : {"x", "y", "z"}) c.push_back(std::string("f_meas_") + a);
  c.push_back("x_ref_1");
  c.push_back("v_ref_1");
  for (int i = 1; i <= kUr5Joints; ++i) c.push_back("tau_" + std::to_string(i));
  return c;
}

void MujocoEngine::extra_values(std::vector<double>& out) const {
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(q_(i));
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(qd_(i));
  for (int i = 0; i < 3; ++i) out.push_back(f_world_(i));
  out.push_back(admittance_.state()(0));
  out.push_back(admittance_.state()(1));
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(tau_(i));
}

std::vector<double> MujocoEngine::joint_positions() const {
  return std::vector<double>(q_.data(), q_.data() + kUr5Joints);
}

std::unique_ptr<Engine> make_mujoco_engine(std::shared_ptr<const MujocoScene> scene,
                                           const Scenario& sc) {
  return std::make_unique<MujocoEngine>(std::move(scene), sc);
}

}  // namespace phrisim
