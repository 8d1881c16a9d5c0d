#pragma once
// The torque callback of live mode, on the backend's 1 kHz thread: reads the newest perception message from
// the wait-free buffer (timed), steps ControlCycle, publishes the robot state for perception's self-filter,
// and pushes one record per cycle into a preallocated ring that a low-priority thread writes out. Never
// blocks, locks, allocates, logs or throws (the allocation test covers it).
//
// Ending: at `duration_s` on the robot's clock, when `interrupts` turns non-zero (Ctrl-C) or `abort` true (a
// worker thread failed), the arm is
// brought to rest before the callback says finished: perception's messages are no longer taken, so the
// reference goes stale and navigation enters waiting mode, which holds the pose it entered with; once in
// waiting with every joint slower than `rest_speed_rad_per_s` for `rest_hold_s` (or after
// `wind_down_limit_s`) the callback finishes.

#include <atomic>
#include <cstdint>
#include <optional>

#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/control/robot_backend.hpp"
#include "sonopath/control/spsc_ring.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/control_status.hpp"
#include "sonopath/system/cycle_log.hpp"
#include "sonopath/system/truth_annotator.hpp"

namespace sonopath::live {

// One control cycle as the logger receives it.
struct LiveCycleRecord {
  system::CycleLog log;
  std::int64_t period_ns = 0;    // since the previous cycle started
  std::int64_t lateness_ns = 0;  // after its deadline
  std::int64_t compute_ns = 0;   // the callback's own time: buffer read, ControlCycle, publishing, ring
  std::int64_t read_ns = 0;      // the buffer read alone
  std::optional<double> frame_to_reference_ms;  // on the cycle a new message became visible: capture → here
  bool reference_available = false;             // navigation had a trajectory (not stale)
};

struct WindDown {
  double rest_speed_rad_per_s = 0.02;
  double rest_hold_s = 0.1;
  double wind_down_limit_s = 3.0;  // after the stop request, whatever the arm does
};

class LiveController : public control::TorqueCallback {
 public:
  // `truth`: the world's truth for the log (nullptr without one).
  LiveController(system::ControlCycle& cycle, control::SpscRing<LiveCycleRecord>& log, double duration_s,
                 const std::atomic<int>& interrupts, const std::atomic<bool>& abort,
                 const system::TruthAnnotator* truth, const WindDown& wind_down = {});

  control::TorqueCommand operator()(const control::RobotState& state,
                                    const control::CycleTiming& timing) noexcept override;

  // Consumer: perception (the probe's self-filter), or the link that publishes joint states.
  control::LatestValueBuffer<control::RobotState>& robotStates() noexcept { return states_; }
  // Consumer: the link that publishes the status.
  control::LatestValueBuffer<system::ControlStatus>& status() noexcept { return status_; }
  // After control() has returned.
  long droppedRecords() const noexcept { return dropped_; }
  bool interrupted() const noexcept { return interrupted_; }
  std::optional<double> stopRequestedAtS() const noexcept { return stop_at_s_; }
  // CLOCK_REALTIME when the robot's clock read 0, seen from the first cycle and from the last: maps a wall
  // time onto the robot's clock (which may fall behind, in the simulator: the two differ by that drift).
  std::optional<double> robotClockZeroRealtimeS() const noexcept { return robot_zero_realtime_s_; }
  std::optional<double> robotClockZeroRealtimeAtEndS() const noexcept { return robot_zero_realtime_end_s_; }

 private:
  system::ControlCycle& cycle_;
  control::SpscRing<LiveCycleRecord>& log_;
  double duration_s_;
  const std::atomic<int>& interrupts_;
  const std::atomic<bool>& abort_;
  const system::TruthAnnotator* truth_;
  WindDown wind_down_;
  control::LatestValueBuffer<control::RobotState> states_;
  control::LatestValueBuffer<system::ControlStatus> status_;
  LiveCycleRecord record_;
  long dropped_ = 0;
  bool interrupted_ = false;
  std::optional<double> stop_at_s_;  // none: running
  std::optional<double> robot_zero_realtime_s_, robot_zero_realtime_end_s_;
  std::optional<double> rest_since_s_;
};

}  // namespace sonopath::live
