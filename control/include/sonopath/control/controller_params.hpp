#pragma once
// The controller's gains and safety limits: section "control" of the system config (docs/control.md says why
// each default is what it is).

#include <Eigen/Core>

#include "sonopath/control/energy_tank.hpp"
#include "sonopath/control/wrench_bias_observer.hpp"
#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

struct SafetyLimits {
  double max_force_N = 30.0;   // |f_e| beyond this: emergency stop (the paper's "predefined safety range")
  double max_torque_Nm = 4.0;  // |τ_e| at the TCP beyond this: emergency stop
  double max_torque_rate_Nm_per_s = 1000.0;  // Panda, every joint (docs/sources.md, Panda)
  double joint_position_margin_rad = 0.02;   // stop this close to a joint limit
  double joint_velocity_fraction = 0.95;     // stop above this fraction of dq_max
  double stop_damping_Nms_per_rad = 5.0;     // joint damping that brings the arm to rest after a stop
  int wrench_hold_cycles =
      3;  // a non-finite F/T sample, or an over-limit spike, is held over this long (wrench_guard.hpp)
  // An over-limit sample is a spike only if it is further than this from the last confirmed one: a force
  // that climbs through the limit is real, and stops the arm at once (wrench_guard.hpp).
  double wrench_spike_step_N = 5.0;
  double wrench_spike_step_Nm = 0.5;
};

struct ControllerParams {
  core::Vector6d desired_inertia =
      (core::Vector6d() << 3.0, 3.0, 3.0, 0.1, 0.1, 0.1).finished();  // M_d, kg, kg·m²
  core::Vector6d max_stiffness =
      (core::Vector6d() << 630.0, 630.0, 630.0, 30.0, 30.0, 30.0).finished();  // K_g, N/m, N·m/rad
  double max_nullspace_stiffness_per_s2 = 25.0;  // K_gn (the null-space law is in accelerations)
  core::Vector6d damping_floor =
      (core::Vector6d() << 20.0, 20.0, 20.0, 1.0, 1.0, 1.0).finished();  // C_d ≥ this, N·s/m
  double nullspace_damping_floor_per_s = 2.0;                            // K_vn ≥ this
  // Beyond the paper: a joint inside this buffer before a limit is pushed out of it through N, in every
  // mode and at every s (the null-space target follows q in recovery and guidance, so nothing else stops
  // self-motion there; docs/control.md).
  double joint_limit_buffer_rad = 0.15;
  double joint_limit_stiffness_per_s2 = 100.0;
  // Beyond the paper: hard joint bounds (saturation in the null space; docs/control.md). Each joint's
  // acceleration is bounded so that, braked at no more than joint_limit_braking, it comes to rest
  // joint_limit_guard before its limit; a joint at its bound is held there and the task redone by the
  // others, instead of the arm stopping at the safety margin.
  bool hard_joint_limits = true;
  double joint_limit_guard_rad = 0.05;  // > safety.joint_position_margin_rad
  double joint_limit_braking_rad_per_s2 = 5.0;
  // … and each joint's speed below this fraction of dq_max (a push that carries the arm, the others
  // re-solving the task around a bounded joint near a singularity), under safety.joint_velocity_fraction.
  double joint_speed_fraction = 0.8;
  double singular_value_threshold = 0.05;    // σ_min(J) below this: damped J⁺
  double max_pseudo_inverse_damping = 0.05;  // λ at σ_min = 0
  SafetyLimits safety;
  EnergyTankParams energy_tank;  // passivity for K_d(t), K_dn(t) and the moving reference (energy_tank.hpp)
  WrenchBiasParams wrench_bias;  // the F/T sensor's drift (wrench_bias_observer.hpp)

  static ControllerParams fromConfig(const core::ConfigTree& tree);  // throws ConfigError
  static core::ConfigSchema configSchema();                          // section control
};

}  // namespace sonopath::control
