#pragma once
// The arm's rigid-body model (orocos-kdl), built from the URDF in data/robots plus the ultrasound probe as a
// tool. Model/Data split: RobotModel is constant and shared; RobotModelData is one thread's preallocated
// workspace, whose compute() runs in the 1 kHz cycle without allocating.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>

#include "sonopath/control/robot_config.hpp"
#include "sonopath/control/robot_description.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

using Jacobian = Eigen::Matrix<double, 6, core::kJoints>;  // rows: linear, angular
using JointMatrix = Eigen::Matrix<double, core::kJoints, core::kJoints>;

struct JointLimits {
  core::JointVector q_min, q_max, dq_max, tau_max;  // from the URDF's <limit> tags
};

class RobotModel {
 public:
  // The chain of the description, with the tool appended: its tip is the TCP.
  static RobotModel fromDescription(const RobotDescription& description);
  static RobotModel fromUrdf(const std::string& urdf_path, const ToolParams& tool,
                             const std::string& base_link = "panda_link0",
                             const std::string& flange_link = "panda_link8") {
    return fromDescription(RobotDescription::fromUrdf(urdf_path, tool, base_link, flange_link));
  }
  // robot.urdf (relative to data_dir), robot.base_link, robot.flange_link, robot.tool.
  static RobotModel fromConfig(const core::ConfigTree& tree, const std::string& data_dir);
  // The same from the section already read: robot.urdf relative to data_dir unless absolute.
  static RobotModel fromRobotConfig(const RobotConfig& config, const std::string& data_dir);

  RobotModel(RobotModel&&) noexcept;
  RobotModel& operator=(RobotModel&&) noexcept;
  ~RobotModel();

  const JointLimits& limits() const { return limits_; }
  const RobotDescription& description() const { return description_; }
  static Eigen::Vector3d gravity() { return {0.0, 0.0, -9.81}; }

  // Set-up and test helpers (they allocate): poses in the base frame, potential energy Σ m g·c.
  Eigen::Isometry3d flangePose(const core::JointVector& q) const;
  Eigen::Isometry3d tcpPose(const core::JointVector& q) const;
  double potentialEnergy(const core::JointVector& q) const;
  double movingMass() const;  // links after the base, tool included

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  RobotModel();
  std::unique_ptr<Impl> impl_;
  JointLimits limits_;
  RobotDescription description_;
};

// Everything the controller needs at (q, q̇), in the base frame, at the TCP.
struct RobotTerms {
  Eigen::Vector3d tcp_position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond tcp_orientation = Eigen::Quaterniond::Identity();  // probe → base
  Jacobian jacobian = Jacobian::Zero();                                 // J(q)
  core::Vector6d jacobian_dot_qdot = core::Vector6d::Zero();            // J̇(q, q̇) q̇
  JointMatrix mass = JointMatrix::Identity();                           // M(q)
  core::JointVector coriolis = core::JointVector::Zero();               // C(q, q̇) q̇
  core::JointVector gravity = core::JointVector::Zero();                // g(q)
};

class RobotModelData {
 public:
  explicit RobotModelData(const RobotModel& model);
  ~RobotModelData();
  RobotModelData(const RobotModelData&) = delete;
  RobotModelData& operator=(const RobotModelData&) = delete;

  // false when a KDL solver reports an error. noexcept and allocation-free.
  [[nodiscard]] bool compute(const core::JointVector& q, const core::JointVector& dq,
                             RobotTerms& out) noexcept;

 private:
  struct Workspace;
  std::unique_ptr<Workspace> w_;
};

}  // namespace sonopath::control
