#include "sonopath/system/control_cycle.hpp"

namespace sonopath::system {

namespace {

// Why the cycle stops when navigation could not step. Every status is listed and there is no default, so
// -Wswitch names a new status here.
control::StopReason stopReasonFor(navigation::NavigationStatus status) noexcept {
  switch (status) {
    case navigation::NavigationStatus::kOk:
      return control::StopReason::kNone;
    case navigation::NavigationStatus::kNotFinite:
      return control::StopReason::kNonFiniteInput;
    case navigation::NavigationStatus::kTimeNotIncreasing:
      return control::StopReason::kTimeNotIncreasing;
  }
  return control::StopReason::kNonFiniteInput;  // not a value of the enum
}

control::ImpedanceReference impedanceReference(const navigation::NavigationOutput& n) noexcept {
  return {n.desired, n.q_dn, n.stiffness_scale};
}

}  // namespace

ControlCycle::ControlCycle(const control::RobotModel& model, const control::ControllerParams& control,
                           const navigation::NavigationParams& nav, TrajectoryBuffer& perception)
    : data_(model),
      navigator_(nav),
      controller_(control, model.limits()),
      guard_(control.safety),
      bias_(control.wrench_bias, control.singular_value_threshold, control.max_pseudo_inverse_damping),
      perception_(perception) {}

control::StopReason ControlCycle::step(const control::RobotState& s) noexcept {
  bool fresh = false;
  const navigation::TrajectoryUpdate* newest = perception_.readLatest(&fresh);
  return step(s, fresh ? newest : nullptr);
}

control::StopReason ControlCycle::step(const control::RobotState& raw,
                                       const navigation::TrajectoryUpdate* update) noexcept {
  control::RobotState s = raw;
  // The guard judges the wrench as the safety layer will see it, less the bias known so far: a spike that
  // reads 29.5 N raw is 30.6 N once a 1-N bias is taken off, and must be held, not passed to the stop.
  const core::Vector6d known_bias = bias_.bias();
  const bool held = guard_.filter(raw.wrench_ext_base - known_bias, s.wrench_ext_base) ==
                    control::WrenchGuard::Status::kHeld;
  s.wrench_ext_base += known_bias;  // the sensor's wrench again, for the observer
  if (!(s.q.allFinite() && s.dq.allFinite())) return fail(s, nullptr, control::StopReason::kNonFiniteInput);
  if (!data_.compute(s.q, s.dq, out_.terms)) return fail(s, nullptr, control::StopReason::kModelFailure);
  // The torque that acted since the last cycle is the last command (zero before the first: the robot's own
  // gravity compensation, which the observer's first call does not use).
  bias_.update(s.time_s, s.wrench_ext_base, !held, s.dq, out_.terms, out_.control.tau_full_Nm);
  out_.wrench_bias = bias_.bias();
  s.wrench_ext_base -= out_.wrench_bias;
  navigation::NavigationInput in;
  in.time_s = s.time_s;
  in.probe_position_m = out_.terms.tcp_position_m;
  in.probe_orientation = out_.terms.tcp_orientation;
  in.q = s.q;
  in.fz_probe_N = control::probePushForce(s.wrench_ext_base, out_.terms.tcp_orientation);
  const navigation::NavigationStatus navigated = navigator_.step(in, update);
  out_.navigation = navigator_.output();
  const control::StopReason stop = navigated == navigation::NavigationStatus::kOk
                                       ? controller_.step(s, out_.terms, impedanceReference(out_.navigation))
                                       : controller_.fail(s, &out_.terms, stopReasonFor(navigated));
  out_.control = controller_.output();
  if (held) out_.control.flags |= control::kWrenchHeld;
  if (bias_.saturated()) out_.control.flags |= control::kWrenchBiasHeld;
  return stop;
}

control::StopReason ControlCycle::fail(const control::RobotState& s, const control::RobotTerms* terms,
                                       control::StopReason reason) noexcept {
  const control::StopReason stop = controller_.fail(s, terms, reason);
  out_.control = controller_.output();
  return stop;
}

}  // namespace sonopath::system
