#include "sonopath/control/robot_model.hpp"

#include <urdf_parser/urdf_parser.h>
#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include <filesystem>
#include <vector>

namespace sonopath::control {

struct RobotModel::Impl {
  KDL::Chain chain;     // base → TCP
  int flange_segments;  // the first segments, up to the flange
};

namespace {

KDL::Vector toKdl(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

KDL::Frame toKdl(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  return {KDL::Rotation::Quaternion(x, y, z, w), toKdl(p.position)};
}

KDL::RigidBodyInertia toKdl(const urdf::Inertial& i) {
  // URDF: inertia about the CoM in the frame `origin`; KDL: about the CoM, in the link frame.
  const KDL::Frame origin = toKdl(i.origin);
  const KDL::RotationalInertia in_origin(i.ixx, i.iyy, i.izz, i.ixy, i.ixz, i.iyz);
  const KDL::RigidBodyInertia at_com(i.mass, KDL::Vector::Zero(), in_origin);
  return origin * at_com;
}

Eigen::Isometry3d toEigen(const KDL::Frame& f) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) t.linear()(r, c) = f.M(r, c);
    t.translation()[r] = f.p[r];
  }
  return t;
}

KDL::JntArray toKdl(const core::JointVector& q) {
  KDL::JntArray a(core::kJoints);
  a.data = q;
  return a;
}

Eigen::Vector3d vector3(const core::ConfigTree& t, const std::string& key, const Eigen::Vector3d& fallback) {
  const auto v = t.getDoubles(key);
  if (!v) return fallback;
  if (v->size() != 3) throw core::ConfigError(t.source() + ": " + key + " must hold 3 numbers");
  return {(*v)[0], (*v)[1], (*v)[2]};
}

}  // namespace

ToolParams ToolParams::fromConfig(const core::ConfigTree& t) {
  ToolParams p;
  p.mass_kg = t.getDouble("robot.tool.mass_kg", p.mass_kg);
  if (!(p.mass_kg >= 0.0)) throw core::ConfigError(t.source() + ": robot.tool.mass_kg must not be negative");
  p.com_m = vector3(t, "robot.tool.com_m", p.com_m);
  p.inertia_kgm2 = vector3(t, "robot.tool.inertia_kgm2", p.inertia_kgm2);
  p.tcp_m = vector3(t, "robot.tool.tcp_m", p.tcp_m);
  const Eigen::Vector3d& i = p.inertia_kgm2;
  if (i.minCoeff() < 0.0 || i.x() + i.y() < i.z() || i.y() + i.z() < i.x() || i.z() + i.x() < i.y())
    throw core::ConfigError(
        t.source() + ": robot.tool.inertia_kgm2 must be principal moments obeying the triangle inequality");
  return p;
}

RobotModel::RobotModel() : impl_(std::make_unique<Impl>()) {}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::fromUrdf(const std::string& path, const ToolParams& tool, const std::string& base_link,
                                const std::string& flange_link) {
  if (!std::filesystem::exists(path)) throw ModelError(path + ": no such robot description");
  const urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDFFile(path);
  if (!urdf) throw ModelError(path + ": not a valid URDF");
  if (!urdf->getLink(base_link)) throw ModelError(path + ": no link named " + base_link);
  urdf::LinkConstSharedPtr link = urdf->getLink(flange_link);
  if (!link) throw ModelError(path + ": no link named " + flange_link);

  std::vector<urdf::LinkConstSharedPtr> links;  // flange … first link after the base
  while (link->name != base_link) {
    links.push_back(link);
    link = link->getParent();
    if (!link) throw ModelError(path + ": " + flange_link + " is not below " + base_link);
  }

  RobotModel m;
  m.tool_ = tool;
  int joint = 0;
  for (auto it = links.rbegin(); it != links.rend(); ++it) {
    const urdf::Joint& j = *(*it)->parent_joint;
    const KDL::Frame origin = toKdl(j.parent_to_joint_origin_transform);
    KDL::Joint kdl_joint(j.name, KDL::Joint::Fixed);
    if (j.type == urdf::Joint::REVOLUTE) {
      if (joint == core::kJoints)
        throw ModelError(path + ": more than 7 revolute joints up to " + flange_link);
      if (!j.limits) throw ModelError(path + ": joint " + j.name + " has no <limit>");
      m.limits_.q_min[joint] = j.limits->lower;
      m.limits_.q_max[joint] = j.limits->upper;
      m.limits_.dq_max[joint] = j.limits->velocity;
      m.limits_.tau_max[joint] = j.limits->effort;
      kdl_joint = KDL::Joint(j.name, origin.p, origin.M * toKdl(j.axis), KDL::Joint::RotAxis);
      ++joint;
    } else if (j.type != urdf::Joint::FIXED) {
      throw ModelError(path + ": joint " + j.name + " is neither revolute nor fixed");
    }
    const KDL::RigidBodyInertia inertia =
        (*it)->inertial ? toKdl(*(*it)->inertial) : KDL::RigidBodyInertia::Zero();
    m.impl_->chain.addSegment(KDL::Segment((*it)->name, kdl_joint, origin, inertia));
  }
  if (joint != core::kJoints)
    throw ModelError(path + ": " + std::to_string(joint) + " revolute joints from " + base_link + " to " +
                     flange_link + ", need 7");
  m.impl_->flange_segments = static_cast<int>(m.impl_->chain.getNrOfSegments());

  // The tool: a rigid body on the flange whose tip is the TCP (inertia expressed at the TCP frame).
  const KDL::Vector tcp(tool.tcp_m.x(), tool.tcp_m.y(), tool.tcp_m.z());
  const KDL::Vector com(tool.com_m.x(), tool.com_m.y(), tool.com_m.z());
  const KDL::RotationalInertia ic(tool.inertia_kgm2.x(), tool.inertia_kgm2.y(), tool.inertia_kgm2.z(), 0, 0,
                                  0);
  m.impl_->chain.addSegment(KDL::Segment("probe_tip", KDL::Joint("probe_mount", KDL::Joint::Fixed),
                                         KDL::Frame(tcp),
                                         KDL::RigidBodyInertia(tool.mass_kg, com - tcp, ic)));
  return m;
}

