// Example 2: the loop every robot integration is — perception → wait-free buffer → 1 kHz ControlCycle.
//
//   02_control_loop SHARE_DIR [SECONDS]
//
// A perception thread turns camera frames into trajectories and publishes each into a LatestValueBuffer;
// the robot's 1 kHz torque callback steps a ControlCycle, which reads the newest trajectory from that
// buffer (wait-free: it never blocks on perception) and returns joint torques without gravity. Here the
// robot is the MuJoCo Panda (sim::SimRobotBackend, in wall-clock time) and the camera a virtual Kinect; with
// the real arm the backend is libfranka's franka::Robot::control with the same callback (docs/live.md), and
// the frames come from the Kinect. `sonopath live` is this loop with logging and fault injection.
#include <atomic>
#include <cstdio>
#include <exception>
#include <random>
#include <string>
#include <thread>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/navigation/trajectory_update.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/sim/arm_mjcf.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/sim_robot_backend.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/probe_volume.hpp"
#include "sonopath/system/system_config.hpp"

using namespace sonopath;

namespace {

// The torque callback: what runs on the robot's real-time thread. It must not block, lock, allocate, log or
// throw; ControlCycle::step does none of these.
class ScanCallback : public control::TorqueCallback {
 public:
  ScanCallback(system::ControlCycle& cycle, double duration_s) : cycle_(cycle), duration_s_(duration_s) {}

  control::TorqueCommand operator()(const control::RobotState& state,
                                    const control::CycleTiming&) noexcept override {
    // Reads the newest trajectory, then steps; a stop is latched by the safety layer (its torques then hold
    // the arm).
    stopped_ = cycle_.step(state) != control::StopReason::kNone;
    const system::CycleOutput& out = cycle_.output();
    if (out.navigation.mode == navigation::Mode::kScanning) {
      ++scanning_cycles_;
      force_sum_N_ += out.control.fz_probe_N;
    }
    control::TorqueCommand command;
    command.tau_Nm = out.control.tau_libfranka_Nm;  // the robot adds its own gravity torques
    command.finished = state.time_s >= duration_s_ || stopped_;
    return command;
  }

  long scanningCycles() const { return scanning_cycles_; }
  double meanScanningForceN() const { return scanning_cycles_ ? force_sum_N_ / scanning_cycles_ : 0.0; }
  bool stopped() const { return stopped_; }

 private:
  system::ControlCycle& cycle_;
  double duration_s_;
  long scanning_cycles_ = 0;
  double force_sum_N_ = 0.0;
  bool stopped_ = false;
};

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s SHARE_DIR [SECONDS]\n", argv[0]);
    return 2;
  }
  const std::string share = argv[1];
  const double duration_s = argc == 3 ? std::stod(argv[2]) : 20.0;
  const auto config =
      system::SystemConfig::fromConfig(core::ConfigTree::fromFile(share + "/config/default.yaml"));
  const std::uint64_t seed = 1;

  // Set-up: everything that allocates happens here, before the real-time loop starts.
  const auto model = control::RobotModel::fromRobotConfig(config.robot, share);  // the Panda, probe on it
  system::TrajectoryBuffer buffer;  // perception → control: the newest trajectory, wait-free
  system::ControlCycle cycle(model, config.control, config.navigation, buffer);

  // The simulated robot and the world it stands in; the camera renders its own copy of that world.
  const auto& world_params = config.simulation;
  sim::ScanWorld world(model.description(), sim::PatientShape{}, world_params, seed);
  sim::ScanWorld camera_world(model.description(), sim::PatientShape{}, world_params, seed);
  const core::JointVector q0 = sim::scanStartPose(model, world);
  sim::SimRobotBackend robot(world, sim::closedLoopScenarioByName("approach_only"), model, q0);
  const auto intrinsics =
      perception::readCalibrationJson(share + "/calibration/azure-kinect-calibration-001514394512.json")
          .depthIntrinsics(perception::DepthMode::kNfovUnbinned);
  const double joint_noise_m = 0.007;
  sim::ClinicCamera camera(world, intrinsics, perception::DepthMode::kNfovUnbinned, joint_noise_m);
  perception::NeckPipeline pipeline(sim::virtualCameraPerception(config, joint_noise_m), intrinsics,
                                    camera.recordingConfig());

  // The perception thread: at the camera's 30 Hz, a frame of the world as it is now, through the pipeline,
  // and its trajectory into the buffer, stamped with the robot's clock at capture.
  std::atomic<bool> stop{false};
  long frames = 0, valid_frames = 0;
  std::exception_ptr perception_error;  // a failure here leaves the buffer stale: navigation then waits
  std::thread perception_thread([&] {
    try {
      const auto probe = system::probeVolume(model.description().tool, 0.005);
      std::mt19937_64 rng(seed);
      perception::FrameResult result;  // reused: the pipeline refills its storage
      control::PeriodicClock clock(33'333'333);
      clock.start();
      while (!stop.load()) {
        const sim::WorldSnapshot& now = *robot.snapshots().readLatest();
        camera_world.reset(now.q, now.people);
        perception::RecordingFrame frame =
            camera.capture(camera_world, now.people, rng, static_cast<int>(frames), now.time_s);
        // The arm is in the camera's view: its probe's volume is cut from the neck's points.
        frame.robot = system::placeVolume(probe, camera.baseFromCamera().inverse() * model.tcpPose(now.q));
        pipeline.process(frame, result);
        navigation::fillTrajectoryUpdate(result.trajectory, camera.baseFromCamera(), now.time_s,
                                         buffer.writeSlot());
        buffer.publish();
        ++frames;
        valid_frames += result.trajectory.valid;
        clock.next();
      }
    } catch (...) {
      perception_error = std::current_exception();
    }
  });

  // The robot's loop: blocks until the callback says finished.
  ScanCallback callback(cycle, duration_s);
  const control::BackendResult result = robot.control(callback);
  stop.store(true);
  perception_thread.join();
  if (perception_error) std::rethrow_exception(perception_error);

  std::printf("%ld control cycles, %ld camera frames (%ld valid); scanned %.1f s at a mean f_z of %.1f N%s\n",
              result.cycles, frames, valid_frames, 1e-3 * static_cast<double>(callback.scanningCycles()),
              callback.meanScanningForceN(), callback.stopped() ? "; the safety layer stopped the arm" : "");
  return result.status == control::BackendStatus::kFinished && callback.scanningCycles() > 0 &&
                 !callback.stopped()
             ? 0
             : 1;
} catch (const sonopath::Error& e) {
  std::fprintf(stderr, "%s: %s\n", e.kind(), e.what());
  return 2;
}
