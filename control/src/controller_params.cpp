#include "sonopath/control/controller_params.hpp"

#include <string>

namespace sonopath::control {

namespace {

using Vector6d = ControllerParams::Vector6d;

// [translational, rotational] pair → the diagonal 6-vector.
Vector6d pair(const core::ConfigTree& t, const std::string& key, const Vector6d& fallback) {
  const auto v = t.getDoubles(key);
  if (!v) return fallback;
  if (v->size() != 2 || !((*v)[0] > 0.0) || !((*v)[1] > 0.0))
    throw ConfigError(t.sourceOf(key) + ": " + key + " must be [translational, rotational], both positive");
  Vector6d out;
  out << (*v)[0], (*v)[0], (*v)[0], (*v)[1], (*v)[1], (*v)[1];
  return out;
}

}  // namespace

ControllerParams ControllerParams::fromConfig(const core::ConfigTree& t) {
  ControllerParams p;
  p.desired_inertia = pair(t, "control.desired_inertia", p.desired_inertia);
  p.max_stiffness = pair(t, "control.max_stiffness", p.max_stiffness);
  p.damping_floor = pair(t, "control.damping_floor", p.damping_floor);
  p.max_nullspace_stiffness_per_s2 =
      t.getPositive("control.max_nullspace_stiffness_per_s2", p.max_nullspace_stiffness_per_s2);
  p.nullspace_damping_floor_per_s =
      t.getPositive("control.nullspace_damping_floor_per_s", p.nullspace_damping_floor_per_s);
  p.joint_limit_buffer_rad = t.getNonNegative("control.joint_limit_buffer_rad", p.joint_limit_buffer_rad);
  p.joint_limit_stiffness_per_s2 =
      t.getNonNegative("control.joint_limit_stiffness_per_s2", p.joint_limit_stiffness_per_s2);
  p.singular_value_threshold = t.getPositive("control.singular_value_threshold", p.singular_value_threshold);
  p.max_pseudo_inverse_damping =
      t.getPositive("control.max_pseudo_inverse_damping", p.max_pseudo_inverse_damping);
  SafetyLimits& s = p.safety;
  s.max_force_N = t.getPositive("control.safety.max_force_N", s.max_force_N);
  s.max_torque_Nm = t.getPositive("control.safety.max_torque_Nm", s.max_torque_Nm);
  s.max_torque_rate_Nm_per_s =
      t.getPositive("control.safety.max_torque_rate_Nm_per_s", s.max_torque_rate_Nm_per_s);
  s.joint_position_margin_rad =
      t.getPositive("control.safety.joint_position_margin_rad", s.joint_position_margin_rad);
  s.joint_velocity_fraction =
      t.getPositive("control.safety.joint_velocity_fraction", s.joint_velocity_fraction);
  s.stop_damping_Nms_per_rad =
      t.getPositive("control.safety.stop_damping_Nms_per_rad", s.stop_damping_Nms_per_rad);
  s.wrench_hold_cycles = t.getInt("control.safety.wrench_hold_cycles", s.wrench_hold_cycles);
  s.wrench_spike_step_N = t.getPositive("control.safety.wrench_spike_step_N", s.wrench_spike_step_N);
  s.wrench_spike_step_Nm = t.getPositive("control.safety.wrench_spike_step_Nm", s.wrench_spike_step_Nm);
  EnergyTankParams& e = p.energy_tank;
  e.enabled = t.getBool("control.energy_tank.enabled", e.enabled);
  e.initial_J = t.getPositive("control.energy_tank.initial_J", e.initial_J);
  e.max_J = t.getPositive("control.energy_tank.max_J", e.max_J);
  e.min_J = t.getPositive("control.energy_tank.min_J", e.min_J);
  if (!(e.min_J < e.initial_J && e.initial_J <= e.max_J))
    throw ConfigError(t.sourceOfAny({"control.energy_tank.min_J", "control.energy_tank.initial_J",
                                     "control.energy_tank.max_J"}) +
                      ": control.energy_tank.min_J < control.energy_tank.initial_J <= "
                      "control.energy_tank.max_J is needed, not " +
                      std::to_string(e.min_J) + ", " + std::to_string(e.initial_J) + ", " +
                      std::to_string(e.max_J));
  if (s.wrench_hold_cycles < 0 || s.wrench_hold_cycles > 50)
    throw ConfigError(t.sourceOf("control.safety.wrench_hold_cycles") +
                      ": control.safety.wrench_hold_cycles must be in [0, 50], not " +
                      std::to_string(s.wrench_hold_cycles));
  if (s.joint_velocity_fraction > 1.0)
    throw ConfigError(t.sourceOf("control.safety.joint_velocity_fraction") +
                      ": control.safety.joint_velocity_fraction must not exceed 1");
  return p;
}

}  // namespace sonopath::control
