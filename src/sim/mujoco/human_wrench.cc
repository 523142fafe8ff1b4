#include "sim/mujoco/human_wrench.h"

namespace phrisim {

HandleWrench human_wrench(const mjModel& m, const mjData& d, const Ur5Ids& ids) {
  using RowMat3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
  const Eigen::Vector3d pos(d.site_xpos + 3 * ids.handle_site);
  const Eigen::Matrix3d R = Eigen::Map<const RowMat3>(d.site_xmat + 9 * ids.handle_site);
  // The sensor gives the force of the wrist on the handle in the site frame.
  const Eigen::Vector3d f_site(d.sensordata + ids.force_adr);
  const Eigen::Vector3d f_wrist = R * f_site;
  // The handle's acceleration from MuJoCo's com-based cacc/cvel (what mj_objectAcceleration
  // computes, without its cost in MuJoCo 2.2): a = a_c + alpha x r + omega x (v_c + omega x r).
  // cacc carries -gravity, so m * acc is m (a - g).
  const int b = ids.handle_body;
  const Eigen::Vector3d r = pos - Eigen::Vector3d(d.subtree_com + 3 * m.body_rootid[b]);
  const Eigen::Vector3d omega(d.cvel + 6 * b), v_c(d.cvel + 6 * b + 3);
  const Eigen::Vector3d alpha(d.cacc + 6 * b), a_c(d.cacc + 6 * b + 3);
  const Eigen::Vector3d acc = a_c + alpha.cross(r) + omega.cross(v_c + omega.cross(r));
  HandleWrench w;
  w.force = ids.handle_mass * acc - f_wrist;
  w.acceleration = acc + Eigen::Vector3d(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]);
  // The torque about the site (= the centre of mass), with the handle's inertia in the world
  // frame.
  const Eigen::Vector3d t_wrist = R * Eigen::Vector3d(d.sensordata + ids.torque_adr);
  const Eigen::Matrix3d Ri = Eigen::Map<const RowMat3>(d.ximat + 9 * b);
  const Eigen::Matrix3d I_w =
      Ri * Eigen::Vector3d(m.body_inertia + 3 * b).asDiagonal() * Ri.transpose();
  w.torque = I_w * alpha + omega.cross(I_w * omega) - t_wrist;
  return w;
}

}  // namespace phrisim
