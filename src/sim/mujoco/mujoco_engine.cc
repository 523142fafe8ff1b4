#include "sim/mujoco/mujoco_engine.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/numfmt.h"

namespace phrisim {

namespace {
using Mat36 = Eigen::Matrix<double, 3, 6, Eigen::RowMajor>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// The task axes of the scenario: sim.axis in 1 DOF, sim.axes otherwise.
std::vector<std::string> task_axis_names(const SimSetup& sc) {
  return sc.dof() == 1 ? std::vector<std::string>{sc.sim.axis} : sc.sim.axes;
}

// Index of a task axis name in [x, y, z, rx, ry, rz].
int axis_index(const std::string& name) {
  static const std::array<const char*, 6> names = {"x", "y", "z", "rx", "ry", "rz"};
  for (int i = 0; i < 6; ++i)
    if (name == names[static_cast<size_t>(i)]) return i;
  throw std::logic_error("axis_index: '" + name + "' passed check_axes");
}

std::string fmt_list(const Vec& x) {
  std::string t = "[";
  for (Eigen::Index i = 0; i < x.size(); ++i) t += (i ? ", " : "") + fmt_double(x(i));
  return t + "]";
}

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0, -w(2), w(1), w(2), 0, -w(0), -w(1), w(0), 0;
  return W;
}

// SO(3) exponential and logarithm (rotation vectors), and the left Jacobian J_l(phi) with
// d/dt Exp(phi) = hat(J_l(phi) dphi/dt) Exp(phi), and its inverse. Series below 1e-4 rad,
// where the closed forms lose digits.
Eigen::Matrix3d exp_so3(const Eigen::Vector3d& phi) {
  const double th = phi.norm();
  if (th == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(th, phi / th).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d left_jacobian(const Eigen::Vector3d& phi) {
  const double th = phi.norm(), t2 = th * th;
  const double a = th < 1e-4 ? 0.5 - t2 / 24 : (1 - std::cos(th)) / t2;
  const double b = th < 1e-4 ? 1.0 / 6 - t2 / 120 : (th - std::sin(th)) / (t2 * th);
  const Eigen::Matrix3d P = hat(phi);
  return Eigen::Matrix3d::Identity() + a * P + b * P * P;
}

Eigen::Matrix3d left_jacobian_inverse(const Eigen::Vector3d& phi) {
  const double th = phi.norm(), t2 = th * th;
  const double c = th < 1e-4 ? 1.0 / 12 + t2 / 720
                             : (1 - 0.5 * th * std::cos(0.5 * th) / std::sin(0.5 * th)) / t2;
  const Eigen::Matrix3d P = hat(phi);
  return Eigen::Matrix3d::Identity() - 0.5 * P + c * P * P;
}

// Rotation vector of R for small angles: vee(R - R')/2 = sin(theta) * axis. phrisim holds the
// orientation within milliradians, where this differs from theta * axis by theta^3 / 6.
Eigen::Vector3d small_rotation(const Eigen::Matrix3d& R) {
  return 0.5 * Eigen::Vector3d(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
}

}  // namespace

MujocoEngine::MujocoEngine(std::shared_ptr<const MujocoScene> scene, const SimSetup& sc,
                           const MujocoLimits& limits)
    : scene_(std::move(scene)),
      limits_(limits),
      admittance_(sc.plant.M, sc.plant.D, sc.plant.K, sc.sim.dt),
      h_(sc.sim.dt),
      sensor_(sc.sim.sensor),
      noise_(sc.sim.sensor.seed) {
  if (!scene_) throw RunError("mujoco engine: no scene");
  install_mujoco_handlers();
  ScopedMujocoMessages route(messages_);
  throw_problems("", check_sensor(sensor_));
  n_ = sc.dof();
  throw_problems("", check_axes(sc.sim, n_));  // then axis_index finds each, once
  const std::vector<std::string> names = task_axis_names(sc);
  std::vector<int> index;
  axes_text_.clear();
  for (const std::string& a : names) {
    index.push_back(axis_index(a));
    axes_text_ += (axes_text_.empty() ? "" : ", ") + a;
  }
  if (sc.task.z0.size() != 2 * n_ || !sc.task.z0.allFinite())
    throw InputError("task.z0: error: must be " + std::to_string(2 * n_) +
                     " finite numbers for a " + std::to_string(n_) + "-DOF task");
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

  // The start pose: the keyframe's handle pose. The base frame gives the task axes.
  mj_fwdPosition(m_, d);
  base_pos_ = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * ids_.base_body);
  base_R_ =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * ids_.base_body);
  for (int i : index) {
    axes_.push_back(base_R_.col(i % 3));
    rotation_.push_back(i >= 3);
    base_coord_.push_back(i % 3);
    has_rotation_ = has_rotation_ || i >= 3;
  }
  filtered_ = Vec::Zero(n_);
  f_task_ = Vec::Zero(n_);
  f_in_ = Vec::Zero(n_);
  z_ = Vec::Zero(2 * n_);
  p0_ = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ids_.handle_site);
  R0_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                       9 * ids_.handle_site);
  read_state();
  {
    const Mat6 A = J_ * J_.transpose();
    manip0_ = std::sqrt(std::max(A.determinant(), 0.0));
  }

  // A start displaced by z0: Newton's method on the pose, then the velocity through J^-1.
  const Vec x0 = sc.task.z0.head(n_), v0 = sc.task.z0.tail(n_);
  if (!x0.isZero(0)) {
    Eigen::Vector3d p_target;
    Eigen::Matrix3d R_target;
    target_pose(x0, p_target, R_target);
    double err = 0;
    for (int it = 0; it < 50; ++it) {
      Vec6 e;
      e.head<3>() = p_target - pos_;
      e.tail<3>() = has_rotation_ ? log_so3(R_target * R_.transpose())
                                  : small_rotation(R_target * R_.transpose());
      err = e.norm();
      if (err < 1e-13) break;
      const Vec6 dq = J_.fullPivLu().solve(e);
      for (int i = 0; i < kUr5Joints; ++i) d->qpos[ids_.qpos_adr[static_cast<size_t>(i)]] += dq(i);
      mj_fwdPosition(m_, d);
      read_state();
    }
    if (!(err < 1e-9))
      throw RunError("task.z0: the start pose " + fmt_list(x0) + " along [" + axes_text_ +
                     "] is outside the UR5's workspace");
  }
  if (!v0.isZero(0)) {
    Vec6 tw = Vec6::Zero();
    const Eigen::Vector3d phi_b = base_R_.transpose() * log_so3(R_ * R0_.transpose());
    Eigen::Vector3d phidot_b = Eigen::Vector3d::Zero();
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<size_t>(i);
      if (rotation_[k])
        phidot_b(base_coord_[k]) += v0(i);
      else
        tw.head<3>() += v0(i) * axes_[k];
    }
    if (has_rotation_) tw.tail<3>() = base_R_ * (left_jacobian(phi_b) * phidot_b);
    const Vec6 qd = J_.fullPivLu().solve(tw);
    for (int i = 0; i < kUr5Joints; ++i) d->qvel[ids_.dof_adr[static_cast<size_t>(i)]] = qd(i);
  }
  mj_step1(m_, d);
  read_state();
  admittance_.reset(x0, v0);

  filter_gain_ = sensor_.filter_tau > 0 ? -std::expm1(-h_ / sensor_.filter_tau) : 1.0;
  tau_.setZero();
  if (!check_state()) throw RunError("mujoco engine: the start state is invalid: " + failure_);
}

