#pragma once
// A ControlCycle in steady scanning, for timing it: a 100-point trajectory 4 cm from the probe (within ε all
// along), a fresh perception message through the wait-free buffer every 33 cycles as from a 30 Hz camera, and
// the arm swaying a few milliradians so every cycle computes the model at a new state.

#include <memory>

#include "sonopath/system/control_cycle.hpp"

namespace sonopath::instrumentation {

// The message of a steady scan with the probe at q: the scan frame at the TCP, a 100-point path 4 cm ahead of
// it along the probe's x (within ε all along), 0.1 mm apart.
navigation::TrajectoryUpdate scanningUpdate(const control::RobotModel& model, const core::JointVector& q);

class ScanningCycle {
 public:
  ScanningCycle(const control::RobotModel& model, const control::ControllerParams& control,
                const navigation::NavigationParams& navigation);

  [[nodiscard]] control::StopReason step() noexcept;  // one 1 ms cycle, its status
  bool scanning() const noexcept { return cycle_->output().navigation.mode == navigation::Mode::kScanning; }

 private:
  std::unique_ptr<system::TrajectoryBuffer> buffer_;
  std::unique_ptr<system::ControlCycle> cycle_;
  std::unique_ptr<navigation::TrajectoryUpdate> update_;
  core::JointVector home_;
  control::RobotState state_;
  long cycles_ = 0;
};

}  // namespace sonopath::instrumentation
