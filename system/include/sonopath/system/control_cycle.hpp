#pragma once
// The whole 1 kHz cycle: newest perception message from the wait-free buffer → robot model at (q, q̇) →
// navigation (reference, modes, stiffness scale) → impedance controller (torques, safety); the wrist wrench
// passes the WrenchGuard first, then loses the bias the WrenchBiasObserver estimates. Construct it, and
// the buffer, at set-up (they are large: keep them off the real-time stack); step() is noexcept, lock-free
// and allocation-free.

#include "sonopath/control/control_output.hpp"
#include "sonopath/control/impedance_controller.hpp"
#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/control/wrench_bias_observer.hpp"
#include "sonopath/control/wrench_guard.hpp"
#include "sonopath/navigation/navigator.hpp"
#include "sonopath/navigation/trajectory_update.hpp"

namespace sonopath::system {

using TrajectoryBuffer = control::LatestValueBuffer<navigation::TrajectoryUpdate>;

struct CycleOutput {
  navigation::NavigationOutput navigation;
  control::ControlOutput control;
  control::RobotTerms terms;                            // the model at this cycle's state (x = TCP pose)
  core::Vector6d wrench_bias = core::Vector6d::Zero();  // the F/T bias estimate taken off the sensor's wrench
};

class ControlCycle {
 public:
  ControlCycle(const control::RobotModel& model, const control::ControllerParams& control,
               const navigation::NavigationParams& nav, TrajectoryBuffer& perception);

  // Reads the newest message from the buffer, then steps. Returns the cycle's status, the one place it is
  // reported: kNone while the law runs, else the stop the safety layer latched (output()'s torques then
  // bring the arm to rest) until resetStop(); navigation refusing its input is a stop too.
  [[nodiscard]] control::StopReason step(const control::RobotState& state) noexcept;
  // For a caller that read the buffer itself (live mode times the read): `fresh_update` is the newest
  // message when it is new this cycle, else nullptr.
  [[nodiscard]] control::StopReason step(const control::RobotState& state,
                                         const navigation::TrajectoryUpdate* fresh_update) noexcept;
  TrajectoryBuffer& buffer() noexcept { return perception_; }
  void resetStop() noexcept {
    controller_.reset();
    guard_.reset();
    bias_.reset();
  }
  const CycleOutput& output() const noexcept { return out_; }
  control::StopReason stopReason() const noexcept { return controller_.stopReason(); }

 private:
  control::StopReason fail(const control::RobotState& state, const control::RobotTerms* terms,
                           control::StopReason reason) noexcept;

  control::RobotModelData data_;
  navigation::Navigator navigator_;
  control::ImpedanceController controller_;
  control::WrenchGuard guard_;
  control::WrenchBiasObserver bias_;
  TrajectoryBuffer& perception_;
  CycleOutput out_;
};

}  // namespace sonopath::system
