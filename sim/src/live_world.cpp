#include "sonopath/sim/live_world.hpp"

#include <cmath>

#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/calibration_json.hpp"

namespace sonopath::sim {

SimCameraSource::SimCameraSource(const control::RobotModel& model, const LiveWorldOptions& o,
                                 control::LatestValueBuffer<WorldSnapshot>& snapshots)
    : snapshots_(snapshots),
      replica_(std::make_unique<ScanWorld>(model.description(), PatientShape{}, o.world, o.seed)),
      clock_(static_cast<std::int64_t>(std::llround(1e9 / o.camera_rate_hz))),
      rng_(o.seed ^ 0x9e3779b97f4a7c15ULL) {
  const auto intrinsics = perception::readCalibrationJson(o.calibration_path).depthIntrinsics(o.depth_mode);
  camera_ = std::make_unique<ClinicCamera>(*replica_, intrinsics, o.depth_mode, o.joint_noise_m);
}

const perception::CameraIntrinsics& SimCameraSource::depthIntrinsics() const {
  return camera_->kinect().intrinsics();
}

bool SimCameraSource::next(system::CapturedFrame& out, const std::atomic<bool>& stop) {
  if (started_)
    clock_.next();
  else
    clock_.start(), started_ = true;
  // Across machines the first snapshot may not have arrived yet: nothing to render until it has.
  const WorldSnapshot* s = snapshots_.readLatest();
  while (!s && !stop.load()) {
    clock_.next();
    s = snapshots_.readLatest();
  }
  if (stop.load()) return false;
  out.capture_ns = control::monotonicNowNs();
  replica_->reset(s->q, s->people);
  out.frame = camera_->capture(*replica_, s->people, rng_, index_++, s->time_s);
  out.robot_time_s = s->time_s;
  out.capture_realtime_ns = s->realtime_ns;
  out.camera_ms = static_cast<double>(control::monotonicNowNs() - out.capture_ns) * 1e-6;
  return true;
}

LiveWorld::LiveWorld(const control::RobotModel& model, const LiveWorldOptions& o) {
  world_ = std::make_unique<ScanWorld>(model.description(), PatientShape{}, o.world, o.seed);
  const core::JointVector q0 = scanStartPose(model, *world_);
  backend_ = std::make_unique<SimRobotBackend>(*world_, o.scenario, model, q0);
  source_ = std::make_unique<SimCameraSource>(model, o, backend_->snapshots());
}

double LiveWorld::controlRateHz() const {
  return 1.0 / world_->timestep();
}

}  // namespace sonopath::sim
