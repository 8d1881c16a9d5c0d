#pragma once
// MJCF of the arm and its probe, written from the same RobotDescription as the controller's KDL model (one
// parse of data/robots/panda.urdf), so MuJoCo's dynamics are the model's (tested to 1e-6). The arm stands at
// `base` in the world; joints are torque-driven motors named after the URDF joints. Link geoms are capsules
// for the virtual camera only (no collisions); the probe collides: a housing capsule and a rounded tip whose
// foremost point is the TCP. Sites: "tcp" (the probe frame) and "probe_mount" (the flange).

#include <Eigen/Geometry>
#include <string>

#include "sonopath/control/robot_description.hpp"

namespace sonopath::sim {

struct ArmMjcf {
  std::string bodies;     // a <body> tree for <worldbody>
  std::string actuators;  // <motor> elements for <actuator>
};

ArmMjcf armMjcf(const control::RobotDescription& arm, const Eigen::Isometry3d& base);

// Names the simulator looks up.
inline constexpr const char* kProbeBody = "probe";
inline constexpr const char* kTcpSite = "tcp";
inline constexpr const char* kProbeTipGeom = "probe_tip";

}  // namespace sonopath::sim
