#pragma once
// MJCF of the arm and its probe, written from the same RobotDescription as the controller's KDL model (one
// parse of data/robots/panda.urdf), so MuJoCo's dynamics are the model's (tested to 1e-6). The arm stands at
// `base` in the world; joints are torque-driven motors named after the URDF joints. Geoms are for the
// virtual camera and the snapshots (the neck meets the probe through the tissue model, not MuJoCo's
// contacts): link capsules, and the probe's housing capsule and rounded tip whose foremost point is the TCP.
// Sites: "tcp" (the probe frame) and "probe_mount" (the flange), where a wrist force/torque sensor measures
// the probe's load as a real one between flange and probe would.

#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "sonopath/control/robot_description.hpp"

namespace sonopath::sim {

struct ArmMjcf {
  std::string bodies;     // a <body> tree for <worldbody>
  std::string actuators;  // <motor> elements for <actuator>
  std::string sensors;    // the wrist force/torque sensor, for <sensor>
};

ArmMjcf armMjcf(const control::RobotDescription& arm, const Eigen::Isometry3d& base);

// Names the simulator looks up.
inline constexpr const char* kArmBaseBody = "arm_base";
inline constexpr const char* kProbeBody = "probe";
inline constexpr const char* kTcpSite = "tcp";
inline constexpr const char* kProbeTipGeom = "probe_tip";
inline constexpr const char* kProbeMountSite = "probe_mount";
inline constexpr const char* kWristForceSensor = "wrist_force";    // on the probe by the flange, mount frame
inline constexpr const char* kWristTorqueSensor = "wrist_torque";  // about the mount

}  // namespace sonopath::sim
