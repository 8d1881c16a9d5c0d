#pragma once
// Joint angles that put the TCP at a pose: damped least squares from a seed, with a null-space pull toward
// the seed (the Panda is redundant) and the joint limits respected. Set-up code (start poses of the simulator
// and of tests), not for the 1 kHz cycle.

#include <optional>

#include "sonopath/control/robot_model.hpp"

namespace sonopath::control {

struct IkResult {
  core::JointVector q = core::JointVector::Zero();
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  bool converged = false;  // within 0.1 mm and 1 mrad, inside the limits
};

[[nodiscard]] IkResult solveInverseKinematics(const RobotModel& model, const Eigen::Isometry3d& base_from_tcp,
                                              const core::JointVector& seed, int max_iterations = 500);

// Without a seed: tries a grid of 48 seeds and returns, of the solutions that converge, the one farthest from
// a singularity (√det JJᵀ) and at least 0.5 rad from every joint limit where it can be; else the last try.
[[nodiscard]] IkResult solveInverseKinematicsFromSeeds(const RobotModel& model,
                                                       const Eigen::Isometry3d& base_from_tcp);

}  // namespace sonopath::control
