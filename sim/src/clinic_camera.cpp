#include "sonopath/sim/clinic_camera.hpp"

#include "sonopath/system/camera_rate_perception.hpp"

#include <cmath>

#include "sonopath/core/random_vector.hpp"
#include "sonopath/sim/camera_placement.hpp"

namespace sonopath::sim {

namespace {

// Where the synthetic recordings put it, toward the scanned (right) side, with their depth noise.
VirtualKinect placeCamera(const ScanWorld& world, const perception::CameraIntrinsics& intrinsics,
                          perception::DepthMode mode) {
  return VirtualKinect(
      intrinsics, mode,
      CameraPlacement{}.worldFromCamera(world.scene().restNeck(), perception::ArterySide::kRight),
      DepthNoise{});
}

}  // namespace

ClinicCamera::ClinicCamera(const ScanWorld& world, const perception::CameraIntrinsics& intrinsics,
                           perception::DepthMode mode, double joint_noise_m)
    : kinect_(placeCamera(world, intrinsics, mode)),
      camera_from_world_(kinect_.worldFromCamera().inverse()),
      base_from_camera_(world.armBase().inverse() * kinect_.worldFromCamera()),
      joint_noise_m_(joint_noise_m) {
  recording_.depth_mode = mode;
  recording_.artery_side = perception::ArterySide::kRight;
  recording_.patient_body_id = ClinicScene::kPatientBodyId;
  recording_.base_from_camera = base_from_camera_;
}

perception::RecordingFrame ClinicCamera::capture(const ScanWorld& world, const PeoplePose& people,
                                                 std::mt19937_64& rng, int index, double time_s) {
  const auto jitter = [&](perception::Body b) {
    for (auto& p : b.joints_m) p += joint_noise_m_ * core::randomVector3(gauss_, rng);
    return b;
  };
  perception::RecordingFrame f;
  f.index = index;
  f.timestamp_usec = static_cast<std::int64_t>(std::llround(time_s * 1e6));
  f.depth_mm = kinect_.render(world.scene(), rng);
  if (people.patient_present) f.bodies.push_back(jitter(world.scene().patientJoints(camera_from_world_)));
  if (people.doctor_present) f.bodies.push_back(jitter(world.scene().doctorJoints(camera_from_world_)));
  return f;
}

perception::PerceptionConfig virtualCameraPerception(const system::SystemConfig& config,
                                                     double joint_noise_m) {
  auto c = system::cameraRatePerception(config);
  c.joint_noise_m = joint_noise_m;
  return c;
}

}  // namespace sonopath::sim
