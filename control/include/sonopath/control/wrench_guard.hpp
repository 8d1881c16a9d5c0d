#pragma once
// The wrist wrench as the cycle may use it. A force/torque sensor drops a packet now and then (a non-finite
// sample) or spikes for a sample or two (electrical noise): neither is a collision. A sample that is not
// finite, or whose force or torque is over the safety limits, is replaced by the last plausible one for up
// to `hold_cycles` cycles in a row; a longer run is passed on as it is, and the controller's safety layer
// stops on it (NonFiniteInput, ExternalForce, ExternalTorque) — hold_cycles ms late at 1 kHz, while a real
// collision or a failed sensor lasts far longer. noexcept, allocation-free.

#include <Eigen/Core>

#include "sonopath/control/controller_params.hpp"

namespace sonopath::control {

class WrenchGuard {
 public:
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  enum class Status { Passed, Held };

  explicit WrenchGuard(const SafetyLimits& limits) noexcept;
  // The wrench to use this cycle for the raw sample `raw`.
  Status filter(const Vector6d& raw, Vector6d& out) noexcept;
  void reset() noexcept;

 private:
  bool plausible(const Vector6d& w) const noexcept;

  double max_force_N_, max_torque_Nm_;
  int hold_cycles_;
  int held_ = 0;  // implausible samples in a row
  Vector6d last_ = Vector6d::Zero();
};

}  // namespace sonopath::control
