#pragma once
// The closed loop's physical world: the clinic scene with the Panda standing in it, stepped by MuJoCo at the
// control rate under the controller's joint torques. The people are posed by the script each step; the probe
// meets the neck through the tissue model and the doctor's hand through a grip spring, both applied to the
// probe body as external forces (MuJoCo's contact solver is off). The controller's f_e comes from the wrist
// force/torque sensor between flange and probe, compensated for the probe's weight and inertia (Newton–Euler
// with its known mass, CoM and inertia and its measured motion), moved to the TCP and the base frame, with
// configurable noise and bias.

#include <Eigen/Geometry>
#include <memory>
#include <random>

#include "sonopath/control/robot_description.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/vector6d.hpp"
#include "sonopath/sim/clinic_scene.hpp"
#include "sonopath/sim/tissue_model.hpp"
#include "sonopath/system/simulation_params.hpp"

namespace sonopath::sim {

// What the script does to the probe besides the tissue.
struct ProbeDisturbance {
  bool grabbed = false;                                     // the doctor's hand holds the probe
  Eigen::Vector3d grip_target_m = Eigen::Vector3d::Zero();  // where the hand takes the grip point (world)
  Eigen::Quaterniond grip_attitude = Eigen::Quaterniond::Identity();  // the TCP attitude it holds (world)
  Eigen::Vector3d push_N = Eigen::Vector3d::Zero();  // the patient's hand on the probe tip (world)
};

// The truth at the instant the last step started from (after reset: at rest), world frame.
struct WorldTruth {
  Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
  Eigen::Vector3d tcp_velocity_m_per_s = Eigen::Vector3d::Zero();
  TissueContact contact;
  Eigen::Vector3d grip_force_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d grip_torque_Nm = Eigen::Vector3d::Zero();  // the hand's, besides its force's moment
  core::Vector6d wrench_at_tcp =
      core::Vector6d::Zero();  // environment on probe: force, torque about the TCP (world)
  // The work the people and the tissue did on the robot (its port) from reset to this instant: each step's
  // applied wrench over the TCP's displacement and rotation in that step.
  double environment_work_J = 0.0;
};

class ScanWorld {
 public:
  ScanWorld(const control::RobotDescription& arm, const PatientShape& shape,
            const system::SimulationParams& params, std::uint64_t seed);
  ~ScanWorld();
  ScanWorld(const ScanWorld&) = delete;
  ScanWorld& operator=(const ScanWorld&) = delete;

  const ClinicScene& scene() const { return *scene_; }
  const Eigen::Isometry3d& armBase() const { return params_.arm_base; }
  double timestep() const;

  // Puts the arm at rest at q and the people at `people`.
  void reset(const core::JointVector& q, const PeoplePose& people);
  // One timestep: the people at `people`, joint torques tau_full (gravity included: a torque-controlled arm
  // whose own gravity compensation is not modelled), the disturbance on the probe.
  void step(const core::JointVector& tau_full, const PeoplePose& people, const ProbeDisturbance& disturbance);

  // What the robot reports: q, q̇ and f_e (the wrist sensor's estimate, at the TCP, base frame) at time_s.
  control::RobotState robotState(double time_s);
  // The force the sensor's configured bias (sensor.force_bias_N, flange frame) adds to robotState's f_e,
  // base frame, in the present pose.
  Eigen::Vector3d sensorForceBias() const;
  const WorldTruth& truth() const { return truth_; }
  core::JointVector jointPositions() const;  // the arm's q, exact (no sensor model)
  Eigen::Vector3d gripPoint() const;         // world

 private:
  void applyForces(const ProbeDisturbance& d, const NeckSurface& neck_before);
  void readTruth();

  system::SimulationParams params_;
  control::RobotDescription arm_;
  std::unique_ptr<ClinicScene> scene_;
  int probe_body_ = -1, tcp_site_ = -1, mount_site_ = -1, force_adr_ = -1, torque_adr_ = -1;
  int arm_qpos_ = 0, arm_dof_ = 0;
  WorldTruth truth_;
  Eigen::Isometry3d last_tcp_ = Eigen::Isometry3d::Identity();  // where the last step's wrench was applied
  std::mt19937_64 rng_;
};

// The probe's start: 22 cm out from the right side of the neck of the seated patient at rest, its beam toward
// the neck (the IK of that pose from several seeds). Resets `world` to that patient with the arm at q = 0.
// Throws std::runtime_error when the arm cannot reach it from its base.
core::JointVector scanStartPose(const control::RobotModel& model, ScanWorld& world);

}  // namespace sonopath::sim
