#pragma once
// One control cycle's result: the torques in both conventions and a status. Every stop carries its reason and
// every limit that changed the torque raises a flag; nothing is clamped silently.

#include <Eigen/Core>
#include <cstdint>

#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

enum class StopReason : std::uint8_t {
  kNone,
  kExternalForce,      // |f_e| above SafetyLimits::max_force_N
  kExternalTorque,     // |τ_e| above SafetyLimits::max_torque_Nm
  kJointPosition,      // a joint within the margin of its limit
  kJointVelocity,      // a joint faster than the allowed fraction of dq_max
  kNonFiniteInput,     // NaN/Inf in the robot state or the reference
  kNonFiniteOutput,    // the law produced NaN/Inf
  kModelFailure,       // a KDL solver failed
  kTimeNotIncreasing,  // the cycle's time did not advance
};

constexpr const char* stopReasonName(StopReason r) noexcept {
  switch (r) {
    case StopReason::kNone:
      return "none";
    case StopReason::kExternalForce:
      return "external_force";
    case StopReason::kExternalTorque:
      return "external_torque";
    case StopReason::kJointPosition:
      return "joint_position";
    case StopReason::kJointVelocity:
      return "joint_velocity";
    case StopReason::kNonFiniteInput:
      return "non_finite_input";
    case StopReason::kNonFiniteOutput:
      return "non_finite_output";
    case StopReason::kModelFailure:
      return "model_failure";
    case StopReason::kTimeNotIncreasing:
      return "time_not_increasing";
  }
  return "unknown";
}

// Bits of ControlOutput::flags.
inline constexpr std::uint8_t kTorqueLimited = 1 << 0;      // a joint torque was clamped to tau_max
inline constexpr std::uint8_t kTorqueRateLimited = 1 << 1;  // a torque step was clamped to the rate limit
inline constexpr std::uint8_t kSingularityDamped = 1 << 2;  // J⁺ was damped (σ_min below the threshold)
inline constexpr std::uint8_t kWrenchHeld = 1 << 3;   // the F/T sample was implausible: the last one was used
inline constexpr std::uint8_t kTankLimited = 1 << 4;  // the energy tank applied less stiffness than asked
inline constexpr std::uint8_t kJointBounded = 1 << 5;    // a joint was held at its bound, the task redone
inline constexpr std::uint8_t kWrenchBiasHeld = 1 << 6;  // the F/T bias estimate reached its bound

struct ControlOutput {
  core::JointVector tau_full_Nm = core::JointVector::Zero();       // u of eq_controller, gravity included
  core::JointVector tau_libfranka_Nm = core::JointVector::Zero();  // u − g(q): the robot adds gravity itself
  std::uint8_t flags = 0;
  // For logs and plots.
  core::Vector6d error = core::Vector6d::Zero();       // x̃: position, rotation vector
  core::Vector6d error_rate = core::Vector6d::Zero();  // x̃̇ = J q̇ − ẋ_d
  core::Vector6d stiffness = core::Vector6d::Zero();   // K_d(t), diagonal
  core::Vector6d damping = core::Vector6d::Zero();     // C_d(t), diagonal
  double stiffness_scale = 0.0;                        // s the tank admitted: K_d = s K_g, K_dn = s K_gn
  core::Vector6d wrench = core::Vector6d::Zero();      // f_e the law used (at the TCP, base frame)
  double fz_probe_N = 0.0;                             // ᴱf_z
  // The energy tank (energy_tank.hpp): its energy, this cycle's stiffness change (the power it paid, < 0:
  // returned), what the storage lost over the last step beyond the port's work (the damping; < 0: gained),
  // and the energy injected so far that the tank did not hold.
  double tank_J = 0.0, tank_injected_W = 0.0, tank_dissipated_W = 0.0, tank_deficit_J = 0.0;
};

}  // namespace sonopath::control
