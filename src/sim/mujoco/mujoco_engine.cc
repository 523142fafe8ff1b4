#include "sim/mujoco/mujoco_engine.h"

#include <algorithm>
#include <cmath>

#include "common/error.h"
#include "common/numfmt.h"
#include "sim/mujoco/human_wrench.h"
#include "sim/so3.h"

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

}  // namespace

// The construction in named steps; each reads only what the steps before it set.
MujocoEngine::MujocoEngine(std::shared_ptr<const MujocoScene> scene, const SimSetup& sc,
                           const MujocoLimits& limits)
    : scene_(std::move(scene)),
      limits_(limits),
      admittance_(sc.plant.M, sc.plant.D, sc.plant.K, sc.sim.dt),
      h_(sc.sim.dt),
      sensor_(sc.sim.sensor, sc.dof(), sc.sim.dt) {
  if (!scene_) throw RunError("mujoco engine: no scene");
  install_mujoco_handlers();
  ScopedMujocoMessages route(messages_);
  n_ = sc.dof();
  const std::vector<int> axis_ids = parse_axes(sc);
  if (sc.task.z0.size() != 2 * n_ || !sc.task.z0.allFinite())
    throw InputError("task.z0: error: must be " + std::to_string(2 * n_) +
                     " finite numbers for a " + std::to_string(n_) + "-DOF task");
  ids_ = scene_->ids();
  make_data();
  read_home_pose(axis_ids);
  // A start displaced by z0: Newton's method on the pose, then the velocity through J^-1.
  const Vec x0 = sc.task.z0.head(n_), v0 = sc.task.z0.tail(n_);
  if (!x0.isZero(0)) move_to_start_pose(x0);
  if (!v0.isZero(0)) set_start_velocity(v0);
  mj_step1(m_, d_.get());
  read_state();
  admittance_.reset(x0, v0);

  tau_.setZero();
  if (!check_state()) throw RunError("mujoco engine: the start state is invalid: " + failure_);
}

std::vector<int> MujocoEngine::parse_axes(const SimSetup& sc) {
  throw_problems("", check_axes(sc.sim, n_));  // then axis_index finds each, once
  std::vector<int> index;
  axes_text_.clear();
  for (const std::string& a : task_axis_names(sc)) {
    index.push_back(axis_index(a));
    axes_text_ += (axes_text_.empty() ? "" : ", ") + a;
  }
  return index;
}

void MujocoEngine::make_data() {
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
  mj_resetDataKeyframe(m_, d_.get(), ids_.home_key);
}

void MujocoEngine::read_home_pose(const std::vector<int>& axis_ids) {
  // The start pose: the keyframe's handle pose. The base frame gives the task axes.
  const mjData* d = d_.get();
  mj_fwdPosition(m_, d_.get());
  base_pos_ = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * ids_.base_body);
  base_R_ =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * ids_.base_body);
  for (int i : axis_ids) {
    axes_.push_back(base_R_.col(i % 3));
    rotation_.push_back(i >= 3);
    base_coord_.push_back(i % 3);
    has_rotation_ = has_rotation_ || i >= 3;
  }
  f_true_ = Vec::Zero(n_);
  f_task_ = Vec::Zero(n_);
  f_in_ = Vec::Zero(n_);
  z_ = Vec::Zero(2 * n_);
  p0_ = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ids_.handle_site);
  R0_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                       9 * ids_.handle_site);
  read_state();
  const Mat6 A = J_ * J_.transpose();
  manip0_ = std::sqrt(std::max(A.determinant(), 0.0));
}

void MujocoEngine::move_to_start_pose(const Vec& x0) {
  mjData* d = d_.get();
  Eigen::Vector3d p_target;
  Eigen::Matrix3d R_target;
  target_pose(x0, p_target, R_target);
  double err = 0;
  for (int it = 0; it < 50; ++it) {
    Vec6 e;
    e.head<3>() = p_target - pos_;
    e.tail<3>() = has_rotation_ ? so3::log(R_target * R_.transpose())
                                : so3::small_rotation(R_target * R_.transpose());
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

void MujocoEngine::set_start_velocity(const Vec& v0) {
  // The task rates: linear velocity along the position axes, dphi/dt = J_l(phi)^-1 omega.
  Vec6 tw = Vec6::Zero();
  const Eigen::Vector3d phi_b = base_R_.transpose() * so3::log(R_ * R0_.transpose());
  Eigen::Vector3d phidot_b = Eigen::Vector3d::Zero();
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    if (rotation_[k])
      phidot_b(base_coord_[k]) += v0(i);
    else
      tw.head<3>() += v0(i) * axes_[k];
  }
  if (has_rotation_) tw.tail<3>() = base_R_ * (so3::left_jacobian(phi_b) * phidot_b);
  const Vec6 qd = J_.fullPivLu().solve(tw);
  for (int i = 0; i < kUr5Joints; ++i) d_->qvel[ids_.dof_adr[static_cast<size_t>(i)]] = qd(i);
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
  R = has_rotation_ ? Eigen::Matrix3d(so3::exp(phi) * R0_) : R0_;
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
    phi_b = base_R_.transpose() * so3::log(R_ * R0_.transpose());
    phidot_b = so3::left_jacobian_inverse(phi_b) * (base_R_.transpose() * omega_);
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
  const HandleWrench w = human_wrench(*m_, *d_, ids_);
  const Eigen::Vector3d& f_human = w.force;
  const Eigen::Vector3d t_human = has_rotation_ ? w.torque : Eigen::Vector3d::Zero();
  acc_ = w.acceleration;  // read only with an arm mass

  // The reading in task coordinates, with the sensor's imperfections per component.
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    f_true_(i) = axes_[k].dot(rotation_[k] ? t_human : f_human);
  }
  f_task_ = sensor_.read(f_true_);
  f_world_ = f_human;
  t_world_ = t_human;
  for (int i = 0; i < n_; ++i) {
    const auto k = static_cast<size_t>(i);
    (rotation_[k] ? t_world_ : f_world_) += (f_task_(i) - f_true_(i)) * axes_[k];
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
    e.tail<3>() = so3::small_rotation(R_target * R_.transpose());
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
    const double rot_err = so3::small_rotation(R_target * R_.transpose()).norm();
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
