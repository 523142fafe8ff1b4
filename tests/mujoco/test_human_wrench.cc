// human_wrench: recovers the wrench applied to the handle (xfrc_applied) from the wrist sensor,
// whatever the arm's state and torques (Newton-Euler on the handle), and the handle's
// acceleration agrees with MuJoCo's own mj_objectAcceleration.
#include "sim/mujoco/human_wrench.h"

#include <gtest/gtest.h>

#include "support/ur5_scene.h"

namespace phrisim {
namespace {

struct HumanWrench : support::Ur5SceneTest {};

TEST_F(HumanWrench, RecoversTheAppliedWrenchAndTheHandleAcceleration) {
  const mjModel& m = *scene->model();
  const Ur5Ids& ids = scene->ids();
  MjDataPtr data(mj_makeData(&m));
  mjData& d = *data;
  const Eigen::Vector3d forces[] = {{0, 0, 0}, {12, -4, 7}, {-30, 25, -2}};
  const Eigen::Vector3d torques[] = {{0, 0, 0}, {0.5, 1.2, -0.8}, {-2, 0.3, 1.5}};
  for (int c = 0; c < 3; ++c) {
    mj_resetDataKeyframe(&m, &d, ids.home_key);
    // An arbitrary state and arbitrary motor torques: the wrench must not depend on them.
    for (int i = 0; i < kUr5Joints; ++i) {
      const auto k = static_cast<size_t>(i);
      d.qpos[ids.qpos_adr[k]] += 0.1 * (c + 1) * (i % 2 ? 1 : -1);
      d.qvel[ids.dof_adr[k]] = 0.3 * (c - 1) + 0.1 * i;
      d.ctrl[ids.actuator[k]] = 5.0 * (i - 2.5) * (c + 1);
    }
    Eigen::Map<Eigen::Matrix<double, 6, 1>> xf(d.xfrc_applied + 6 * ids.handle_body);
    xf.head<3>() = forces[c];
    xf.tail<3>() = torques[c];
    mj_forward(&m, &d);
    const HandleWrench w = human_wrench(m, d, ids);
    EXPECT_LE((w.force - forces[c]).norm(), 1e-8 * (1 + forces[c].norm())) << c;
    EXPECT_LE((w.torque - torques[c]).norm(), 1e-8 * (1 + torques[c].norm())) << c;

    mjtNum acc[6];  // [angular; linear] at the site, world frame, gravity as -g
    mj_objectAcceleration(&m, &d, mjOBJ_SITE, ids.handle_site, acc, 0);
    const Eigen::Vector3d a = Eigen::Vector3d(acc + 3) + Eigen::Vector3d(m.opt.gravity);
    EXPECT_GT(a.norm(), 0.1) << c;  // the case is not trivial
    EXPECT_LE((w.acceleration - a).norm(), 1e-9 * (1 + a.norm())) << c;
  }
}

}  // namespace
}  // namespace phrisim
