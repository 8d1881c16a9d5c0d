#include "sonopath/sim/arm_mjcf.hpp"

#include <iomanip>
#include <sstream>

#include "sonopath/system/probe_volume.hpp"

namespace sonopath::sim {

namespace {

// The probe's shape is the self-filter's (probe_volume.hpp).
using system::kProbeHousingRadius_m, system::kProbeHousingStart, system::kProbeTipRadius_m;

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(17) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}

std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  std::ostringstream s;
  s << std::setprecision(17) << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}

std::string inertial(double mass, const Eigen::Vector3d& com, const Eigen::Matrix3d& i) {
  std::ostringstream s;
  s << std::setprecision(17) << "<inertial pos='" << vec(com) << "' mass='" << mass << "' fullinertia='"
    << i(0, 0) << ' ' << i(1, 1) << ' ' << i(2, 2) << ' ' << i(0, 1) << ' ' << i(0, 2) << ' ' << i(1, 2)
    << "'/>";
  return s.str();
}

}  // namespace

ArmMjcf armMjcf(const control::RobotDescription& arm, const Eigen::Isometry3d& base) {
  ArmMjcf out;
  std::ostringstream b, a;
  b << "<body name='" << kArmBaseBody << "' pos='" << vec(base.translation()) << "' quat='"
    << quat(base.linear()) << "'>\n";
  b << "<geom type='cylinder' size='0.07 0.08' pos='0 0 0.08' contype='0' conaffinity='0'/>\n";
  if (base.translation().z() > 0.0)  // the stand down to the floor (z = 0)
    b << "<geom type='cylinder' fromto='0 0 0 "
      << vec(base.linear().transpose() * Eigen::Vector3d(0, 0, -base.translation().z()))
      << "' size='0.09' contype='0' conaffinity='0' rgba='0.3 0.3 0.32 1'/>\n";
  int depth = 1;
  for (std::size_t k = 0; k < arm.links.size(); ++k) {
    const auto& l = arm.links[k];
    b << "<body name='" << l.name << "' pos='" << vec(l.joint_origin.translation()) << "' quat='"
      << quat(l.joint_origin.linear()) << "'>\n";
    if (l.mass_kg > 0.0) b << inertial(l.mass_kg, l.com_m, l.inertia_kgm2) << "\n";
    if (l.revolute) {
      b << "<joint name='" << l.joint_name << "' type='hinge' axis='" << vec(l.axis) << "' range='" << l.q_min
        << ' ' << l.q_max << "' limited='true'/>\n";
      a << "<motor name='" << l.joint_name << "' joint='" << l.joint_name
        << "' ctrllimited='true' ctrlrange='" << -l.tau_max << ' ' << l.tau_max << "'/>\n";
    }
    // A capsule toward the next link's origin, for the camera; links whose next origin coincides get a ball.
    const Eigen::Vector3d next = k + 1 < arm.links.size()
                                     ? Eigen::Vector3d(arm.links[k + 1].joint_origin.translation())
                                     : Eigen::Vector3d::Zero();
    const double r = k < 4 ? 0.06 : 0.045;
    if (next.norm() > 1e-6)
      b << "<geom type='capsule' fromto='0 0 0 " << vec(next) << "' size='" << r
        << "' contype='0' conaffinity='0' rgba='0.93 0.93 0.93 1'/>\n";
    else if (l.revolute)
      b << "<geom type='sphere' size='" << r << "' contype='0' conaffinity='0' rgba='0.93 0.93 0.93 1'/>\n";
    ++depth;
  }
  // The probe on the flange: its own body so that f_e can be read off its contacts and applied forces.
  const auto& t = arm.tool;
  const Eigen::Vector3d axis = t.tcp_m.normalized();
  b << "<body name='" << kProbeBody << "'>\n";
  if (t.mass_kg > 0.0) b << inertial(t.mass_kg, t.com_m, t.inertia_kgm2.asDiagonal().toDenseMatrix()) << "\n";
  b << "<site name='" << kProbeMountSite << "' size='0.005'/>\n";
  b << "<geom name='probe_housing' type='capsule' fromto='" << vec(kProbeHousingStart * t.tcp_m) << ' '
    << vec(t.tcp_m - (kProbeTipRadius_m + kProbeHousingRadius_m) * axis) << "' size='"
    << kProbeHousingRadius_m << "' rgba='0.2 0.3 0.55 1'/>\n";
  b << "<geom name='" << kProbeTipGeom << "' type='sphere' pos='" << vec(t.tcp_m - kProbeTipRadius_m * axis)
    << "' size='" << kProbeTipRadius_m << "' rgba='0.1 0.1 0.1 1'/>\n";
  b << "<site name='" << kTcpSite << "' pos='" << vec(t.tcp_m) << "' size='0.004'/>\n";
  b << "</body>\n";
  for (int i = 0; i < depth; ++i) b << "</body>\n";
  out.bodies = b.str();
  out.actuators = a.str();
  out.sensors = std::string("<force name='") + kWristForceSensor + "' site='" + kProbeMountSite +
                "'/>\n<torque name='" + kWristTorqueSensor + "' site='" + kProbeMountSite + "'/>\n";
  return out;
}

}  // namespace sonopath::sim
