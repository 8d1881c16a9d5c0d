#include "sonopath/control/robot_description.hpp"

#include <urdf_parser/urdf_parser.h>

#include <filesystem>

namespace sonopath::control {

namespace {

Eigen::Isometry3d toEigen(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  t.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return t;
}

}  // namespace

RobotDescription RobotDescription::fromUrdf(const std::string& path, const ToolParams& tool,
                                            const std::string& base_link, const std::string& flange_link) {
  if (!std::filesystem::exists(path)) throw ModelError(path + ": no such robot description");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  if (!urdf) throw ModelError(path + ": not a valid URDF");
  if (!urdf->getLink(base_link)) throw ModelError(path + ": no link named " + base_link);
  urdf::LinkConstSharedPtr link = urdf->getLink(flange_link);
  if (!link) throw ModelError(path + ": no link named " + flange_link);

  std::vector<urdf::LinkConstSharedPtr> chain;  // flange … the base's child
  while (link->name != base_link) {
    chain.push_back(link);
    link = link->getParent();
    if (!link) throw ModelError(path + ": " + flange_link + " is not below " + base_link);
  }

  RobotDescription d;
  d.source = path;
  d.tool = tool;
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const urdf::Joint& j = *(*it)->parent_joint;
    LinkDescription l;
    l.name = (*it)->name;
    l.joint_name = j.name;
    l.joint_origin = toEigen(j.parent_to_joint_origin_transform);
    if (j.type == urdf::Joint::REVOLUTE) {
      if (!j.limits) throw ModelError(path + ": joint " + j.name + " has no <limit>");
      l.revolute = true;
      l.axis = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
      l.q_min = j.limits->lower;
      l.q_max = j.limits->upper;
      l.dq_max = j.limits->velocity;
      l.tau_max = j.limits->effort;
    } else if (j.type != urdf::Joint::FIXED) {
      throw ModelError(path + ": joint " + j.name + " is neither revolute nor fixed");
    }
    if (const auto& in = (*it)->inertial) {
      // URDF: inertia about the CoM in the frame `origin` (in the link frame); here: link axes.
      const Eigen::Isometry3d origin = toEigen(in->origin);
      Eigen::Matrix3d i;
      i << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      l.mass_kg = in->mass;
      l.com_m = origin.translation();
      l.inertia_kgm2 = origin.linear() * i * origin.linear().transpose();
    }
    d.links.push_back(l);
  }
  return d;
}

}  // namespace sonopath::control