void MujocoEngine::target_pose(const Vec& x, Eigen::Vector3d& p, Eigen::Matrix3d& R) const {
  p = p0_;
  Eigen::Vector3d phi = Eigen::Vector3d::Zero();
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    if (rotation_[k])
      phi += x(i) * axes_[k];
    else
      p += x(i) * axes_[k];
  }
  R = has_rotation_ ? Eigen::Matrix3d(exp_so3(phi) * R0_) : R0_;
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
  omega_ = J_.bottomRows<3>() * qd_;
  Eigen::Vector3d phi_b = Eigen::Vector3d::Zero(), phidot_b = Eigen::Vector3d::Zero();
  if (has_rotation_) {
    phi_b = base_R_.transpose() * log_so3(R_ * R0_.transpose());
    phidot_b = left_jacobian_inverse(phi_b) * (base_R_.transpose() * omega_);
  }
  const Eigen::Vector3d dp = pos_ - p0_;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    if (rotation_[k]) {
      z_(i) = phi_b(base_coord_[k]);
      z_(n_ + i) = phidot_b(base_coord_[k]);
    } else {
      z_(i) = axes_[k].dot(dp);
      z_(n_ + i) = axes_[k].dot(vel_);
    }
  }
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
  if (arm_mass_ > 0)
    acc_ = acc + Eigen::Vector3d(m_->opt.gravity[0], m_->opt.gravity[1],
                                 m_->opt.gravity[2]);  // cacc carries -g
  // The torque likewise, about the site (= the centre of mass): I alpha + omega x I omega =
  // T_wrist + T_human, with the handle's inertia in the world frame.
  Eigen::Vector3d t_human = Eigen::Vector3d::Zero();
  if (has_rotation_) {
    const Eigen::Vector3d t_wrist = R_ * Eigen::Vector3d(d->sensordata + ids_.torque_adr);
    const Eigen::Matrix3d Ri =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->ximat + 9 * b);
    const Eigen::Matrix3d I_w =
        Ri * Eigen::Vector3d(m_->body_inertia + 3 * b).asDiagonal() * Ri.transpose();
    t_human = I_w * alpha + omega.cross(I_w * omega) - t_wrist;
  }

  // The reading in task coordinates, with the sensor's imperfections per component.
  f_world_ = f_human;
  t_world_ = t_human;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    const double raw = axes_[k].dot(rotation_[k] ? t_human : f_human);
    double f = raw + sensor_.bias;
    if (sensor_.noise_std > 0) f += sensor_.noise_std * noise_();
    if (sensor_.filter_tau > 0) {
      filtered_(i) += filter_gain_ * (f - filtered_(i));  // starts at rest, like the sensor
      f = filtered_(i);
    }
    if (sensor_.deadband > 0)
      f = std::abs(f) <= sensor_.deadband ? 0.0 : f - std::copysign(sensor_.deadband, f);
    f_task_(i) = f;
    (rotation_[k] ? t_world_ : f_world_) += (f - raw) * axes_[k];
  }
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
  double travel = 0, turn = 0;
  for (int i = 0; i < n_; ++i) (rotation_[static_cast<size_t>(i)] ? turn : travel) += z_(i) * z_(i);
  travel = std::sqrt(travel);
  turn = std::sqrt(turn);
  if (travel > limits_.max_travel)
    return fail("left the workspace: displacement " + fmt_double(travel) + " m along [" +
                axes_text_ + "] (limit " + fmt_double(limits_.max_travel) + " m)");
  if (turn > limits_.max_rotation)
    return fail("left the workspace: rotation " + fmt_double(turn) + " rad about [" + axes_text_ +
                "] (limit " + fmt_double(limits_.max_rotation) + " rad)");
  return true;
}

