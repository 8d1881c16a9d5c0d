#include "sonopath/control/inverse_kinematics.hpp"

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
    data.compute(r.q, core::JointVector::Zero(), t);
    Vector6d e;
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

}  // namespace sonopath::control
