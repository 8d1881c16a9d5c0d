#include "sonopath/control/inverse_kinematics.hpp"

#include <gtest/gtest.h>

#include <random>

#include "sonopath/core/so3.hpp"
#include "test_paths.hpp"

using namespace sonopath;

// Poses reached by random joint angles are found again from a seed 0.3 rad away, within the limits.
TEST(InverseKinematics, FindsReachablePosesFromANearbySeed) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  const auto& l = model.limits();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.2, 0.8), d(-0.3, 0.3);
  for (int k = 0; k < 20; ++k) {
    core::JointVector q, seed;
    for (int i = 0; i < core::kJoints; ++i) {
      q[i] = l.q_min[i] + u(rng) * (l.q_max[i] - l.q_min[i]);
      seed[i] = q[i] + d(rng);
    }
    const Eigen::Isometry3d target = model.tcpPose(q);
    const auto r = control::solveInverseKinematics(model, target, seed);
    ASSERT_TRUE(r.converged) << "case " << k << ": " << r.position_error_m << " m, "
                             << r.orientation_error_rad;
    const Eigen::Isometry3d reached = model.tcpPose(r.q);
    EXPECT_LT((reached.translation() - target.translation()).norm(), 1e-4);
    EXPECT_LT(
        core::orientationError(Eigen::Quaterniond(reached.linear()), Eigen::Quaterniond(target.linear()))
            .norm(),
        1e-3);
    EXPECT_TRUE((r.q.array() >= l.q_min.array()).all() && (r.q.array() <= l.q_max.array()).all());
  }
}

// Out of reach: reported, not pretended.
TEST(InverseKinematics, SaysWhenAPoseIsOutOfReach) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.5);
  const core::JointVector seed = (core::JointVector() << 0, 0, 0, -1.5, 0, 1.5, 0.7).finished();
  const auto r = control::solveInverseKinematics(model, far, seed);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 0.5);
}
