#pragma once
// The faults sonopath injects into its sensors and perception, one description for every run: the fault
// campaign and `simulate` (sim's closed loop), and `live`, `perceive` and `control` (the --camera-blackout,
// --perception-stall and --skeleton-loss windows). The camera goes dark, perception stalls, the skeletons
// vanish, a skeleton joint jumps, a second person walks through the view between the camera and the patient,
// the wrist F/T sensor spikes, drops samples (NaN) or drifts, and the joint velocities are noisy. Times are
// on the controller's clock (RobotState::time_s). The people's own behaviour is the simulated scenario's.

#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/interval.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {
class RayTable;
}

namespace sonopath::system {

struct JointOutlier {
  double at_s = 0;                                     // the first capture at or after this time
  int joint = 0;                                       // perception::JointId index, in the patient's skeleton
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // camera frame
};
// Walks across the view at this distance from the camera, occluding what is behind (a standing torso, 0.40 m
// wide, 0.24 m deep), with a skeleton of its own (body id kWalkerBodyId).
struct Walker {
  core::Interval when;
  double distance_m = 0.5;
};
// The wrist sensor: an added force (a spike) or non-finite samples (a dropped packet) for `cycles` cycles.
struct WrenchGlitch {
  double at_s = 0;
  int cycles = 1;
  bool non_finite = false;
  Eigen::Vector3d force_N = Eigen::Vector3d::Zero();  // base frame
};
// The sensor's force bias grows at `rate` over the interval and stays.
struct BiasDrift {
  core::Interval when;
  Eigen::Vector3d rate_N_per_s = Eigen::Vector3d::Zero();  // base frame
};

// A fault active over a window, by kind (for the reports).
struct FaultWindow {
  const char* kind = "";
  core::Interval when;
};

struct SensorFaults {
  static constexpr int kWalkerBodyId = 9;

  std::vector<core::Interval> camera_blackouts;   // no frames captured
  std::vector<core::Interval> perception_stalls;  // results due inside are delivered at the end
  std::vector<core::Interval> skeleton_losses;    // frames captured without skeletons
  std::vector<JointOutlier> joint_outliers;
  std::vector<Walker> walkers;
  std::vector<WrenchGlitch> wrench_glitches;
  std::vector<BiasDrift> bias_drifts;
  double joint_velocity_noise_rad_per_s = 0;  // 1σ, white, every joint every cycle
  int patient_body_id = 1;                    // whose joints jump and whose skeleton a walker copies

  bool cameraDark(double t_s) const;
  // The wrist sensor's force bias the drifts have added by t_s (base frame).
  Eigen::Vector3d forceBiasAt(double t_s) const;
  // When a result due at `due_s` reaches the controller.
  double deliveredAt(double due_s) const;
  // The robot's report at t_s as the faulty sensors give it.
  void corrupt(control::RobotState& state, std::mt19937_64& rng) const;
  // The camera frame captured at t_s: no skeletons in a loss window, outliers among the patient's joints
  // whose time came since the previous capture at `previous_s`, walkers in depth (through `rays`, the
  // camera's; only needed when someone walks) and skeletons.
  void corrupt(perception::RecordingFrame& frame, double t_s, double previous_s,
               const perception::RayTable* rays) const;
  // The faults with a window of their own, in kind order: camera_blackout, perception_stall,
  // skeleton_loss, walker, bias_drift.
  std::vector<FaultWindow> windows() const;
  // Whether any fault acts on the robot's report (corrupt(RobotState&) changes something).
  bool touchRobotState() const;
};

// "START:DURATION" in seconds, both finite, START ≥ 0, DURATION > 0, as [START, START + DURATION). Throws
// UsageError naming `option` and the text.
core::Interval parseFaultWindow(const std::string& text, const std::string& option);
// "START:DURATION:X,Y,Z": the window as above and the drift's rate, N/s, base frame (finite). Throws
// UsageError naming `option` and the text.
BiasDrift parseBiasDrift(const std::string& text, const std::string& option);

}  // namespace sonopath::system
