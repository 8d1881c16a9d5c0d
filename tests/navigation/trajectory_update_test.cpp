#include "sonopath/navigation/trajectory_update.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>

#include "sonopath/core/probe_pose.hpp"
#include "sonopath/core/so3.hpp"

using namespace sonopath;

TEST(TrajectoryUpdate, MapsThePerceptionResultIntoTheBaseFrame) {
  core::ScanTrajectory t;
  t.valid = t.frame_valid = true;
  t.frame.origin_m = {0.01, -0.05, 0.8};
  t.frame.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < 5; ++i)
    t.poses.push_back(core::probePoseAt(t.frame.toParent({0.02 * i, 0.055, 0}),
                                        t.frame.rotation.col(1) * -1.0, t.frame.rotation.col(0), 0.03));
  t.hands_m = {{0.2, 0.1, 0.7}};
  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.linear() =
      Eigen::AngleAxisd(-1.2, Eigen::Vector3d(1, 0, 1).normalized()).toRotationMatrix();
  base_from_camera.translation() = Eigen::Vector3d(0.9, 0.4, 0.6);

  auto u = std::make_unique<navigation::TrajectoryUpdate>();
  navigation::fillTrajectoryUpdate(t, base_from_camera, 12.5, *u);
  EXPECT_EQ(u->capture_time_s, 12.5);
  EXPECT_TRUE(u->frame_valid && u->path_valid);
  ASSERT_EQ(u->path_points, 5);
  ASSERT_EQ(u->hands, 1);
  EXPECT_LT((u->hands_m[0] - base_from_camera * t.hands_m[0]).norm(), 1e-12);
  for (int i = 0; i < 5; ++i) {
    // Scan-frame pose composed with the base-frame scan frame = the camera pose mapped to base.
    const Eigen::Vector3d p = u->frame_origin_m + u->frame_orientation * u->path_position_m[i];
    const Eigen::Quaterniond q = u->frame_orientation * u->path_orientation[i];
    EXPECT_LT((p - base_from_camera * t.poses[i].position_m).norm(), 1e-12);
    const Eigen::Quaterniond want(base_from_camera.linear() * t.poses[i].orientation.toRotationMatrix());
    EXPECT_LT(core::orientationError(q, want).norm(), 1e-12);
  }
  EXPECT_NEAR(u->path_position_m[0].y(), 0.025, 1e-12);  // 3 cm under a 55 mm radius, on the y side

  t.valid = false;  // e.g. "neck occluded": the frame still moves the last trajectory
  navigation::fillTrajectoryUpdate(t, base_from_camera, 12.6, *u);
  EXPECT_TRUE(u->frame_valid);
  EXPECT_FALSE(u->path_valid);
  EXPECT_EQ(u->path_points, 0);

  t.poses.resize(navigation::TrajectoryUpdate::kMaxPoints + 1);
  t.valid = true;
  EXPECT_THROW(navigation::fillTrajectoryUpdate(t, base_from_camera, 12.7, *u), std::invalid_argument);
}
