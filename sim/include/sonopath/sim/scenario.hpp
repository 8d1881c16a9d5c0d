#pragma once
// Scripted motion of the patient and the doctor for synthetic recordings (and, later, the closed loop).

#include <functional>
#include <string>
#include <vector>

#include "sonopath/sim/people_pose.hpp"

namespace sonopath::sim {

struct Scenario {
  std::string name;
  std::string description;
  double duration_s = 0;
  double fps = 30;
  std::function<PeoplePose(double t_s)> pose;
};

// Light breathing sway every recording has: a person never sits perfectly still.
PeoplePose breathing(double t_s);

// static, head_turn, tilt, sway, occlusion, patient_leaves, restless. Throws std::invalid_argument otherwise.
Scenario scenarioByName(const std::string& name);
std::vector<std::string> scenarioNames();

}  // namespace sonopath::sim
