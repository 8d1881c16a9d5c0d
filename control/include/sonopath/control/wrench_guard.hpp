#pragma once
// The wrist wrench as the cycle may use it. A force/torque sensor drops a packet now and then (a non-finite
// sample) or spikes for a sample or two (electrical noise): neither is a collision. A sample that is not
// finite, or a spike — force or torque over the safety limit and more than the spike step from the last
// confirmed sample — is replaced by the confirmed one for up to `hold_cycles` cycles in a row; a longer run
// is passed on as it is, and the controller's safety layer stops on it
// (NonFiniteInput, ExternalForce, ExternalTorque) — hold_cycles ms late at 1 kHz, while a real collision or a
// failed sensor lasts far longer. A force that climbs through the limit is no spike: it is passed at once, so
// the stop is not late (held, a tissue force rising at 50 N/s was 0.3 N over the limit by the time it came).
// A plausible sample is confirmed when it is within the spike step of the confirmed one or of the sample
// before it (the first is confirmed as it is); a jump under the limit is used but not confirmed, so a 2-cycle
// spike whose first sample lands just under the limit is still a spike in its second. noexcept,
// allocation-free.

#include <Eigen/Core>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

class WrenchGuard {
 public:
  enum class Status { kPassed, kHeld };

  explicit WrenchGuard(const SafetyLimits& limits) noexcept;
  // The wrench to use this cycle for the raw sample `raw`.
  [[nodiscard]] Status filter(const core::Vector6d& raw, core::Vector6d& out) noexcept;
  void reset() noexcept;

 private:
  bool plausible(const core::Vector6d& w) const noexcept;
  bool near(const core::Vector6d& a, const core::Vector6d& b) const noexcept;  // within the spike steps

  double max_force_N_, max_torque_Nm_, spike_step_N_, spike_step_Nm_;
  int hold_cycles_;
  int held_ = 0;                                       // implausible samples in a row
  core::Vector6d confirmed_ = core::Vector6d::Zero();  // the reference a spike is judged against
  core::Vector6d candidate_ = core::Vector6d::Zero();  // a plausible jump, confirmed if the next agrees
  bool has_candidate_ = false;
  bool primed_ = false;  // the first plausible sample is confirmed: there is nothing to judge it against
};

}  // namespace sonopath::control
