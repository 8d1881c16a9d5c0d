#pragma once
// `sonopath live`: camera, perception and the 1 kHz control thread running concurrently in wall-clock time,
// joined only by wait-free buffers and atomics (docs/live.md):
//   camera      — with the simulator, renders its own copy of the MuJoCo world at 30 Hz from the newest
//                 WorldSnapshot the robot backend published; with a recording, releases the frames at their
//                 timestamps (never faster) — into a latest-value buffer;
//   perception  — takes the newest frame (older ones are dropped and counted), runs NeckPipeline with the
//                 probe's self-filter from the newest robot state, publishes the TrajectoryUpdate;
//   control     — the backend's 1 kHz loop (SCHED_FIFO, locked memory, one core when permitted) stepping
//                 LiveController → ControlCycle;
//   logger      — low priority, drains the control thread's ring into the run's log.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/realtime_thread.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/live/fault_schedule.hpp"
#include "sonopath/live/live_controller.hpp"
#include "sonopath/perception/depth_mode.hpp"
#include "sonopath/sim/closed_loop.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"

namespace sonopath::live {

struct LiveOptions {
  // Source: the simulator with `scenario`, or a recording (k4arecorder MKV or directory) at `recording`.
  std::optional<sim::ClosedLoopScenario> scenario;
  std::string recording;
  std::optional<std::string> bodies;
  double duration_s = 0.0;  // 0: the scenario's, or the recording's length plus a second
  std::uint64_t seed = 1;
  core::ConfigTree config;
  std::string data_dir;          // robot.urdf is relative to it
  std::string calibration_path;  // the simulator's virtual Kinect
  perception::DepthMode depth_mode = perception::DepthMode::kNfov2x2Binned;
  double camera_rate_hz = 30.0;
  double joint_noise_m = 0.007;
  double probe_filter_margin_m = 0.005;
  FaultSchedule faults;
  bool realtime = true;  // ask for SCHED_FIFO, mlockall and a core
  int realtime_priority = 80;
  // Called once, on the calling thread, as soon as the control thread knows what it was refused.
  std::function<void(const std::string&)> on_realtime_warning;
};

// One camera frame as perception saw it (capture_s on the controller's clock).
struct LiveFrame {
  sim::FrameLog log;
  double camera_ms = 0.0;  // rendering or decoding before release
  double waited_ms = 0.0;  // from release until perception took it
};

struct LiveRun {
  std::vector<LiveCycleRecord> cycles;
  std::vector<LiveFrame> frames;                   // processed, in order
  std::vector<core::ScanTrajectory> trajectories;  // one per processed frame
  long frames_captured = 0, frames_dropped = 0, frames_blacked_out = 0, log_dropped = 0;
  control::RealtimeGrant realtime;
  bool interrupted = false;
  std::optional<double> stop_requested_at_s;  // none: ran to its duration without one
  double wall_s = 0.0;
  double control_rate_hz = 1000.0;
  std::string backend;  // "sim" or "kinematic"
  std::string source;
};

// Throws InputError / ConfigError / std::invalid_argument at set-up (nothing has run then); a failure inside
// a worker thread ends the run and is rethrown here once every thread has joined.
LiveRun runLive(const LiveOptions& options, const std::atomic<int>& interrupts);

// The cycle logs alone (for log.csv and the timeline).
std::vector<sim::CycleLog> cycleLogs(const LiveRun& run);

}  // namespace sonopath::live
