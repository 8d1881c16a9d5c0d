#pragma once
// What the controller reads from the robot each cycle, shaped like libfranka's RobotState.
//
// Convention (docs/control.md), written down once: f_e = wrench_ext_base is the wrench the ENVIRONMENT exerts
// on the probe, at the TCP, in the base frame, [force; torque]. libfranka's O_F_ext_hat_K reports the
// opposite (the wrench the robot exerts on its environment: pulling the hand along +z reads −z, libfranka
// issue #26), hence externalWrenchFromLibfranka. ᴱf_z is the probe's push on the skin along its beam (probe
// z, into the skin): ᴱf_z = −z_Eᵀ f_e,force, positive when pressing — the paper's sign (ᴱf_z ≥ 0 while
// scanning).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

struct RobotState {
  double time_s = 0.0;
  core::JointVector q = core::JointVector::Zero();          // rad
  core::JointVector dq = core::JointVector::Zero();         // rad/s
  core::Vector6d wrench_ext_base = core::Vector6d::Zero();  // f_e, N and N·m
};

// f_e from libfranka's O_F_ext_hat_K (stiffness frame K set to the TCP).
inline core::Vector6d externalWrenchFromLibfranka(const std::array<double, 6>& o_f_ext_hat_k) noexcept {
  return -Eigen::Map<const core::Vector6d>(o_f_ext_hat_k.data());
}

// ᴱf_z: the force the probe presses onto the skin along its beam, from f_e and the probe's orientation.
inline double probePushForce(const core::Vector6d& wrench_ext_base,
                             const Eigen::Quaterniond& probe_orientation) noexcept {
  return -(probe_orientation * Eigen::Vector3d::UnitZ()).dot(wrench_ext_base.head<3>());
}

}  // namespace sonopath::control
