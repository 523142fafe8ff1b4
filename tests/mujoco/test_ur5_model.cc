// The UR5 model files: the URDF (urdfdom), the MJCF scene, the DH closed form and MuJoCo's
// Jacobian checked against each other; the exported scene; the start pose's workspace.
#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "common/error.h"
#include "sim/mujoco/mujoco_engine.h"
#include "sim/mujoco/mujoco_messages.h"
#include "sim/mujoco/mujoco_scene.h"
#include "sim/mujoco/ur5_urdf.h"
#include "support/ur5_scene.h"

namespace phrisim {
namespace {
namespace fs = std::filesystem;
using Mat3R = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

// The published UR5 (CB3) DH table, standard convention: T_i = Rz(q) Tz(d) Tx(a) Rx(alpha).
Eigen::Isometry3d dh_flange(const std::array<double, 6>& q) {
  const double d[6] = {0.089159, 0, 0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0, -0.425, -0.39225, 0, 0, 0};
  const double al[6] = {M_PI / 2, 0, 0, M_PI / 2, -M_PI / 2, 0};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double c = std::cos(q[i]), s = std::sin(q[i]), ca = std::cos(al[i]), sa = std::sin(al[i]);
    Eigen::Matrix4d A;
    A << c, -s * ca, s * sa, a[i] * c, s, c * ca, -c * sa, a[i] * s, 0, sa, ca, d[i], 0, 0, 0, 1;
    T = T * A;
  }
  Eigen::Isometry3d out;
  out.matrix() = T;
  return out;
}

struct Fixture : support::Ur5SceneTest {};

using Ur5Model = Fixture;

TEST(Ur5Urdf, ParsesWithPublishedMassesAndLimits) {
  const UrdfChain c = load_urdf_chain(ur5_urdf_path());
  ASSERT_EQ(c.revolute_count(), 6);
  const double masses[6] = {3.7, 8.393, 2.275, 1.219, 1.219, 0.1879};
  const double effort[6] = {150, 150, 150, 28, 28, 28};
  int r = 0;
  for (size_t j = 0; j < c.joints.size(); ++j) {
    if (!c.joints[j].revolute) continue;
    EXPECT_EQ(c.joints[j].name, kUr5JointNames[static_cast<size_t>(r)]);
    EXPECT_DOUBLE_EQ(c.links[j + 1].mass, masses[r]);
    EXPECT_DOUBLE_EQ(c.joints[j].effort, effort[r]);
    EXPECT_DOUBLE_EQ(c.joints[j].velocity, kUr5VelocityLimits[static_cast<size_t>(r)]);
    const double range = r == 2 ? M_PI : 2 * M_PI;
    EXPECT_DOUBLE_EQ(c.joints[j].upper, range);
    EXPECT_DOUBLE_EQ(c.joints[j].lower, -range);
    ++r;
  }
}

TEST(Ur5Urdf, RejectsBrokenFiles) {
  EXPECT_THROW(parse_urdf_chain("<robot name='x'><link", "bad.urdf"), InputError);
  EXPECT_THROW(parse_urdf_chain("<robot name='x'><link name='a'><inertial><mass value='-1'/>"
                                "</inertial></link></robot>",
                                "neg.urdf"),
               InputError);
  EXPECT_THROW(load_urdf_chain("/nonexistent/ur5.urdf"), InputError);
}

TEST_F(Ur5Model, MjcfAgreesWithUrdf) {
  const UrdfChain c = load_urdf_chain(ur5_urdf_path());
  const mjModel* m = scene->model();
  // Every URDF link with mass is a MuJoCo body of the same name, mass, centre of mass, inertia.
  for (const UrdfChainLink& l : c.links) {
    if (l.mass == 0) continue;
    const std::string name = l.name == "base_link" ? "base" : l.name;
    const int b = mj_name2id(m, mjOBJ_BODY, name.c_str());
    ASSERT_GE(b, 0) << name;
    EXPECT_NEAR(m->body_mass[b], l.mass, 1e-12) << name;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m->body_ipos[3 * b + i], l.com(i), 1e-12) << name;
    const Eigen::Quaterniond iq(m->body_iquat[4 * b], m->body_iquat[4 * b + 1],
                                m->body_iquat[4 * b + 2], m->body_iquat[4 * b + 3]);
    const Eigen::Matrix3d R = iq.toRotationMatrix();
    const Eigen::Matrix3d I =
        R * Eigen::Vector3d(m->body_inertia + 3 * b).asDiagonal() * R.transpose();
    EXPECT_LT((I - l.inertia).norm(), 1e-9) << name;
  }
  // Link poses and joint axes at random configurations.
  MjDataPtr d(mj_makeData(m));
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(-M_PI, M_PI);
  const int base = scene->ids().base_body;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> q(6);
    for (int i = 0; i < 6; ++i) d->qpos[i] = q[static_cast<size_t>(i)] = U(rng);
    mj_kinematics(m, d.get());
    const Eigen::Vector3d pb(d->xpos + 3 * base);
    const Eigen::Matrix3d Rb = Eigen::Map<const Mat3R>(d->xmat + 9 * base);
    for (size_t li = 1; li < c.links.size(); ++li) {
      const int b = mj_name2id(m, mjOBJ_BODY, c.links[li].name.c_str());
      const Eigen::Isometry3d T = c.link_pose(q, li);
      if (b < 0) continue;  // the massless flange frame is a site in MJCF
      const Eigen::Vector3d p = Rb.transpose() * (Eigen::Vector3d(d->xpos + 3 * b) - pb);
      const Eigen::Matrix3d R = Rb.transpose() * Eigen::Map<const Mat3R>(d->xmat + 9 * b);
      EXPECT_LT((p - T.translation()).norm(), 1e-12) << c.links[li].name;
      EXPECT_LT((R - T.linear()).norm(), 1e-12) << c.links[li].name;
    }
    for (int j = 0; j < 6; ++j) {
      const Eigen::Vector3d axis(d->xaxis + 3 * scene->ids().joint[static_cast<size_t>(j)]);
      const Eigen::Isometry3d T = c.link_pose(q, static_cast<size_t>(j) + 1);
      EXPECT_LT((Rb.transpose() * axis - T.linear().col(2)).norm(), 1e-12);
    }
  }
}

