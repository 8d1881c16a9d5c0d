#pragma once
// The wrist wrench as the cycle may use it. A force/torque sensor drops a packet now and then (a non-finite
// sample) or spikes for a sample or two (electrical noise): neither is a collision. A sample that is not
// finite, or a spike — force or torque over the safety limit and a jump of more than the spike step from the
// last plausible sample in one cycle — is replaced by the last plausible one for up to `hold_cycles` cycles
// in a row; a longer run is passed on as it is, and the controller's safety layer stops on it
// (NonFiniteInput, ExternalForce, ExternalTorque) — hold_cycles ms late at 1 kHz, while a real collision or a
// failed sensor lasts far longer. A force that climbs through the limit is no spike: it is passed at once, so
// the stop is not late (held, a tissue force rising at 50 N/s was 0.3 N over the limit by the time it came).
// noexcept, allocation-free.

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

  double max_force_N_, max_torque_Nm_, spike_step_N_, spike_step_Nm_;
  int hold_cycles_;
  int held_ = 0;  // implausible samples in a row
  core::Vector6d last_ = core::Vector6d::Zero();
};

}  // namespace sonopath::control
