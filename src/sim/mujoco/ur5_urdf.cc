#include "sim/mujoco/ur5_urdf.h"

#include <urdf_parser/urdf_parser.h>
#include <fstream>
#include <sstream>

#include "common/error.h"

namespace phrisim {

namespace {
Eigen::Isometry3d to_isometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() << p.position.x, p.position.y, p.position.z;
  return T;
}

UrdfChainLink read_link(const urdf::Link& link, const std::string& file) {
  UrdfChainLink out;
  out.name = link.name;
  if (link.inertial) {
    const urdf::Inertial& in = *link.inertial;
    out.mass = in.mass;
    const Eigen::Isometry3d T = to_isometry(in.origin);
    out.com = T.translation();
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    out.inertia = T.linear() * I * T.linear().transpose();
    if (!(in.mass > 0)) throw InputError(file + ": link " + link.name + " has a non-positive mass");
  }
  return out;
}
}  // namespace

int UrdfChain::revolute_count() const {
  int n = 0;
  for (const auto& j : joints) n += j.revolute ? 1 : 0;
  return n;
}

double UrdfChain::total_mass() const {
  double m = 0;
  for (const auto& l : links) m += l.mass;
  return m;
}

Eigen::Isometry3d UrdfChain::link_pose(const std::vector<double>& q, size_t link_index) const {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  size_t qi = 0;
  for (size_t j = 0; j < link_index && j < joints.size(); ++j) {
    T = T * joints[j].origin;
    if (joints[j].revolute) {
      const double angle = qi < q.size() ? q[qi] : 0.0;
      ++qi;
      T = T * Eigen::AngleAxisd(angle, joints[j].axis);
    }
  }
  return T;
}

namespace {

// TinyXML (under urdfdom) skips a UTF-8 lead byte's whole sequence without looking, so a lead
// byte near the end reads past the text (found by fuzz_urdf): refuse bytes that are not UTF-8.
void require_utf8(const std::string& xml, const std::string& name) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i < xml.size(); ++col) {
    const auto b = static_cast<unsigned char>(xml[i]);
    const size_t len = b < 0x80                   ? 1
                       : (b >= 0xC2 && b <= 0xDF) ? 2
                       : (b & 0xF0) == 0xE0       ? 3
                       : (b >= 0xF0 && b <= 0xF4) ? 4
                                                  : 0;
    bool ok = len > 0 && i + len <= xml.size();
    for (size_t k = 1; ok && k < len; ++k)
      ok = (static_cast<unsigned char>(xml[i + k]) & 0xC0) == 0x80;
    if (!ok)
      throw InputError(name + ":" + std::to_string(line) + ":" + std::to_string(col) +
                       ": error: not UTF-8 text (byte " + std::to_string(i) + ")");
    if (b == '\n') {
      ++line;
      col = 0;
    }
    i += len;
  }
}

}  // namespace

UrdfChain parse_urdf_chain(const std::string& xml, const std::string& name) {
  require_utf8(xml, name);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  if (!model) throw InputError(name + ": error: not a valid URDF (urdfdom could not parse it)");
  UrdfChain chain;
  chain.robot = model->getName();
  urdf::LinkConstSharedPtr link = model->getRoot();
  if (!link) throw InputError(name + ": error: URDF has no root link");
  chain.links.push_back(read_link(*link, name));
  while (!link->child_joints.empty()) {
    if (link->child_joints.size() > 1)
      throw InputError(name + ": error: link " + link->name + " has " +
                       std::to_string(link->child_joints.size()) +
                       " child joints (expected a serial chain)");
    const urdf::Joint& j = *link->child_joints.front();
    UrdfChainJoint out;
    out.name = j.name;
    out.parent = j.parent_link_name;
    out.child = j.child_link_name;
    out.origin = to_isometry(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE) {
      out.revolute = true;
      out.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
      if (std::abs(out.axis.norm() - 1.0) > 1e-9)
        throw InputError(name + ": error: joint " + j.name + " axis is not a unit vector");
      if (!j.limits) throw InputError(name + ": error: joint " + j.name + " has no <limit>");
      out.lower = j.limits->lower;
      out.upper = j.limits->upper;
      out.effort = j.limits->effort;
      out.velocity = j.limits->velocity;
      if (!(out.lower < out.upper) || !(out.effort > 0) || !(out.velocity > 0))
        throw InputError(name + ": error: joint " + j.name +
                         " needs lower < upper and positive effort and velocity limits");
    } else if (j.type != urdf::Joint::FIXED) {
      throw InputError(name + ": error: joint " + j.name + " is neither revolute nor fixed");
    }
    chain.joints.push_back(out);
    link = model->getLink(j.child_link_name);
    if (!link) throw InputError(name + ": error: joint " + j.name + " has no child link");
    chain.links.push_back(read_link(*link, name));
  }
  return chain;
}

UrdfChain load_urdf_chain(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": error: cannot open URDF");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_urdf_chain(ss.str(), path.string());
}

}  // namespace phrisim