TEST_F(Ur5Model, ForwardKinematicsMatchesDhClosedForm) {
  const mjModel* m = scene->model();
  MjDataPtr d(mj_makeData(m));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> U(-2 * M_PI, 2 * M_PI);
  const int base = scene->ids().base_body, flange = scene->ids().flange_site;
  double worst = 0, worst_rot = 0;
  for (int trial = 0; trial < 200; ++trial) {
    std::array<double, 6> q{};
    for (int i = 0; i < 6; ++i) d->qpos[i] = q[static_cast<size_t>(i)] = U(rng);
    mj_kinematics(m, d.get());
    const Eigen::Vector3d pb(d->xpos + 3 * base);
    const Eigen::Matrix3d Rb = Eigen::Map<const Mat3R>(d->xmat + 9 * base);
    const Eigen::Vector3d p = Rb.transpose() * (Eigen::Vector3d(d->site_xpos + 3 * flange) - pb);
    const Eigen::Matrix3d R = Rb.transpose() * Eigen::Map<const Mat3R>(d->site_xmat + 9 * flange);
    const Eigen::Isometry3d T = dh_flange(q);
    worst = std::max(worst, (p - T.translation()).norm());
    worst_rot = std::max(worst_rot, (R - T.linear()).norm());
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);
}

TEST_F(Ur5Model, JacobianMatchesFiniteDifferences) {
  const mjModel* m = scene->model();
  MjDataPtr d(mj_makeData(m)), d2(mj_makeData(m));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(-M_PI, M_PI);
  const int site = scene->ids().handle_site;
  for (int trial = 0; trial < 10; ++trial) {
    for (int i = 0; i < 6; ++i) d->qpos[i] = U(rng);
    mj_fwdPosition(m, d.get());
    Eigen::Matrix<double, 3, 6, Eigen::RowMajor> jp, jr;
    mj_jacSite(m, d.get(), jp.data(), jr.data(), site);
    const double eps = 1e-6;
    for (int j = 0; j < 6; ++j) {
      Eigen::Vector3d pp, pm;
      Eigen::Matrix3d Rp, Rm;
      for (int sgn : {1, -1}) {
        for (int i = 0; i < 6; ++i) d2->qpos[i] = d->qpos[i] + (i == j ? sgn * eps : 0.0);
        mj_kinematics(m, d2.get());
        (sgn > 0 ? pp : pm) = Eigen::Vector3d(d2->site_xpos + 3 * site);
        (sgn > 0 ? Rp : Rm) = Eigen::Map<const Mat3R>(d2->site_xmat + 9 * site);
      }
      const Eigen::Vector3d dp = (pp - pm) / (2 * eps);
      const Eigen::Matrix3d W =
          (Rp - Rm) / (2 * eps) * Eigen::Map<const Mat3R>(d->site_xmat + 9 * site).transpose();
      const Eigen::Vector3d w(W(2, 1), W(0, 2), W(1, 0));  // dR R' = [w]x
      EXPECT_LT((dp - jp.col(j)).norm(), 1e-8);
      EXPECT_LT((w - jr.col(j)).norm(), 1e-8);
    }
  }
}