bool MujocoEngine::step(const Vec& u_h, const Vec& u_r) {
  if (!failure_.empty()) return false;
  if (u_h.size() != n_ || u_r.size() != n_)
    return fail("efforts must have " + std::to_string(n_) + " entries each");
  if (!u_h.allFinite() || !u_r.allFinite()) return fail("an effort is NaN or Inf");
  mjData* d = d_.get();
  ScopedMujocoMessages route(messages_);
  try {
    // 1. The human pushes the handle (the wrench acts at its centre of mass = the sensor site).
    Eigen::Map<Vec6> xf(d->xfrc_applied + 6 * ids_.handle_body);
    xf.setZero();
    for (int i = 0; i < n_; ++i) {
      const auto k = static_cast<size_t>(i);
      (rotation_[k] ? xf.tail<3>() : xf.head<3>()) += u_h(i) * axes_[k];
      if (arm_mass_ > 0 && !rotation_[k]) xf.head<3>() -= arm_mass_ * axes_[k].dot(acc_) * axes_[k];
    }
    // 2. The admittance reference over this step, from the measured force and the robot's effort.
    f_in_ = f_task_ + u_r;
    const Vec& s = admittance_.update(f_in_);
    // 3. The Cartesian target at the end of the step: moved along the task axes, all else held.
    Eigen::Vector3d p_target;
    Eigen::Matrix3d R_target;
    target_pose(s.head(n_), p_target, R_target);
    Vec6 e;
    e.head<3>() = p_target - pos_;
    e.tail<3>() = small_rotation(R_target * R_.transpose());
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
    if (has_rotation_) tau_ -= J_.bottomRows<3>().transpose() * t_world_;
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
    const double rot_err = small_rotation(R_target * R_.transpose()).norm();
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
  if (has_rotation_)
    for (const char* a : {"x", "y", "z"}) c.push_back(std::string("m_meas_") + a);
  for (int i = 1; i <= n_; ++i) c.push_back("x_ref_" + std::to_string(i));
  for (int i = 1; i <= n_; ++i) c.push_back("v_ref_" + std::to_string(i));
  for (int i = 1; i <= kUr5Joints; ++i) c.push_back("tau_" + std::to_string(i));
  return c;
}

void MujocoEngine::extra_values(std::vector<double>& out) const {
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(q_(i));
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(qd_(i));
  for (int i = 0; i < 3; ++i) out.push_back(f_world_(i));
  if (has_rotation_)
    for (int i = 0; i < 3; ++i) out.push_back(t_world_(i));
  for (int i = 0; i < 2 * n_; ++i) out.push_back(admittance_.state()(i));
  for (int i = 0; i < kUr5Joints; ++i) out.push_back(tau_(i));
}

std::vector<double> MujocoEngine::joint_positions() const {
  return std::vector<double>(q_.data(), q_.data() + kUr5Joints);
}

std::unique_ptr<Engine> make_mujoco_engine(std::shared_ptr<const MujocoScene> scene,
                                           const SimSetup& sc, double arm_mass) {
  auto e = std::make_unique<MujocoEngine>(std::move(scene), sc);
  e->set_arm_mass(arm_mass);
  return e;
}

}  // namespace phrisim
