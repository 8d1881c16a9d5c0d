#include "sonopath/control/wrench_guard.hpp"

namespace sonopath::control {

WrenchGuard::WrenchGuard(const SafetyLimits& limits) noexcept
    : max_force_N_(limits.max_force_N),
      max_torque_Nm_(limits.max_torque_Nm),
      hold_cycles_(limits.wrench_hold_cycles) {}

bool WrenchGuard::plausible(const Vector6d& w) const noexcept {
  return w.allFinite() && w.head<3>().norm() <= max_force_N_ && w.tail<3>().norm() <= max_torque_Nm_;
}

WrenchGuard::Status WrenchGuard::filter(const Vector6d& raw, Vector6d& out) noexcept {
  if (plausible(raw)) {
    held_ = 0;
    last_ = raw;
    out = raw;
    return Status::Passed;
  }
  if (held_ < hold_cycles_) {
    ++held_;
    out = last_;
    return Status::Held;
  }
  out = raw;
  return Status::Passed;
}

void WrenchGuard::reset() noexcept {
  held_ = 0;
  last_.setZero();
}

}  // namespace sonopath::control
