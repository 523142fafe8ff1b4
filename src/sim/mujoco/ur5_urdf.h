// The UR5 URDF read with urdfdom: the serial chain from the base to the handle, for checks of
// the model files (masses, joint axes and limits) and for a second kinematics source in tests.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace phrisim {

struct UrdfChainJoint {
  std::string name, parent, child;
  bool revolute = false;     // else fixed
  Eigen::Isometry3d origin;  // child frame in the parent frame at q = 0
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double lower = 0, upper = 0, effort = 0, velocity = 0;  // revolute only
};

struct UrdfChainLink {
  std::string name;
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the com, link-frame axes
};

struct UrdfChain {
  std::string robot;
  std::vector<UrdfChainLink> links;    // root first, then each joint's child
  std::vector<UrdfChainJoint> joints;  // from the root to the tip
  int revolute_count() const;
  double total_mass() const;
  // Pose of link `link_index` (0 = root) for the revolute joint positions q (chain order).
  Eigen::Isometry3d link_pose(const std::vector<double>& q, size_t link_index) const;
};

// Parses `path` with urdfdom and follows the chain from the root. Throws InputError when the
// file does not parse or is not a serial chain of revolute/fixed joints with positive masses.
UrdfChain load_urdf_chain(const std::filesystem::path& path);
// The same from a string (the file name is only for messages).
UrdfChain parse_urdf_chain(const std::string& xml, const std::string& name);

}  // namespace phrisim
