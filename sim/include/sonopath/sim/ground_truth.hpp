#pragma once
// ground_truth.json of a synthetic recording (docs/formats.md): per frame the true patient joints, the true
// neck surface, and the true scan frame and trajectory, all in the depth-camera frame, metres.

#include <string>
#include <vector>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/perception/body.hpp"
#include "sonopath/perception/recording_config.hpp"
#include "sonopath/sim/clinic_scene.hpp"

namespace sonopath::sim {

struct TruthFrame {
  bool patient_present = true;
  bool trajectory_visible = true;   // every true skin point is seen by the camera (no occlusion)
  perception::Body patient;         // noise-free joints
  NeckSurface neck;                 // camera frame
  core::ScanTrajectory trajectory;  // frame index and time, true scan frame and trajectory
};

struct TruthSettings {
  perception::ArterySide side = perception::ArterySide::kRight;
  double artery_angle_rad = 1.0471975511965976;
  double x_start_m = 0.0, x_end_m = 0.08;
  int points = 100;
  double depth_under_skin_m = 0.03;
};

// The truth of the scene's current pose, seen from the camera (camera_from_world maps world → camera).
TruthFrame truthFromScene(const ClinicScene& scene, const Eigen::Isometry3d& camera_from_world,
                          const TruthSettings& settings);

struct GroundTruth {
  std::string scenario;
  TruthSettings settings;
  double joint_noise_m = 0;
  std::vector<TruthFrame> frames;

  void writeFile(const std::string& path) const;
  static GroundTruth fromFile(const std::string& path);  // throws perception::InputError
};

}  // namespace sonopath::sim
