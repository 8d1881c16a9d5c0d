#pragma once
// What the impedance controller tracks in one cycle (eq_unified): the desired pose x_d with its twist ẋ_d and
// acceleration ẍ_d ([linear; angular], base frame, ω as navigation's), the null-space target q_dn, and the
// stiffness scale (1 − a_h)(1 − a_f) of eq_update1 and eq_update2. ControlCycle fills it from navigation's
// output; the controller itself knows nothing of navigation.

#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/pose_reference.hpp"

namespace sonopath::control {

struct ImpedanceReference {
  core::PoseReference desired;  // x_d, ẋ_d, ẍ_d
  core::JointVector q_dn = core::JointVector::Zero();
  double stiffness_scale = 1.0;  // clamped to [0, 1] by the controller
};

}  // namespace sonopath::control
