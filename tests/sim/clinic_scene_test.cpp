#include "sonopath/sim/clinic_scene.hpp"

#include <gtest/gtest.h>

using namespace sonopath;
using perception::JointId;

TEST(ClinicScene, SkeletonIsAnatomicallyPlausible) {
  sim::ClinicScene scene;
  const auto p = scene.patientJoints(Eigen::Isometry3d::Identity());
  EXPECT_EQ(p.id, sim::ClinicScene::kPatientBodyId);
  const double neck_to_head = (p.joint(JointId::kHead) - p.joint(JointId::kNeck)).norm();
  EXPECT_GT(neck_to_head, 0.15);
  EXPECT_LT(neck_to_head, 0.25);
  EXPECT_GT(p.joint(JointId::kEarLeft).y(), p.joint(JointId::kEarRight).y());  // left = +y in the world
  EXPECT_GT(p.joint(JointId::kNose).x(), p.joint(JointId::kHead).x());         // facing +x
  EXPECT_NEAR(p.joint(JointId::kNeck).z(), 1.30, 0.02);                        // seated
  const auto d = scene.doctorJoints(Eigen::Isometry3d::Identity());
  EXPECT_EQ(d.id, sim::ClinicScene::kDoctorBodyId);
  EXPECT_GT((d.joint(JointId::kNeck) - p.joint(JointId::kNeck)).norm(), 0.5);
}

TEST(ClinicScene, HeadTurnTwistsTheNeckAndTurnsTheHead) {
  sim::ClinicScene scene;
  sim::PeoplePose pose;
  pose.head_yaw_rad = 0.5;
  scene.setPose(pose);
  const Eigen::Vector3d head_x = scene.headPose().linear().col(0);
  EXPECT_NEAR(std::atan2(head_x.y(), head_x.x()), 0.5, 1e-9);
  const Eigen::Vector3d neck_x = scene.neckSurface().pose.linear().col(0);
  EXPECT_NEAR(std::atan2(neck_x.y(), neck_x.x()), 0.5 * sim::PatientShape{}.neck_twist_share, 1e-9);
  pose.patient_present = false;
  scene.setPose(pose);
  EXPECT_LT(scene.patientJoints(Eigen::Isometry3d::Identity()).joint(JointId::kNeck).z(), -10);
}

TEST(NeckSurface, DistanceExitPointAndNormal) {
  sim::ClinicScene scene;
  const auto s = scene.neckSurface();
  const Eigen::Vector3d axis_point = s.pose * Eigen::Vector3d(0, 0, 0.04);
  const Eigen::Vector3d dir = s.pose.linear() * Eigen::Vector3d(0, -1, 0);  // toward the right side
  const auto exit = s.exitPoint(axis_point, dir);
  ASSERT_TRUE(exit);
  EXPECT_NEAR((*exit - axis_point).norm(), s.semi_lateral_m, 1e-12);
  Eigen::Vector3d n;
  EXPECT_NEAR(s.distance(*exit, &n), 0.0, 1e-9);
  EXPECT_GT(n.dot(-dir), 1 - 1e-9);  // inward
  EXPECT_NEAR(s.distance(*exit + 0.01 * dir), 0.01, 1e-9);
  // Along the front (semi_ap) axis.
  const auto front = s.exitPoint(axis_point, s.pose.linear() * Eigen::Vector3d(1, 0, 0));
  EXPECT_NEAR((*front - axis_point).norm(), s.semi_ap_m, 1e-12);
  // From outside: the side where the exit point is, an end cap from above, and a miss.
  const Eigen::Vector3d side = axis_point - 0.2 * dir;
  EXPECT_NEAR(s.castRay(axis_point + 0.2 * dir, -2 * dir), (0.2 - s.semi_lateral_m) / 2, 1e-12);
  EXPECT_NEAR(s.castRay(side, dir), 0.2 - s.semi_lateral_m, 1e-12);
  const Eigen::Vector3d up = s.pose.linear() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d above = s.pose * Eigen::Vector3d(0.01, 0, s.z_max_m + 0.1);
  EXPECT_NEAR(s.castRay(above, -up), 0.1, 1e-12);
  EXPECT_EQ(s.castRay(above, up), -1);
}

TEST(ClinicScene, RaysHitTheNeckWhereTheTruthSaysItIs) {
  sim::ClinicScene scene;
  const auto s = scene.neckSurface();
  const Eigen::Vector3d target =
      *s.exitPoint(s.pose * Eigen::Vector3d(0, 0, 0.05), s.pose.linear() * Eigen::Vector3d(0.6, -0.8, 0));
  const Eigen::Vector3d eye = target + Eigen::Vector3d(0.6, -0.5, 0.1);
  int geom = -1;
  const double t = scene.castRay(eye, target - eye, &geom);
  EXPECT_TRUE(scene.isNeckGeom(geom));
  EXPECT_NEAR(t, 1.0, 0.5e-3 / (target - eye).norm() + 1e-3);  // the mesh is within 0.1 mm of the cylinder
}
