#include "sonopath/perception/scan_frame_estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace sonopath::perception;

namespace {

// Upright patient facing +x, left = +y, up = +z; head yawed by `yaw` (+ toward the left).
Body patient(double yaw = 0.0) {
  Body b;
  b.id = 1;
  b.joints_m.fill(Eigen::Vector3d(0, 0, -0.3));
  const Eigen::AngleAxisd turn(yaw, Eigen::Vector3d::UnitZ());
  b.joint(JointId::kNeck) = {0, 0, 0};
  b.joint(JointId::kHead) = {0, 0, 0.17};
  b.joint(JointId::kNose) = turn * Eigen::Vector3d(0.1, 0, 0.2);
  b.joint(JointId::kEyeLeft) = turn * Eigen::Vector3d(0.08, 0.03, 0.22);
  b.joint(JointId::kEyeRight) = turn * Eigen::Vector3d(0.08, -0.03, 0.22);
  b.joint(JointId::kEarLeft) = turn * Eigen::Vector3d(0, 0.075, 0.2);
  b.joint(JointId::kEarRight) = turn * Eigen::Vector3d(0, -0.075, 0.2);
  b.joint(JointId::kClavicleLeft) = {0.02, 0.045, -0.05};
  b.joint(JointId::kClavicleRight) = {0.02, -0.045, -0.05};
  return b;
}

void expectVec(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  EXPECT_LT((a - b).norm(), 1e-9) << a.transpose();
}

}  // namespace

TEST(ScanFrame, AxesFromJointPositions) {
  const auto f = scanFrameFromJoints(patient(), ArterySide::kRight, M_PI / 3);
  ASSERT_TRUE(f);
  expectVec(f->origin_m, {0, 0, 0});
  expectVec(f->rotation.col(0), {0, 0, 1});                    // toward HEAD
  expectVec(f->rotation.col(1), {0.5, -std::sqrt(3) / 2, 0});  // 60° from the face to the patient's right
  expectVec(f->rotation.col(2), {std::sqrt(3) / 2, 0.5, 0});   // z = x × y
  EXPECT_NEAR(f->head_angle_rad, 0.0, 1e-9);
  EXPECT_TRUE(f->rotation.isUnitary(1e-12));
  EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
}

TEST(ScanFrame, LeftSideMirrors) {
  const auto f = scanFrameFromJoints(patient(), ArterySide::kLeft, M_PI / 3);
  ASSERT_TRUE(f);
  expectVec(f->rotation.col(1), {0.5, std::sqrt(3) / 2, 0});
  EXPECT_NEAR(f->rotation.determinant(), 1.0, 1e-12);
}

TEST(ScanFrame, TurnsWithTheHead) {
  const double yaw = 30.0 * M_PI / 180.0;
  const auto f = scanFrameFromJoints(patient(yaw), ArterySide::kRight, M_PI / 3);
  ASSERT_TRUE(f);
  EXPECT_NEAR(f->head_angle_rad, yaw, 1e-9);  // α_head
  // y = R_x(α_head − α_artery) applied to the torso's forward direction.
  const Eigen::Vector3d expected =
      Eigen::AngleAxisd(yaw - M_PI / 3, Eigen::Vector3d::UnitZ()) * Eigen::Vector3d::UnitX();
  expectVec(f->rotation.col(1), expected);
}

TEST(ScanFrame, DegenerateSkeleton) {
  auto b = patient();
  b.joint(JointId::kHead) = b.joint(JointId::kNeck);
  EXPECT_FALSE(scanFrameFromJoints(b, ArterySide::kRight, M_PI / 3));
}

TEST(ScanFrameEstimator, SettlesAfterTheConfiguredFrames) {
  PerceptionConfig c;
  ScanFrameEstimator est(c, ArterySide::kRight);
  for (int i = 0; i < c.filter_settle_frames; ++i) {
    EXPECT_FALSE(est.settled());
    ASSERT_TRUE(est.update(patient(), 1'000'000 + 33'333 * i));
  }
  EXPECT_TRUE(est.settled());
  est.reset();
  EXPECT_FALSE(est.settled());
}

// The origin (NECK) and the x-axis (to HEAD) jitter far less with the upper torso and the head fitted as
// rigid segments than with each joint filtered alone (rigid_segment.hpp).
TEST(ScanFrameEstimator, RigidSegmentsSteadyTheFrame) {
  const auto jitter = [](bool segments) {
    PerceptionConfig c;
    if (!segments) c.segment_shape_time_constant_s = 0.0;
    ScanFrameEstimator est(c, ArterySide::kRight);
    Body still = patient();
    still.joint(JointId::kSpineChest) = {0.0, 0.0, -0.3};
    still.joint(JointId::kShoulderLeft) = {-0.01, 0.18, -0.08};
    still.joint(JointId::kShoulderRight) = {-0.01, -0.18, -0.08};
    const auto truth = scanFrameFromJoints(still, ArterySide::kRight, c.artery_angle_rad);
    std::mt19937 rng(21);
    std::normal_distribution<double> g(0.0, 0.007);
    double origin = 0.0, axis = 0.0;
    int n = 0;
    for (int k = 0; k < 900; ++k) {
      Body b = still;
      for (auto& p : b.joints_m) p += Eigen::Vector3d(g(rng), g(rng), g(rng));
      const auto f = est.update(b, 1'000'000 + 33'333 * k);
      if (k < 300) continue;  // shapes learned, filters settled
      origin += (f->origin_m - truth->origin_m).squaredNorm();
      axis += std::pow(std::acos(std::min(1.0, f->rotation.col(0).dot(truth->rotation.col(0)))), 2);
      ++n;
    }
    return std::make_pair(std::sqrt(origin / n), std::sqrt(axis / n));
  };
  const auto [origin_alone, axis_alone] = jitter(false);
  const auto [origin_fitted, axis_fitted] = jitter(true);
  // measured 1.9 vs 4.2 mm and 0.013 vs 0.029 rad
  EXPECT_LT(origin_fitted, 0.6 * origin_alone) << origin_fitted << " vs " << origin_alone << " m";
  EXPECT_LT(axis_fitted, 0.6 * axis_alone) << axis_fitted << " vs " << axis_alone << " rad";
}
