#include "sonopath/control/wrench_guard.hpp"

namespace sonopath::control {

WrenchGuard::WrenchGuard(const SafetyLimits& limits) noexcept
    : max_force_N_(limits.max_force_N),
      max_torque_Nm_(limits.max_torque_Nm),
      spike_step_N_(limits.wrench_spike_step_N),
      spike_step_Nm_(limits.wrench_spike_step_Nm),
      hold_cycles_(limits.wrench_hold_cycles) {}

bool WrenchGuard::near(const core::Vector6d& a, const core::Vector6d& b) const noexcept {
  return (a.head<3>() - b.head<3>()).norm() <= spike_step_N_ &&
         (a.tail<3>() - b.tail<3>()).norm() <= spike_step_Nm_;
}

bool WrenchGuard::plausible(const core::Vector6d& w) const noexcept {
  if (!w.allFinite()) return false;
  const bool force_spike =
      w.head<3>().norm() > max_force_N_ && (w.head<3>() - confirmed_.head<3>()).norm() > spike_step_N_;
  const bool torque_spike =
      w.tail<3>().norm() > max_torque_Nm_ && (w.tail<3>() - confirmed_.tail<3>()).norm() > spike_step_Nm_;
  return !force_spike && !torque_spike;
}

WrenchGuard::Status WrenchGuard::filter(const core::Vector6d& raw, core::Vector6d& out) noexcept {
  if (plausible(raw)) {
    held_ = 0;
    // A jump under the limits is used as it is but becomes the reference only once the next sample agrees:
    // a spike's first sample, just under the limit, must not make its second look like a climb.
    if (!primed_ || near(raw, confirmed_) || (has_candidate_ && near(raw, candidate_))) {
      primed_ = true;
      confirmed_ = raw;
      has_candidate_ = false;
    } else {
      candidate_ = raw;
      has_candidate_ = true;
    }
    out = raw;
    return Status::kPassed;
  }
  if (held_ < hold_cycles_) {
    ++held_;
    out = confirmed_;
    return Status::kHeld;
  }
  out = raw;
  return Status::kPassed;
}

void WrenchGuard::reset() noexcept {
  held_ = 0;
  confirmed_.setZero();
  has_candidate_ = false;
  primed_ = false;
}

}  // namespace sonopath::control
