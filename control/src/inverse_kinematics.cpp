#include "sonopath/control/inverse_kinematics.hpp"

#include <algorithm>
#include <cmath>

#include "sonopath/control/pseudo_inverse.hpp"
#include "sonopath/core/so3.hpp"

namespace sonopath::control {

IkResult solveInverseKinematics(const RobotModel& model, const Eigen::Isometry3d& target,
                                const core::JointVector& seed, int max_iterations) {
  RobotModelData data(model);
  RobotTerms t;
  const auto& l = model.limits();
  // Stay clear of the limits by the controller's default safety margin.
  const core::JointVector lo = l.q_min.array() + 0.05, hi = l.q_max.array() - 0.05;
  IkResult r;
  r.q = seed.cwiseMax(lo).cwiseMin(hi);
  const Eigen::Quaterniond goal(target.linear());
  for (int it = 0; it < max_iterations; ++it) {
    if (!data.compute(r.q, core::JointVector::Zero(), t)) return r;  // KDL failed: not converged
    core::Vector6d e;
    e.head<3>() = target.translation() - t.tcp_position_m;
    e.tail<3>() = core::orientationError(goal, t.tcp_orientation);
    r.position_error_m = e.head<3>().norm();
    r.orientation_error_rad = e.tail<3>().norm();
    if (r.position_error_m < 1e-4 && r.orientation_error_rad < 1e-3) {
      r.converged = true;
      return r;
    }
    const PseudoInverse p = dampedPseudoInverse(t.jacobian, 0.05, 0.05);
    const JointMatrix n = JointMatrix::Identity() - p.matrix * t.jacobian;
    // Damped, N is no exact null-space projector: the pull toward the seed would then fight the task.
    const double pull = p.damped ? 0.0 : 0.1;
    const core::JointVector step = p.matrix * e.cwiseMin(0.05).cwiseMax(-0.05) + pull * n * (seed - r.q);
    r.q = (r.q + step).cwiseMax(lo).cwiseMin(hi);
  }
  return r;
}

IkResult solveInverseKinematicsFromSeeds(const RobotModel& model, const Eigen::Isometry3d& target) {
  IkResult best;
  double best_score = -1.0;
  RobotModelData data(model);
  RobotTerms t;
  const auto& l = model.limits();
  for (double q2 : {-0.4, 0.3})
    for (double q4 : {-2.4, -1.8})
      for (double q5 : {-1.5, 0.0, 1.5})
        for (double q7 : {-2.0, -0.8, 0.8, 2.0}) {
          const core::JointVector seed = (core::JointVector() << 0.0, q2, 0.0, q4, q5, 1.8, q7).finished();
          const IkResult r = solveInverseKinematics(model, target, seed);
          if (!r.converged) {
            if (best_score < 0.0) best = r;
            continue;
          }
          if (!data.compute(r.q, core::JointVector::Zero(), t)) continue;
          const double manipulability = std::sqrt((t.jacobian * t.jacobian.transpose()).determinant());
          const double margin = std::min((r.q - l.q_min).minCoeff(), (l.q_max - r.q).minCoeff());
          const double score = manipulability * std::min(1.0, margin / 0.5);
          if (score > best_score) best_score = score, best = r;
        }
  return best;
}

}  // namespace sonopath::control
