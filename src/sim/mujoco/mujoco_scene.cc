#include "sim/mujoco/mujoco_scene.h"

#include <array>
#include <cerrno>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/paths.h"
#include "sim/mujoco/mujoco_messages.h"

namespace phrisim {
namespace fs = std::filesystem;

const std::array<const char*, kUr5Joints> kUr5JointNames = {
    "shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint",
    "wrist_1_joint",      "wrist_2_joint",       "wrist_3_joint"};

namespace {
MjModelPtr load_model(const fs::path& xml, MujocoMessages& messages) {
  install_mujoco_handlers();
  ScopedMujocoMessages route(messages);
  std::array<char, 1024> error{};
  MjModelPtr m(mj_loadXML(xml.c_str(), nullptr, error.data(), static_cast<int>(error.size())));
  if (!m) throw RunError(xml.string() + ": MuJoCo could not load the scene: " + error.data());
  return m;
}

int need_id(const mjModel* m, int type, const char* name, const char* what, const fs::path& xml) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw RunError(xml.string() + ": the scene has no " + what + " named '" + name + "'");
  return id;
}

int sensor_adr(const mjModel* m, int type, const fs::path& xml, const char* what, int site) {
  for (int i = 0; i < m->nsensor; ++i)
    if (m->sensor_type[i] == type && m->sensor_objid[i] == site) return m->sensor_adr[i];
  throw RunError(xml.string() + ": the scene has no " + what + " sensor at site handle_site");
}

Ur5Ids find_ids(const mjModel* m, const fs::path& xml) {
  Ur5Ids ids;
  ids.base_body = need_id(m, mjOBJ_BODY, "base", "body", xml);
  ids.handle_body = need_id(m, mjOBJ_BODY, "handle", "body", xml);
  ids.handle_site = need_id(m, mjOBJ_SITE, "handle_site", "site", xml);
  ids.flange_site = need_id(m, mjOBJ_SITE, "flange", "site", xml);
  ids.home_key = need_id(m, mjOBJ_KEY, "home", "keyframe", xml);
  ids.force_adr = sensor_adr(m, mjSENS_FORCE, xml, "force", ids.handle_site);
  ids.torque_adr = sensor_adr(m, mjSENS_TORQUE, xml, "torque", ids.handle_site);
  if (m->nv != kUr5Joints || m->nq != kUr5Joints || m->nu != kUr5Joints)
    throw RunError(xml.string() + ": expected 6 joints and 6 actuators (got nq=" +
                   std::to_string(m->nq) + ", nu=" + std::to_string(m->nu) + ")");
  for (int i = 0; i < kUr5Joints; ++i) {
    const int j = need_id(m, mjOBJ_JOINT, kUr5JointNames[static_cast<size_t>(i)], "joint", xml);
    if (m->jnt_type[j] != mjJNT_HINGE || !m->jnt_limited[j])
      throw RunError(xml.string() + ": joint " + kUr5JointNames[static_cast<size_t>(i)] +
                     " must be a limited hinge");
    const auto k = static_cast<size_t>(i);
    ids.joint[k] = j;
    ids.qpos_adr[k] = m->jnt_qposadr[j];
    ids.dof_adr[k] = m->jnt_dofadr[j];
    ids.q_min[k] = m->jnt_range[2 * j];
    ids.q_max[k] = m->jnt_range[2 * j + 1];
    int act = -1;
    for (int a = 0; a < m->nu; ++a)
      if (m->actuator_trntype[a] == mjTRN_JOINT && m->actuator_trnid[2 * a] == j) act = a;
    if (act < 0 || m->actuator_gaintype[act] != mjGAIN_FIXED ||
        m->actuator_biastype[act] != mjBIAS_NONE || m->actuator_gear[6 * act] != 1.0 ||
        m->actuator_gainprm[act * mjNGAIN] != 1.0 || !m->actuator_ctrllimited[act])
      throw RunError(xml.string() + ": joint " + kUr5JointNames[k] +
                     " needs a torque motor (gear 1) with a ctrlrange");
    ids.actuator[k] = act;
    ids.torque_limit[k] =
        std::min(-m->actuator_ctrlrange[2 * act], m->actuator_ctrlrange[2 * act + 1]);
  }
  ids.handle_mass = m->body_mass[ids.handle_body];
  return ids;
}
}  // namespace

std::shared_ptr<const MujocoScene> MujocoScene::load(const fs::path& xml) {
  std::shared_ptr<MujocoScene> scene(new MujocoScene());
  MujocoMessages messages;
  scene->model_ = load_model(xml, messages);
  scene->source_ = xml;
  scene->ids_ = find_ids(scene->model_.get(), xml);
  scene->load_warnings_ = messages.all();
  return scene;
}

fs::path ur5_scene_path() { return models_dir() / "ur5" / "scene.xml"; }
fs::path ur5_urdf_path() { return models_dir() / "ur5" / "ur5.urdf"; }

std::shared_ptr<const MujocoScene> load_ur5_scene() { return MujocoScene::load(ur5_scene_path()); }

std::string ur5_scene_text() {
  const fs::path src = ur5_scene_path();
  std::ifstream in(src, std::ios::binary);
  if (!in) throw RunError(src.string() + ": cannot read the UR5 scene");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void export_scene(const fs::path& out) {
  const std::string text = ur5_scene_text();

  std::error_code ec;
  if (out.has_parent_path()) fs::create_directories(out.parent_path(), ec);
  AtomicFile file(out);  // refuses a symlink or a device under `out`
  file.write(text);
  if (std::FILE* f = file.stream(); f && std::fflush(f) != 0) file.fail(errno);
  try {
    MujocoMessages messages;
    (void)load_model(file.temp_path(), messages);  // the written file must stand on its own
  } catch (const RunError& e) {
    throw RunError(out.string() + ": the exported scene does not load: " + e.what());
  }
  file.commit();
}

}  // namespace phrisim