TEST_F(Ur5Model, StartPoseReachesTheTravelAwayFromSingularitiesAndLimits) {
  // Follow the straight line from the start pose along +x (orientation held) with Newton's
  // method: every point from -0.15 m to +0.75 m must be reachable, inside the joint ranges and
  // well conditioned (the paper's experiment travels 0..0.6 m).
  const mjModel* m = scene->model();
  const Ur5Ids& ids = scene->ids();
  MjDataPtr d(mj_makeData(m));
  mj_resetDataKeyframe(m, d.get(), ids.home_key);
  mj_fwdPosition(m, d.get());
  const Eigen::Vector3d p0(d->site_xpos + 3 * ids.handle_site);
  const Eigen::Matrix3d R0 = Eigen::Map<const Mat3R>(d->site_xmat + 9 * ids.handle_site);
  Eigen::Matrix<double, 6, 6> J;
  auto jac = [&] {
    Eigen::Matrix<double, 3, 6, Eigen::RowMajor> jp, jr;
    mj_jacSite(m, d.get(), jp.data(), jr.data(), ids.handle_site);
    J << jp, jr;
  };
  jac();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd0(J);
  const double smin0 = svd0.singularValues()(5);
  EXPECT_GT(smin0, 0.15);
  double smin = 1e9;
  for (double s = 0; s <= 0.75 + 1e-9; s += 0.01) {
    for (int it = 0; it < 30; ++it) {
      const Eigen::Matrix3d R = Eigen::Map<const Mat3R>(d->site_xmat + 9 * ids.handle_site);
      const Eigen::Matrix3d Re = R0 * R.transpose();
      Eigen::Matrix<double, 6, 1> e;
      e << p0 + Eigen::Vector3d(s, 0, 0) - Eigen::Vector3d(d->site_xpos + 3 * ids.handle_site),
          0.5 * Eigen::Vector3d(Re(2, 1) - Re(1, 2), Re(0, 2) - Re(2, 0), Re(1, 0) - Re(0, 1));
      if (e.norm() < 1e-12) break;
      jac();
      const Eigen::Matrix<double, 6, 1> dq = J.fullPivLu().solve(e);
      for (int i = 0; i < 6; ++i) d->qpos[i] += dq(i);
      mj_fwdPosition(m, d.get());
    }
    EXPECT_LT((Eigen::Vector3d(d->site_xpos + 3 * ids.handle_site) - p0 - Eigen::Vector3d(s, 0, 0))
                  .norm(),
              1e-10)
        << s;
    for (int i = 0; i < 6; ++i) {
      EXPECT_GT(d->qpos[i], ids.q_min[static_cast<size_t>(i)] + 0.1);
      EXPECT_LT(d->qpos[i], ids.q_max[static_cast<size_t>(i)] - 0.1);
    }
    jac();
    smin = std::min(smin, Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>>(J).singularValues()(5));
  }
  EXPECT_GT(smin, 0.1);
}

TEST_F(Ur5Model, SceneHasCamerasSensorsAndRatedMotors) {
  const mjModel* m = scene->model();
  for (const char* cam : {"side", "top", "front", "ee"})
    EXPECT_GE(mj_name2id(m, mjOBJ_CAMERA, cam), 0) << cam;
  const double rating[6] = {150, 150, 150, 28, 28, 28};
  for (size_t i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(scene->ids().torque_limit[i], rating[i]);
  EXPECT_EQ(m->nsensor, 2);
}

TEST_F(Ur5Model, ExportedSceneIsSelfContainedAndOpensInTestspeed) {
  const fs::path dir = fs::temp_directory_path() / ("phrisim_export_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path out = dir / "sub" / "scene.xml";
  export_scene(out);
  ASSERT_TRUE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(dir / "sub"))  // no temporary left beside it
    EXPECT_EQ(e.path().filename(), "scene.xml");
  const auto copy = MujocoScene::load(out);
  EXPECT_EQ(copy->model()->nbody, scene->model()->nbody);
  EXPECT_EQ(copy->model()->nu, scene->model()->nu);
  if (fs::exists("/usr/bin/mujoco-testspeed")) {
    const std::string cmd = "cd '" + dir.string() + "' && /usr/bin/mujoco-testspeed '" +
                            out.string() + "' 200 1 0 > testspeed.log 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0);
  }
  EXPECT_THROW(export_scene("/proc/phrisim_no_such_dir/scene.xml"), RunError);
  fs::remove_all(dir);
}

TEST(MujocoMessages, ErrorsBecomeExceptionsAndWarningsAreCollected) {
  install_mujoco_handlers();
  MujocoMessages sink;
  {
    ScopedMujocoMessages route(sink);
    mju_warning("a warning for the test");
    EXPECT_THROW(mju_error("an error for the test"), MujocoError);
  }
  ASSERT_EQ(sink.warnings.size(), 2u);
  EXPECT_EQ(sink.warnings[0], "a warning for the test");
  EXPECT_NE(sink.warnings[1].find("an error for the test"), std::string::npos);
}

TEST(MujocoScene, BadFileIsARunError) {
  EXPECT_THROW(MujocoScene::load("/nonexistent/scene.xml"), RunError);
}

}  // namespace
}  // namespace phrisim
