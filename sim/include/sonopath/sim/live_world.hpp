#pragma once
// The simulator as live mode's camera and arm (`live --source sim`): the MuJoCo Panda as the robot backend
// (SimRobotBackend, whose world also gives each cycle's truth) and the virtual Kinect as the frame source,
// which renders its own copy of the world at camera rate from the newest WorldSnapshot the backend
// published, so that it shares nothing else with the 1 kHz thread.

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/perception/depth_mode.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "sonopath/sim/sim_robot_backend.hpp"
#include "sonopath/system/frame_source.hpp"
#include "sonopath/system/simulation_params.hpp"

namespace sonopath::sim {

struct LiveWorldOptions {
  ClosedLoopScenario scenario;
  std::uint64_t seed = 1;
  system::SimulationParams world;
  std::string calibration_path;  // a real calibration.json for the virtual Kinect
  perception::DepthMode depth_mode = perception::DepthMode::kNfov2x2Binned;
  double camera_rate_hz = 30.0;
  double joint_noise_m = 0.007;  // body tracking, per axis 1σ
};

// The virtual Kinect at camera rate, posed from the newest snapshot of the world: the backend's in one
// process, the control node's across machines. Throws InputError for an unreadable calibration.
class SimCameraSource : public system::FrameSource {
 public:
  SimCameraSource(const control::RobotModel& model, const LiveWorldOptions& options,
                  control::LatestValueBuffer<WorldSnapshot>& snapshots);

  bool next(system::CapturedFrame& out, const std::atomic<bool>& stop) override;
  const perception::CameraIntrinsics& depthIntrinsics() const override;
  const perception::RecordingConfig& recordingConfig() const override { return camera_->recordingConfig(); }
  Eigen::Isometry3d baseFromCamera() const override { return camera_->baseFromCamera(); }

 private:
  control::LatestValueBuffer<WorldSnapshot>& snapshots_;
  std::unique_ptr<ScanWorld> replica_;
  std::unique_ptr<ClinicCamera> camera_;
  control::PeriodicClock clock_;
  std::mt19937_64 rng_;
  int index_ = 0;
  bool started_ = false;
};

// Both halves in one process: the backend and the camera on its snapshots.
class LiveWorld {
 public:
  LiveWorld(const control::RobotModel& model, const LiveWorldOptions& options);

  SimRobotBackend& backend() noexcept { return *backend_; }
  SimCameraSource& source() noexcept { return *source_; }
  double controlRateHz() const;

 private:
  std::unique_ptr<ScanWorld> world_;
  std::unique_ptr<SimRobotBackend> backend_;
  std::unique_ptr<SimCameraSource> source_;
};

}  // namespace sonopath::sim
