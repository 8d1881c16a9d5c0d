#pragma once
// The virtual Kinect of the closed loop (`simulate`) and of live mode (`live --source sim`): where it stands
// (as in the synthetic recordings: 0.85 m from the neck, 35° toward the scanned right side), what it tells
// perception about itself (RecordingConfig: camera → base extrinsics, artery side, patient body id), and one
// capture: depth of the scene as it is and the people's skeletons with body-tracking noise.

#include <Eigen/Geometry>
#include <random>
#include <vector>

#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/sim/people_pose.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "sonopath/sim/virtual_kinect.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::sim {

class ClinicCamera {
 public:
  ClinicCamera(const ScanWorld& world, const perception::CameraIntrinsics& intrinsics,
               perception::DepthMode mode, double joint_noise_m);

  // Depth and skeletons of `world` now (the people present per `people`); `robot` stays empty.
  perception::RecordingFrame capture(const ScanWorld& world, const PeoplePose& people, std::mt19937_64& rng,
                                     int index, double time_s);

  const VirtualKinect& kinect() const { return kinect_; }
  const Eigen::Isometry3d& cameraFromWorld() const { return camera_from_world_; }
  const Eigen::Isometry3d& baseFromCamera() const { return base_from_camera_; }
  const perception::RecordingConfig& recordingConfig() const { return recording_; }

 private:
  VirtualKinect kinect_;
  Eigen::Isometry3d camera_from_world_, base_from_camera_;
  perception::RecordingConfig recording_;
  double joint_noise_m_;
  std::normal_distribution<double> gauss_{0.0, 1.0};  // one stream across captures
};

// The perception config facing the virtual Kinect: told its skeletons' joint noise, as one configures a
// tracker's measured noise, so that the frame estimate's σ is the camera's (docs/simulation.md).
perception::PerceptionConfig virtualCameraPerception(const system::SystemConfig& config,
                                                     double joint_noise_m);

}  // namespace sonopath::sim
