#pragma once
// Faults of the closed loop's sensors and of perception (the fault campaign, `sonopath campaign`): the camera
// goes dark, perception stalls, a skeleton joint jumps, a second person walks through the view between the
// camera and the patient, the wrist F/T sensor spikes, drops samples (NaN) or drifts, and the joint
// velocities are noisy. The people's own behaviour is the ClosedLoopScenario's.

#include <Eigen/Core>
#include <random>
#include <vector>

#include "sonopath/control/robot_state.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"

namespace sonopath::perception {
class RayTable;
}

namespace sonopath::sim {

struct JointOutlier {
  double at_s = 0;                                     // the first capture at or after this time
  int joint = 0;                                       // perception::JointId index, in the patient's skeleton
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // camera frame
};
// Walks across the view at this distance from the camera, occluding what is behind (a standing torso, 0.40 m
// wide, 0.24 m deep), with a skeleton of its own (body id kWalkerBodyId).
struct Walker {
  Interval when;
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
  Interval when;
  Eigen::Vector3d rate_N_per_s = Eigen::Vector3d::Zero();  // base frame
};

struct SensorFaults {
  static constexpr int kWalkerBodyId = 9;

  std::vector<Interval> camera_blackouts;   // no frames captured
  std::vector<Interval> perception_stalls;  // results due inside are delivered at the end
  std::vector<JointOutlier> joint_outliers;
  std::vector<Walker> walkers;
  std::vector<WrenchGlitch> wrench_glitches;
  std::vector<BiasDrift> bias_drifts;
  double joint_velocity_noise_rad_per_s = 0;  // 1σ, white, every joint every cycle

  bool cameraDark(double t_s) const;
  // When a result due at `due_s` reaches the controller.
  double deliveredAt(double due_s) const;
  // The robot's report at t_s as the faulty sensors give it.
  void corrupt(control::RobotState& state, std::mt19937_64& rng) const;
  // The camera frame captured at t_s: outliers among the patient's joints (body id patient_body_id) whose
  // time came since the previous capture at `previous_s`, walkers in depth and skeletons.
  void corrupt(perception::RecordingFrame& frame, double t_s, double previous_s, int patient_body_id,
               const perception::RayTable& rays) const;
};

}  // namespace sonopath::sim
