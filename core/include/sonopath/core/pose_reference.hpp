#pragma once
// A reference pose in motion: x_d with its twist ẋ_d and acceleration ẍ_d ([linear; angular], in the pose's
// parent frame), what navigation hands the impedance controller each cycle.

#include "sonopath/core/pose.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::core {

struct PoseReference : Pose {
  Vector6d velocity = Vector6d::Zero();
  Vector6d acceleration = Vector6d::Zero();
};

}  // namespace sonopath::core
