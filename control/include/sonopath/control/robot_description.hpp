#pragma once
// The arm as its URDF describes it, as plain data: the links from the base to the flange, each with the
// joint that carries it and its inertia, plus the probe as a tool. One parse of the URDF feeds both the KDL
// model of the controller and the MuJoCo model of the simulator, so the two cannot drift apart.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <stdexcept>
#include <string>
#include <vector>

#include "sonopath/core/error.hpp"

namespace sonopath::control {

// A robot description (URDF, tool, mount) the model cannot be built from.
class ModelError : public ConfigError {
 public:
  using ConfigError::ConfigError;
  const char* kind() const noexcept override { return "robot model error"; }
};

// The probe and its holder on the flange (data/robots/README.md). Flange frame, SI.
struct ToolParams {
  double mass_kg = 0.30;
  Eigen::Vector3d com_m = Eigen::Vector3d(0.0, 0.0, 0.075);
  Eigen::Vector3d inertia_kgm2 = Eigen::Vector3d(5.925e-4, 5.925e-4, 6.0e-5);  // principal, about the CoM
  Eigen::Vector3d tcp_m = Eigen::Vector3d(0.0, 0.0, 0.15);                     // the probe tip
};

struct LinkDescription {
  std::string name, joint_name;
  Eigen::Isometry3d joint_origin = Eigen::Isometry3d::Identity();  // the link frame in its parent's frame
  bool revolute = false;                                           // else fixed
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                 // in the link frame
  double q_min = 0, q_max = 0, dq_max = 0, tau_max = 0;            // revolute joints: the URDF's <limit>
  double mass_kg = 0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();         // in the link frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the CoM, link axes
};

struct RobotDescription {
  std::string source;                  // the URDF's path, for messages
  std::vector<LinkDescription> links;  // from the base's child to the flange, in chain order
  ToolParams tool;

  // Throws ModelError naming the file and what is wrong.
  static RobotDescription fromUrdf(const std::string& urdf_path, const ToolParams& tool,
                                   const std::string& base_link = "panda_link0",
                                   const std::string& flange_link = "panda_link8");
};

}  // namespace sonopath::control
