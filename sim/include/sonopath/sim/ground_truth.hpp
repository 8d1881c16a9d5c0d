#pragma once
// ground_truth.json of a synthetic recording (docs/formats.md): per frame the true patient joints, the true
// neck surface, and the true scan frame and trajectory, all in the depth-camera frame, metres.

#include <string>
#include <vector>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/perception/body.hpp"
#include "sonopath/perception/perception_config.hpp"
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

// The perception defaults: the truth is the trajectory the pipeline is asked to find.
struct TruthSettings {
  perception::ArterySide side = perception::ArterySide::kRight;
  double artery_angle_rad = perception::PerceptionConfig{}.artery_angle_rad;
  double x_start_m = perception::PerceptionConfig{}.traj_x_start_m;
  double x_end_m = perception::PerceptionConfig{}.traj_x_end_m;
  int points = perception::PerceptionConfig{}.traj_points;
  double depth_under_skin_m = perception::PerceptionConfig{}.depth_under_skin_m;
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
  static GroundTruth fromFile(const std::string& path);  // throws InputError
};

}  // namespace sonopath::sim
