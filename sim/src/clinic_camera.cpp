#include "sonopath/sim/clinic_camera.hpp"

#include <cmath>

#include "sonopath/core/random_vector.hpp"
#include "sonopath/sim/synthetic_recording.hpp"

namespace sonopath::sim {

namespace {

VirtualKinect placeCamera(const ScanWorld& world, const perception::CameraIntrinsics& intrinsics,
                          perception::DepthMode mode) {
  const SynthOptions placement;  // where the synthetic recordings put it, toward the right side
  const double az = -placement.camera_azimuth_rad;
  const Eigen::Vector3d neck = world.scene().restNeck();
  const Eigen::Vector3d eye =
      neck + Eigen::Vector3d(placement.camera_distance_m * std::cos(az),
                             placement.camera_distance_m * std::sin(az), placement.camera_height_m);
  return VirtualKinect(intrinsics, mode, VirtualKinect::lookAt(eye, neck + Eigen::Vector3d(0, 0, 0.04)),
                       placement.depth_noise);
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
  recording_.camera_to_base = base_from_camera_;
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

std::vector<perception::ExclusionCapsule> ClinicCamera::inCamera(
    const std::vector<perception::ExclusionCapsule>& volume, const Eigen::Isometry3d& camera_from_tcp) {
  std::vector<perception::ExclusionCapsule> out;
  for (auto part : volume) {
    part.a_m = camera_from_tcp * part.a_m;
    part.b_m = camera_from_tcp * part.b_m;
    out.push_back(part);
  }
  return out;
}

}  // namespace sonopath::sim
