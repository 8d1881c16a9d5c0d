#include "sonopath/control/robot_model.hpp"

#include "sonopath/control/robot_config.hpp"

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacdotsolver.hpp>
#include <kdl/chainjnttojacsolver.hpp>

namespace sonopath::control {

struct RobotModel::Impl {
  KDL::Chain chain;     // base → TCP
  int flange_segments;  // the first segments, up to the flange
};

namespace {

KDL::Vector toKdl(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

KDL::Frame toKdl(const Eigen::Isometry3d& t) {
  const Eigen::Matrix3d& r = t.linear();
  return {KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
          toKdl(t.translation())};
}

// Inertia about the CoM in the link axes → KDL's rigid-body inertia at the link frame.
KDL::RigidBodyInertia inertia(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& i) {
  return KDL::RigidBodyInertia(mass, toKdl(com),
                               KDL::RotationalInertia(i(0, 0), i(1, 1), i(2, 2), i(0, 1), i(0, 2), i(1, 2)));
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

}  // namespace

RobotModel::RobotModel() : impl_(std::make_unique<Impl>()) {}
RobotModel::RobotModel(RobotModel&&) noexcept = default;
RobotModel& RobotModel::operator=(RobotModel&&) noexcept = default;
RobotModel::~RobotModel() = default;

RobotModel RobotModel::fromDescription(const RobotDescription& d) {
  RobotModel m;
  m.description_ = d;
  int joint = 0;
  for (const LinkDescription& l : d.links) {
    const KDL::Frame origin = toKdl(l.joint_origin);
    KDL::Joint kdl_joint(l.joint_name, KDL::Joint::Fixed);
    if (l.revolute) {
      if (joint == core::kJoints) throw ModelError(d.source + ": more than 7 revolute joints");
      m.limits_.q_min[joint] = l.q_min;
      m.limits_.q_max[joint] = l.q_max;
      m.limits_.dq_max[joint] = l.dq_max;
      m.limits_.tau_max[joint] = l.tau_max;
      kdl_joint = KDL::Joint(l.joint_name, origin.p, origin.M * toKdl(l.axis), KDL::Joint::RotAxis);
      ++joint;
    }
    m.impl_->chain.addSegment(
        KDL::Segment(l.name, kdl_joint, origin, inertia(l.mass_kg, l.com_m, l.inertia_kgm2)));
  }
  if (joint != core::kJoints)
    throw ModelError(d.source + ": " + std::to_string(joint) + " revolute joints up to the flange, need 7");
  m.impl_->flange_segments = static_cast<int>(m.impl_->chain.getNrOfSegments());

  // The tool: a rigid body on the flange whose tip is the TCP (its inertia expressed at the TCP frame).
  const ToolParams& tool = d.tool;
  m.impl_->chain.addSegment(KDL::Segment(
      "probe_tip", KDL::Joint("probe_mount", KDL::Joint::Fixed), KDL::Frame(toKdl(tool.tcp_m)),
      inertia(tool.mass_kg, tool.com_m - tool.tcp_m, tool.inertia_kgm2.asDiagonal().toDenseMatrix())));
  return m;
}

RobotModel RobotModel::fromConfig(const core::ConfigTree& t, const std::string& data_dir) {
  return fromRobotConfig(RobotConfig::fromConfig(t), data_dir);
}

RobotModel RobotModel::fromRobotConfig(const RobotConfig& c, const std::string& data_dir) {
  const std::string path = c.urdf.empty() || c.urdf[0] == '/' ? c.urdf : data_dir + "/" + c.urdf;
  return fromUrdf(path, c.tool, c.base_link, c.flange_link);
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
