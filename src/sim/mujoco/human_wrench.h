// The human's wrench on the handle, recovered from the wrist's force/torque sensor (a free
// function on MuJoCo's model and data, in the style of Pinocchio's algorithms).
#pragma once
#include <mujoco/mujoco.h>
#include <Eigen/Dense>

#include "sim/mujoco/mujoco_scene.h"

namespace phrisim {

struct HandleWrench {
  Eigen::Vector3d force;         // N, world frame, at the handle's centre of mass (the site)
  Eigen::Vector3d torque;        // N m, world frame, about the same point
  Eigen::Vector3d acceleration;  // m/s^2, the handle's linear acceleration (world)
};

// What the human applies to the handle, from the sensor's reading of the wrist's wrench on it
// minus the handle's own weight and inertia (Newton-Euler on the handle body):
//   m (a - g) = F_wrist + F_human,  I alpha + omega x I omega = T_wrist + T_human.
// Call it after the acceleration stage (mj_step2 or mj_forward), while site_xpos/site_xmat
// still hold the pose the sensor was computed at.
HandleWrench human_wrench(const mjModel& m, const mjData& d, const Ur5Ids& ids);

}  // namespace phrisim
