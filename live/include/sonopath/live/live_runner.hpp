#pragma once
// `sonopath live`: camera, perception and the 1 kHz control thread running concurrently in wall-clock time,
// joined only by wait-free buffers and atomics (docs/live.md):
//   camera      — the FrameSource's frames (the simulator's virtual Kinect, a recording released at its
//                 timestamps), with the sensor faults applied, into a latest-value buffer;
//   perception  — takes the newest frame (older ones are dropped and counted), runs NeckPipeline with the
//                 probe's self-filter from the newest robot state, publishes the TrajectoryUpdate;
//   control     — the backend's 1 kHz loop (SCHED_FIFO, locked memory, one core when permitted) stepping
//                 LiveController → ControlCycle;
//   logger      — low priority, drains the control thread's ring into the run's log (LiveRun, or a
//                 RecordSink that streams it to disk).

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/realtime_thread.hpp"
#include "sonopath/control/robot_backend.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/live/live_controller.hpp"
#include "sonopath/live/record_sink.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/frame_log.hpp"
#include "sonopath/system/frame_source.hpp"
#include "sonopath/system/sensor_faults.hpp"
#include "sonopath/system/state_publisher.hpp"
#include "sonopath/system/trajectory_sink.hpp"
#include "sonopath/system/truth_annotator.hpp"

namespace sonopath::live {

// What a run is made of, built by its command and owned there. Both halves in one process: a camera and an
// arm with the cycle between them (perception publishes into its buffer). The camera PC alone: a source and a
// sink, no backend. The robot PC alone: a backend and the cycle, no source (the buffer is fed from afar).
struct LiveParts {
  const control::RobotModel* model = nullptr;
  system::ControlCycle* cycle = nullptr;  // with a backend
  control::RobotBackend* backend = nullptr;
  const system::TruthAnnotator* truth = nullptr;
  system::StatePublisher* state_publisher = nullptr;  // the robot PC's: joint states and status
  double control_rate_hz = 1000.0;

  system::FrameSource* source = nullptr;
  perception::PerceptionConfig perception;  // facing `source`'s camera
  bool arm_in_view = false;                 // the self-filter cuts the probe out of each frame
  // Where perception's results go; none: the cycle's buffer.
  system::TrajectorySink* sink = nullptr;
  // The arm's newest state for the self-filter; none: the controller's own (both halves here).
  control::LatestValueBuffer<control::RobotState>* robot_states = nullptr;
  // The robot's clock for the fault windows and the frame log; none: the backend's.
  std::function<double()> robot_time_s;

  std::string source_name, backend_name;  // for the summary
};

struct LiveOptions {
  double duration_s = 0.0;  // on the robot's clock; > 0
  double probe_filter_margin_m = 0.005;
  // The camera's faults (blackouts, stalls, skeleton losses, joint outliers, walkers); those of the robot's
  // sensors are the simulator's alone, and runLive refuses them.
  system::SensorFaults faults;
  bool realtime = true;  // ask for SCHED_FIFO, mlockall and a core
  // The camera waits until perception has taken each frame: none is dropped, and a recording's replay falls
  // behind its timestamps when perception is slower than the camera (a replay's results then do not depend
  // on how busy the machine is). A real camera cannot wait: off by default.
  bool every_frame = false;
  int realtime_priority = 80;
  // Called once, on the calling thread, as soon as the control thread knows what it was refused.
  std::function<void(const std::string&)> on_realtime_warning;
  // Where the records go while the run goes on; none: LiveRun keeps them (cycles, frames, trajectories).
  RecordSink* records = nullptr;
  // For the summary: the simulated scenario and its seed, when the source is the simulator.
  std::optional<std::string> scenario;
  std::uint64_t seed = 1;
};

// One camera frame as perception saw it (capture_s on the controller's clock).
struct LiveFrame {
  system::FrameLog log;
  double camera_ms = 0.0;  // rendering or decoding before release
  double waited_ms = 0.0;  // from release until perception took it
};

struct LiveRun {
  // Without LiveOptions::records; with them, these stay empty.
  std::vector<LiveCycleRecord> cycles;
  std::vector<LiveFrame> frames;                   // processed, in order
  std::vector<core::ScanTrajectory> trajectories;  // one per processed frame
  long frames_captured = 0, frames_processed = 0, frames_dropped = 0, frames_blacked_out = 0, log_dropped = 0;
  control::RealtimeGrant realtime;
  bool interrupted = false;
  std::optional<double> stop_requested_at_s;  // none: ran to its duration without one
  std::optional<double> robot_clock_zero_realtime_s, robot_clock_zero_realtime_at_end_s;  // LiveController's
  double wall_s = 0.0;
  double control_rate_hz = 1000.0;
  std::string backend;  // LiveParts' names
  std::string source;
};

// Runs the threads the parts call for, until the duration on the robot's clock (without a backend: in wall
// time, or once the source has no more frames), an interrupt or a failed worker. Throws ConfigError at set-up
// (nothing has run then); a failure inside a worker thread ends the run and is rethrown here once every
// thread has joined.
LiveRun runLive(const LiveParts& parts, const LiveOptions& options, const std::atomic<int>& interrupts);

}  // namespace sonopath::live
