#pragma once
// Scripted motion of the patient and the doctor for synthetic recordings (`sonopath synth`). The closed loop
// has its own kind, with events the arm reacts to: ClosedLoopScenario (closed_loop_scenario.hpp).

#include <functional>
#include <string>
#include <vector>

#include "sonopath/sim/people_pose.hpp"

namespace sonopath::sim {

struct RecordingScenario {
  std::string name;
  std::string description;
  double duration_s = 0;
  double fps = 30;
  std::function<PeoplePose(double t_s)> pose;
};

// Light breathing sway every recording has: a person never sits perfectly still.
PeoplePose breathing(double t_s);

// static, head_turn, look_away, tilt, sway, occlusion, patient_leaves, restless. Throws UsageError
// otherwise.
RecordingScenario recordingScenarioByName(const std::string& name);
std::vector<std::string> recordingScenarioNames();

}  // namespace sonopath::sim