RobotModel RobotModel::fromConfig(const core::ConfigTree& t, const std::string& data_dir) {
  const std::string urdf = t.getString("robot.urdf", "robots/panda.urdf");
  const std::string path = urdf.empty() || urdf[0] == '/' ? urdf : data_dir + "/" + urdf;
  return fromUrdf(path, ToolParams::fromConfig(t), t.getString("robot.base_link", "panda_link0"),
                  t.getString("robot.flange_link", "panda_link8"));
}

Eigen::Isometry3d RobotModel::flangePose(const core::JointVector& q) const {
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  KDL::Frame f;
  fk.JntToCart(toKdl(q), f, impl_->flange_segments);
  return toEigen(f);
}

Eigen::Isometry3d RobotModel::tcpPose(const core::JointVector& q) const {
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  KDL::Frame f;
  fk.JntToCart(toKdl(q), f);
  return toEigen(f);
}

double RobotModel::potentialEnergy(const core::JointVector& q) const {
  KDL::ChainFkSolverPos_recursive fk(impl_->chain);
  const KDL::JntArray qk = toKdl(q);
  const Eigen::Vector3d g = gravity();
  double v = 0.0;
  for (unsigned s = 0; s < impl_->chain.getNrOfSegments(); ++s) {
    KDL::Frame f;
    fk.JntToCart(qk, f, static_cast<int>(s) + 1);
    const KDL::RigidBodyInertia& i = impl_->chain.getSegment(s).getInertia();
    const KDL::Vector c = f * i.getCOG();
    v -= i.getMass() * (g.x() * c.x() + g.y() * c.y() + g.z() * c.z());
  }
  return v;
}

double RobotModel::movingMass() const {
  double m = 0.0;
  for (const auto& s : impl_->chain.segments) m += s.getInertia().getMass();
  return m;
}

struct RobotModelData::Workspace {
  explicit Workspace(const KDL::Chain& c)
      : fk(c),
        jac_solver(c),
        jac_dot_solver(c),
        dyn(c, KDL::Vector(0.0, 0.0, -9.81)),
        q(core::kJoints),
        qv(core::kJoints),
        jac(core::kJoints),
        mass(core::kJoints),
        coriolis(core::kJoints),
        gravity(core::kJoints) {}
  KDL::ChainFkSolverPos_recursive fk;
  KDL::ChainJntToJacSolver jac_solver;
  KDL::ChainJntToJacDotSolver jac_dot_solver;
  KDL::ChainDynParam dyn;
  KDL::JntArray q;
  KDL::JntArrayVel qv;
  KDL::Jacobian jac;
  KDL::JntSpaceInertiaMatrix mass;
  KDL::JntArray coriolis, gravity;
  KDL::Frame tcp;
  KDL::Twist jac_dot_qdot;
};

RobotModelData::RobotModelData(const RobotModel& model)
    : w_(std::make_unique<Workspace>(model.impl().chain)) {}
RobotModelData::~RobotModelData() = default;

bool RobotModelData::compute(const core::JointVector& q, const core::JointVector& dq,
                             RobotTerms& out) noexcept {
  Workspace& w = *w_;
  w.q.data = q;
  w.qv.q.data = q;
  w.qv.qdot.data = dq;
  if (w.fk.JntToCart(w.q, w.tcp) < 0 || w.jac_solver.JntToJac(w.q, w.jac) < 0 ||
      w.jac_dot_solver.JntToJacDot(w.qv, w.jac_dot_qdot) < 0 || w.dyn.JntToMass(w.q, w.mass) < 0 ||
      w.dyn.JntToCoriolis(w.q, w.qv.qdot, w.coriolis) < 0 || w.dyn.JntToGravity(w.q, w.gravity) < 0)
    return false;
  out.tcp_position_m = Eigen::Vector3d(w.tcp.p.x(), w.tcp.p.y(), w.tcp.p.z());
  double x, y, z, qw;
  w.tcp.M.GetQuaternion(x, y, z, qw);
  out.tcp_orientation = Eigen::Quaterniond(qw, x, y, z);
  out.jacobian = w.jac.data;
  for (int i = 0; i < 6; ++i) out.jacobian_dot_qdot[i] = w.jac_dot_qdot[i];
  out.mass = w.mass.data;
  out.coriolis = w.coriolis.data;
  out.gravity = w.gravity.data;
  return true;
}

}  // namespace sonopath::control
