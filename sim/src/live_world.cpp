#include "sonopath/sim/live_world.hpp"

#include <cmath>

#include "sonopath/perception/device_calibration.hpp"

namespace sonopath::sim {

SimCameraSource::SimCameraSource(SimRobotBackend& backend, std::unique_ptr<ScanWorld> replica,
                                 std::unique_ptr<ClinicCamera> camera, double rate_hz, std::uint64_t seed)
    : backend_(backend),
      replica_(std::move(replica)),
      camera_(std::move(camera)),
      clock_(static_cast<std::int64_t>(std::llround(1e9 / rate_hz))),
      rng_(seed ^ 0x9e3779b97f4a7c15ULL) {}

const perception::CameraIntrinsics& SimCameraSource::depthIntrinsics() const {
  return camera_->kinect().intrinsics();
}

bool SimCameraSource::next(system::CapturedFrame& out, const std::atomic<bool>& stop) {
  if (started_)
    clock_.next();
  else
    clock_.start(), started_ = true;
  if (stop.load()) return false;
  out.capture_ns = control::monotonicNowNs();
  const WorldSnapshot* s = backend_.snapshots().readLatest();
  replica_->reset(s->q, s->people);
  out.frame = camera_->capture(*replica_, s->people, rng_, index_++, s->time_s);
  out.robot_time_s = s->time_s;
  out.camera_ms = static_cast<double>(control::monotonicNowNs() - out.capture_ns) * 1e-6;
  return true;
}

LiveWorld::LiveWorld(const control::RobotModel& model, const LiveWorldOptions& o) {
  const auto calibration = perception::DeviceCalibration::fromFile(o.calibration_path);
  const auto intrinsics = calibration.depthIntrinsics(o.depth_mode);
  world_ = std::make_unique<ScanWorld>(model.description(), PatientShape{}, o.world, o.seed);
  auto replica = std::make_unique<ScanWorld>(model.description(), PatientShape{}, o.world, o.seed);
  const core::JointVector q0 = scanStartPose(model, *world_);
  auto camera = std::make_unique<ClinicCamera>(*world_, intrinsics, o.depth_mode, o.joint_noise_m);
  backend_ = std::make_unique<SimRobotBackend>(*world_, o.scenario, model, q0);
  source_ = std::make_unique<SimCameraSource>(*backend_, std::move(replica), std::move(camera),
                                              o.camera_rate_hz, o.seed);
}

double LiveWorld::controlRateHz() const {
  return 1.0 / world_->timestep();
}

}  // namespace sonopath::sim
