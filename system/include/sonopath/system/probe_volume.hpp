#pragma once
// The probe's volume: its rounded tip and its housing, the shape the simulator gives the probe (sim/arm_mjcf)
// and the self-filter that keeps the robot's own probe out of the neck cloud (the robot knows where its probe
// is without looking).

#include <Eigen/Geometry>
#include <vector>

#include "sonopath/control/robot_description.hpp"
#include "sonopath/perception/exclusion_capsule.hpp"

namespace sonopath::system {

inline constexpr double kProbeTipRadius_m = 0.012, kProbeHousingRadius_m = 0.02;
inline constexpr double kProbeHousingStart = 0.15;  // where the housing starts, as a fraction of flange → TCP

// The tip ball and the housing capsule, `margin_m` larger, in the TCP frame.
std::vector<perception::ExclusionCapsule> probeVolume(const control::ToolParams& tool, double margin_m);

// `volume` (TCP frame) placed at the TCP, in the camera frame.
std::vector<perception::ExclusionCapsule> placeVolume(const std::vector<perception::ExclusionCapsule>& volume,
                                                      const Eigen::Isometry3d& camera_from_tcp);

}  // namespace sonopath::system
