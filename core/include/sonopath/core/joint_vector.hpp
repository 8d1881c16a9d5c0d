#pragma once
// Joint-space vectors of the 7-DOF arm (Franka Panda), fixed-size for the 1 kHz path.

#include <Eigen/Core>

namespace sonopath::core {

inline constexpr int kJoints = 7;
using JointVector = Eigen::Matrix<double, kJoints, 1>;

}  // namespace sonopath::core
