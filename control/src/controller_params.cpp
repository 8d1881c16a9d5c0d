#include "sonopath/control/controller_params.hpp"

#include <string>

#include "sonopath/core/config_schema.hpp"

namespace sonopath::control {

namespace {

using P = ControllerParams;
using R = core::ConfigRange;

const core::ConfigSection<P>& section() {
  static const auto s =
      core::ConfigSection<P>()
          .heading("control",
                   "The impedance controller (docs/control.md). Pairs: [translational, rotational].")
          .pair("control.desired_inertia", &P::desired_inertia, R::positive(), "M_d: kg, kg·m²")
          .pair("control.max_stiffness", &P::max_stiffness, R::positive(), "K_g: N/m, N·m/rad")
          .number("control.max_nullspace_stiffness_per_s2", &P::max_nullspace_stiffness_per_s2, R::positive(),
                  "K_gn")
          .pair("control.damping_floor", &P::damping_floor, R::positive(),
                "C_d never below this: the released arm stops")
          .number("control.nullspace_damping_floor_per_s", &P::nullspace_damping_floor_per_s, R::positive(),
                  "K_vn never below this")
          .number("control.joint_limit_buffer_rad", &P::joint_limit_buffer_rad, R::nonNegative(),
                  "a joint this close to a limit is pushed back")
          .number("control.joint_limit_stiffness_per_s2", &P::joint_limit_stiffness_per_s2, R::nonNegative(),
                  "… through the null space, in every mode")
          .flag("control.hard_joint_limits", &P::hard_joint_limits,
                "bound each joint's acceleration, redo the task with the others")
          .number("control.joint_limit_guard_rad", &P::joint_limit_guard_rad, R::positive(),
                  "a joint comes to rest this far before its limit")
          .number("control.joint_limit_braking_rad_per_s2", &P::joint_limit_braking_rad_per_s2, R::positive(),
                  "braked at no more than this")
          .number("control.joint_speed_fraction", &P::joint_speed_fraction, R{0.0, 1.0, true, false},
                  "the bounds also hold |dq| under this fraction of dq_max")
          .number("control.singular_value_threshold", &P::singular_value_threshold, R::positive(),
                  "σ_min(J) below this: damped J⁺")
          .number("control.max_pseudo_inverse_damping", &P::max_pseudo_inverse_damping, R::positive(),
                  "λ at σ_min = 0")
          .heading("control.safety", "emergency stop (docs/control.md)")
          .number(
              "control.safety.max_force_N", [](P& p) -> double& { return p.safety.max_force_N; },
              R::positive(), "contact force above: stop (docs/sources.md)")
          .number(
              "control.safety.max_torque_Nm", [](P& p) -> double& { return p.safety.max_torque_Nm; },
              R::positive(), "")
          .number(
              "control.safety.max_torque_rate_Nm_per_s",
              [](P& p) -> double& { return p.safety.max_torque_rate_Nm_per_s; }, R::positive(),
              "Panda (docs/sources.md)")
          .number(
              "control.safety.joint_position_margin_rad",
              [](P& p) -> double& { return p.safety.joint_position_margin_rad; }, R::positive(), "")
          .number(
              "control.safety.joint_velocity_fraction",
              [](P& p) -> double& { return p.safety.joint_velocity_fraction; }, R{0.0, 1.0, true, false},
              "of dq_max")
          .number(
              "control.safety.stop_damping_Nms_per_rad",
              [](P& p) -> double& { return p.safety.stop_damping_Nms_per_rad; }, R::positive(), "")
          .integer(
              "control.safety.wrench_hold_cycles", [](P& p) -> int& { return p.safety.wrench_hold_cycles; },
              R::closed(0, 50), "a NaN F/T sample or a spike: the last good one this long")
          .number(
              "control.safety.wrench_spike_step_N",
              [](P& p) -> double& { return p.safety.wrench_spike_step_N; }, R::positive(),
              "over the limit and this far from the last confirmed sample: a spike")
          .number(
              "control.safety.wrench_spike_step_Nm",
              [](P& p) -> double& { return p.safety.wrench_spike_step_Nm; }, R::positive(), "")
          .heading("control.energy_tank",
                   "passivity at the port (f_e, x_dot) for K_d(t) and all else the loop does")
          .flag(
              "control.energy_tank.enabled", [](P& p) -> bool& { return p.energy_tank.enabled; },
              "false: the ledger is kept and its deficit reported, nothing limited")
          .number(
              "control.energy_tank.initial_J", [](P& p) -> double& { return p.energy_tank.initial_J; },
              R::positive(), "")
          .number(
              "control.energy_tank.max_J", [](P& p) -> double& { return p.energy_tank.max_J; }, R::positive(),
              "refills stop here")
          .number(
              "control.energy_tank.min_J", [](P& p) -> double& { return p.energy_tank.min_J; }, R::positive(),
              "never spent below this")
          .number(
              "control.energy_tank.force_uncertainty_N",
              [](P& p) -> double& { return p.energy_tank.force_uncertainty_N; }, R::atLeast(0.0),
              "f_e's error (1 sigma per sample): the port's work is booked this much lower per metre")
          .number(
              "control.energy_tank.torque_uncertainty_Nm",
              [](P& p) -> double& { return p.energy_tank.torque_uncertainty_Nm; }, R::atLeast(0.0),
              "per radian")
          .heading("control.wrench_bias", "the F/T sensor's drift, estimated against the arm's model")
          .flag(
              "control.wrench_bias.estimate", [](P& p) -> bool& { return p.wrench_bias.enabled; },
              "false: the sensor's wrench as it is")
          .number(
              "control.wrench_bias.time_constant_s",
              [](P& p) -> double& { return p.wrench_bias.time_constant_s; }, R::positive(),
              "of the bias loop (a ramp followed without lag)")
          .number(
              "control.wrench_bias.max_force_N", [](P& p) -> double& { return p.wrench_bias.max_force_N; },
              R::positive(), "a larger bias is a broken sensor: held here and flagged")
          .number(
              "control.wrench_bias.max_torque_Nm",
              [](P& p) -> double& { return p.wrench_bias.max_torque_Nm; }, R::positive(), "");
  return s;
}

}  // namespace

core::ConfigSchema ControllerParams::configSchema() {
  return section().schema();
}

ControllerParams ControllerParams::fromConfig(const core::ConfigTree& t) {
  const ControllerParams p = section().read(t);
  const EnergyTankParams& e = p.energy_tank;
  if (!(e.min_J < e.initial_J && e.initial_J <= e.max_J))
    throw ConfigError(t.sourceOfAny({"control.energy_tank.min_J", "control.energy_tank.initial_J",
                                     "control.energy_tank.max_J"}) +
                      ": control.energy_tank.min_J < control.energy_tank.initial_J <= "
                      "control.energy_tank.max_J is needed, not " +
                      std::to_string(e.min_J) + ", " + std::to_string(e.initial_J) + ", " +
                      std::to_string(e.max_J));
  if (!(p.joint_limit_guard_rad > p.safety.joint_position_margin_rad))
    throw ConfigError(
        t.sourceOfAny({"control.joint_limit_guard_rad", "control.safety.joint_position_margin_rad"}) +
        ": control.joint_limit_guard_rad must exceed control.safety.joint_position_margin_rad, not " +
        std::to_string(p.joint_limit_guard_rad) +
        " <= " + std::to_string(p.safety.joint_position_margin_rad));
  if (!(p.joint_speed_fraction < p.safety.joint_velocity_fraction))
    throw ConfigError(
        t.sourceOfAny({"control.joint_speed_fraction", "control.safety.joint_velocity_fraction"}) +
        ": control.joint_speed_fraction must be below control.safety.joint_velocity_fraction (the bounds "
        "would let a joint reach the speed that stops the arm), not " +
        std::to_string(p.joint_speed_fraction) + " >= " + std::to_string(p.safety.joint_velocity_fraction));
  return p;
}

}  // namespace sonopath::control
