#pragma once
// `sonopath simulate`: the whole system in the loop. Every 1/30 s the virtual Kinect renders the scene (the
// arm and the doctor's hand occlude the neck as they would) and the skeletons are read off the simulated
// bodies with noise; the real perception pipeline (NeckPipeline) processes the frame on its own thread and
// its result reaches the wait-free buffer `perception_latency_s` after the capture; the 1 kHz ControlCycle
// (navigation + impedance controller) reads it, and MuJoCo steps the arm under its torques. Deterministic for
// a seed: the perception thread runs ahead in wall time but its results enter the simulation at fixed
// simulated times.

#include <cstdint>
#include <functional>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>
#include "sonopath/control/passivity_monitor.hpp"

#include "sonopath/control/control_output.hpp"
#include "sonopath/navigation/mode.hpp"
#include "sonopath/perception/depth_mode.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/cycle_log.hpp"
#include "sonopath/system/frame_log.hpp"
#include "sonopath/system/sensor_faults.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::experiment {

struct ClosedLoopOptions {
  sim::ClosedLoopScenario scenario;
  double duration_s = 0.0;  // 0: the scenario's
  std::uint64_t seed = 1;
  system::SystemConfig
      config;            // the system's one config, read once: robot, control, navigation, perception, world
  std::string data_dir;  // robot.urdf is relative to it
  std::string calibration_path;  // a real calibration.json for the virtual Kinect
  perception::DepthMode depth_mode = perception::DepthMode::kNfov2x2Binned;
  double camera_rate_hz = 30.0;
  double perception_latency_s = 0.05;    // capture → buffer, simulated
  double joint_noise_m = 0.007;          // body tracking, per axis 1σ
  double probe_filter_margin_m = 0.005;  // the self-filter's spheres exceed the probe's geoms by this
  system::SensorFaults faults;           // none by default
  // The run ends at the first cycle after this time at which the task is complete (the campaign's
  // episodes: nothing is left to happen once the scan is done and every event is over). None: at duration_s.
  std::optional<double> end_when_complete_after_s;
  std::vector<double> snapshot_times_s;  // pictures of the scene (scene_snapshot.hpp) at these times
};

struct Snapshot {
  double t_s = 0;
  navigation::Mode mode = navigation::Mode::kWaiting;
  cv::Mat image;  // BGR
};

struct ClosedLoopRun {
  std::vector<system::CycleLog> cycles;
  // The energy balance against the simulator's own wrench and motion, outside the ledger.
  control::PassivityMonitor passivity;
  std::vector<Snapshot> snapshots;
  std::vector<system::FrameLog> frames;
  double wall_s = 0;
  double control_rate_hz = 1000;
};

ClosedLoopRun runClosedLoop(const ClosedLoopOptions& options,
                            const std::function<void(double t_s, double duration_s)>& progress = nullptr);

}  // namespace sonopath::experiment
