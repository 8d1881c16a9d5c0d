#pragma once

#include <Eigen/Core>

namespace sonopath::perception {

// A volume of the scene known not to be the patient without looking: the robot's probe, from its joints.
struct ExclusionSphere {
  Eigen::Vector3d centre_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};

}  // namespace sonopath::perception
