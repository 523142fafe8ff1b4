// The UR5 scene as an immutable MuJoCo model shared by every run (one mjData per run), with
// the ids phrisim's engine needs looked up once.
#pragma once
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

namespace phrisim {

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

constexpr int kUr5Joints = 6;

// Names and ids of what the engine uses; every one is checked when the scene loads.
struct Ur5Ids {
  int base_body = -1, handle_body = -1;
  int handle_site = -1, flange_site = -1;
  int force_adr = -1, torque_adr = -1;  // sensordata addresses (3 each)
  int home_key = -1;
  std::array<int, kUr5Joints> joint{}, qpos_adr{}, dof_adr{}, actuator{};
  std::array<double, kUr5Joints> q_min{}, q_max{}, torque_limit{};
  double handle_mass = 0;
};

// The UR5's published joint velocity limits (rad/s; MJCF has no field for them; tests check
// they equal the URDF's).
constexpr std::array<double, kUr5Joints> kUr5VelocityLimits = {3.15, 3.15, 3.15, 3.2, 3.2, 3.2};
extern const std::array<const char*, kUr5Joints> kUr5JointNames;

class MujocoScene {
 public:
  // Loads an MJCF file and checks it has phrisim's UR5 names (6 hinge joints driven by torque
  // motors with limits, the handle body and site, the force/torque sensors, keyframe "home").
  // Throws RunError with MuJoCo's message or the missing name.
  static std::shared_ptr<const MujocoScene> load(const std::filesystem::path& xml);

  const mjModel* model() const { return model_.get(); }
  const std::filesystem::path& source() const { return source_; }
  const Ur5Ids& ids() const { return ids_; }
  const std::vector<std::string>& load_warnings() const { return load_warnings_; }

 private:
  MujocoScene() = default;
  MjModelPtr model_;
  std::filesystem::path source_;
  Ur5Ids ids_;
  std::vector<std::string> load_warnings_;
};

std::filesystem::path ur5_scene_path();  // models_dir()/ur5/scene.xml
std::filesystem::path ur5_urdf_path();   // models_dir()/ur5/ur5.urdf
std::shared_ptr<const MujocoScene> load_ur5_scene();

// Writes the UR5 scene to `out` as one self-contained MJCF file (every asset is built in, so
// nothing else needs to sit beside it) and checks that MuJoCo loads the written file. The file
// appears under its final name only when complete. Throws RunError naming the path on failure.
void export_scene(const std::filesystem::path& out);
// The UR5 scene's MJCF text (what export_scene writes). Throws RunError when it cannot be read.
std::string ur5_scene_text();

}  // namespace phrisim
