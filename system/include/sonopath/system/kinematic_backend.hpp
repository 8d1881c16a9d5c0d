#pragma once
// A robot that follows the reference exactly: the stand-in for replaying recordings, where no arm is in the
// scene. Each 1 ms cycle it calls the callback like a real backend, then moves q by one differential-IK step
// onto the x_d that this cycle's ControlCycle produced (the torques are ignored), so trajectory generation,
// navigation's modes and the hand-off are measured on real files. No contact: f_e = 0. Not in the camera's
// view, so perception does not filter its volume out.

#include <atomic>

#include "sonopath/control/robot_backend.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/pose_reference.hpp"
#include "sonopath/system/control_cycle.hpp"

namespace sonopath::system {

class KinematicBackend : public control::RobotBackend {
 public:
  // `cycle` is the one the callback steps; its output's x_d is what the arm follows.
  KinematicBackend(const control::RobotModel& model, const core::JointVector& q0, const ControlCycle& cycle,
                   double period_s = 1e-3);

  [[nodiscard]] control::BackendResult control(control::TorqueCallback& callback) override;
  double timeS() const noexcept override { return time_s_.load(std::memory_order_relaxed); }

  // One IK step onto `desired` (public for its test): the TCP reaches it within one cycle away from
  // singularities.
  void follow(const core::PoseReference& desired) noexcept;
  const control::RobotState& state() const noexcept { return state_; }

 private:
  control::RobotModelData data_;
  const ControlCycle& cycle_;
  double period_s_;
  control::RobotState state_;
  control::RobotTerms terms_;
  std::atomic<double> time_s_{0.0};
};

}  // namespace sonopath::system
