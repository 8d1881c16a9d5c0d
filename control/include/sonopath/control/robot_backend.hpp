#pragma once
// The robot as the 1 kHz controller meets it, shaped like libfranka's torque control (docs/live.md shows how
// franka::Robot::control maps onto it): the backend owns the clock and calls the callback once per period
// with the robot's state; the callback returns joint torques WITHOUT gravity (the robot adds its own g(q), as
// the Panda does) and may say that it is finished. A communication failure ends control() with a status and a
// message; nothing is thrown through the callback.

#include <cstdint>
#include <string>

#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/joint_vector.hpp"

namespace sonopath::control {

struct TorqueCommand {
  core::JointVector tau_Nm = core::JointVector::Zero();  // commanded torque, gravity excluded
  bool finished = false;  // the last command: the backend holds the arm and control() returns
};

// When this cycle started, on the host's monotonic clock.
struct CycleTiming {
  double period_s = 0.0;         // since the previous cycle started (0 on the first): franka::Duration
  std::int64_t start_ns = 0;     // CLOCK_MONOTONIC
  std::int64_t lateness_ns = 0;  // how far after its deadline the cycle started
};

class TorqueCallback {
 public:
  virtual ~TorqueCallback() = default;
  // Runs on the backend's real-time thread: must not block, lock, allocate, log or throw.
  virtual TorqueCommand operator()(const RobotState& state, const CycleTiming& timing) noexcept = 0;
};

enum class BackendStatus : std::uint8_t {
  kFinished,            // the callback said so
  kCommunicationError,  // the robot stopped answering or refused a command (message says which)
};

struct BackendResult {
  BackendStatus status = BackendStatus::kFinished;
  long cycles = 0;
  std::string message;
};

class RobotBackend {
 public:
  virtual ~RobotBackend() = default;
  // Blocks: calls `callback` once per period until it returns finished or the connection fails.
  [[nodiscard]] virtual BackendResult control(TorqueCallback& callback) = 0;
  // The robot's clock (RobotState::time_s) as last stepped; any thread may read it.
  virtual double timeS() const noexcept = 0;
};

}  // namespace sonopath::control
