#include "sonopath/control/control_cycle.hpp"

namespace sonopath::control {

namespace {

// Why the cycle stops when navigation could not step. Every status is listed and there is no default, so
// -Wswitch names a new status here.
StopReason stopReasonFor(navigation::NavigationStatus status) noexcept {
  switch (status) {
    case navigation::NavigationStatus::Ok:
      return StopReason::None;
    case navigation::NavigationStatus::NotFinite:
      return StopReason::NonFiniteInput;
    case navigation::NavigationStatus::TimeNotIncreasing:
      return StopReason::TimeNotIncreasing;
  }
  return StopReason::NonFiniteInput;  // not a value of the enum
}

ImpedanceReference impedanceReference(const navigation::NavigationOutput& n) noexcept {
  ImpedanceReference r;
  r.position_m = n.desired.position_m;
  r.orientation = n.desired.orientation;
  r.velocity = n.desired.velocity;
  r.acceleration = n.desired.acceleration;
  r.q_dn = n.q_dn;
  r.stiffness_scale = n.stiffness_scale;
  return r;
}

}  // namespace

ControlCycle::ControlCycle(const RobotModel& model, const ControllerParams& control,
                           const navigation::NavigationParams& nav, TrajectoryBuffer& perception)
    : data_(model),
      navigator_(nav),
      controller_(control, model.limits()),
      guard_(control.safety),
      perception_(perception) {}

const CycleOutput& ControlCycle::step(const RobotState& s) noexcept {
  bool fresh = false;
  const navigation::TrajectoryUpdate* newest = perception_.readLatest(&fresh);
  return step(s, fresh ? newest : nullptr);
}

const CycleOutput& ControlCycle::step(const RobotState& raw,
                                      const navigation::TrajectoryUpdate* update) noexcept {
  RobotState s = raw;
  const bool held = guard_.filter(raw.wrench_ext_base, s.wrench_ext_base) == WrenchGuard::Status::Held;
  if (!(s.q.allFinite() && s.dq.allFinite())) {
    out_.control = controller_.fail(s, nullptr, StopReason::NonFiniteInput);
    return out_;
  }
  if (!data_.compute(s.q, s.dq, out_.terms)) {
    out_.control = controller_.fail(s, nullptr, StopReason::ModelFailure);
    return out_;
  }
  navigation::NavigationInput in;
  in.time_s = s.time_s;
  in.probe_position_m = out_.terms.tcp_position_m;
  in.probe_orientation = out_.terms.tcp_orientation;
  in.q = s.q;
  in.fz_probe_N = probePushForce(s.wrench_ext_base, out_.terms.tcp_orientation);
  out_.navigation = navigator_.step(in, update);
  if (out_.navigation.status == navigation::NavigationStatus::Ok)
    out_.control = controller_.step(s, out_.terms, impedanceReference(out_.navigation));
  else
    out_.control = controller_.fail(s, &out_.terms, stopReasonFor(out_.navigation.status));
  if (held) out_.control.flags |= kWrenchHeld;
  return out_;
}

}  // namespace sonopath::control
