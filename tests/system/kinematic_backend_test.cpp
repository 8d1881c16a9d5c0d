#include "sonopath/system/kinematic_backend.hpp"

#include <gtest/gtest.h>

#include <memory>

#include "sonopath/core/so3.hpp"
#include "test_paths.hpp"

using namespace sonopath;

// The stand-in arm for recordings follows the reference: a pose 1 cm and 2° away is reached within a few
// 1 ms steps (the IK step is exact to first order), and q̇ is what moved it.
TEST(KinematicBackend, FollowsTheReference) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  auto buffer = std::make_unique<system::TrajectoryBuffer>();
  auto cycle = std::make_unique<system::ControlCycle>(model, control::ControllerParams{},
                                                      navigation::NavigationParams{}, *buffer);
  const core::JointVector q0 = (core::JointVector() << 0.1, -0.5, 0.0, -2.2, 0.0, 1.7, 0.7).finished();
  system::KinematicBackend arm(model, q0, *cycle);
  const Eigen::Isometry3d start = model.tcpPose(q0);
  core::PoseReference d;
  d.position_m = start.translation() + Eigen::Vector3d(0.006, -0.005, 0.006);
  d.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * M_PI / 180.0, Eigen::Vector3d::UnitY())) *
                  Eigen::Quaterniond(start.linear());
  arm.follow(d);
  const core::JointVector q1 = arm.state().q;
  EXPECT_TRUE(((q1 - q0) / 1e-3 - arm.state().dq).norm() < 1e-9);
  for (int i = 0; i < 3; ++i) arm.follow(d);
  const Eigen::Isometry3d reached = model.tcpPose(arm.state().q);
  EXPECT_LT((reached.translation() - d.position_m).norm(), 1e-6);
  EXPECT_LT(core::orientationError(d.orientation, Eigen::Quaterniond(reached.linear())).norm(), 1e-6);
}
