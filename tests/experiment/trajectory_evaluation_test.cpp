#include "sonopath/experiment/trajectory_evaluation.hpp"

#include <gtest/gtest.h>

#include "sonopath/core/error.hpp"

using namespace sonopath;

namespace {
sim::GroundTruth truthOf(int frames) {
  sim::ClinicScene scene;
  sim::GroundTruth gt;
  for (int i = 0; i < frames; ++i) {
    auto f = sim::truthFromScene(scene, Eigen::Isometry3d::Identity(), gt.settings);
    f.trajectory.index = i;
    f.trajectory.timestamp_usec = 33'333 * i;
    gt.frames.push_back(f);
  }
  return gt;
}
std::vector<core::ScanTrajectory> estimatesOf(const sim::GroundTruth& gt) {
  std::vector<core::ScanTrajectory> e;
  for (const auto& f : gt.frames) e.push_back(f.trajectory);
  return e;
}
}  // namespace

TEST(TrajectoryEvaluation, TruthAgainstItselfIsPerfect) {
  const auto gt = truthOf(3);
  const auto r = experiment::evaluateTrajectories(estimatesOf(gt), gt);
  EXPECT_EQ(r.valid_visible_frames, 3);
  EXPECT_EQ(r.false_valid_frames, 0);
  EXPECT_LT(r.skin_rms_mm, 1e-6);
  EXPECT_LT(r.normal_error_deg.max, 1e-4);
  EXPECT_LT(r.origin_error_mm.max, 1e-9);
  EXPECT_LT(r.pose_error_mm.max, 1e-9);
  EXPECT_LT(r.azimuth_error_deg.max, 1e-6);
}

TEST(TrajectoryEvaluation, MeasuresKnownErrors) {
  const auto gt = truthOf(2);
  auto est = estimatesOf(gt);
  for (auto& p : est[0].skin_points_m) p += 0.002 * est[0].frame.rotation.col(1);  // 2 mm outward
  est[0].frame.origin_m += Eigen::Vector3d(0.01, 0, 0);
  est[1].valid = false;
  const auto r = experiment::evaluateTrajectories(est, gt);
  EXPECT_EQ(r.valid_visible_frames, 1);
  EXPECT_NEAR(r.skin_max_mm, 2.0, 0.3);  // along y, not exactly along the normal
  EXPECT_NEAR(r.origin_error_mm.max, 10.0, 1e-9);
}

TEST(TrajectoryEvaluation, CountsValidFramesWhereTheTruthIsHidden) {
  auto gt = truthOf(2);
  gt.frames[1].trajectory_visible = false;
  const auto r = experiment::evaluateTrajectories(estimatesOf(gt), gt);
  EXPECT_EQ(r.false_valid_frames, 1);
  EXPECT_EQ(r.hidden_valid_frames, 1);
  gt.frames.pop_back();
  EXPECT_THROW(experiment::evaluateTrajectories(estimatesOf(truthOf(2)), gt), InputError);
}

// Valid but off the truth is false-valid too: the skin line turned 6° about the true axis, or the origin
// 11 mm away; 4° and 9 mm are not.
TEST(TrajectoryEvaluation, CountsValidFramesOffTheTruth) {
  const auto gt = truthOf(4);
  auto est = estimatesOf(gt);
  const auto turn = [&](core::ScanTrajectory& t, double deg) {
    const auto& f = t.frame;
    const Eigen::AngleAxisd r(deg * M_PI / 180, f.rotation.col(0));
    for (auto& p : t.skin_points_m) p = f.origin_m + r * (p - f.origin_m);
  };
  turn(est[0], 6.0);
  turn(est[1], 4.0);
  est[2].frame.origin_m += Eigen::Vector3d(0.011, 0, 0);
  est[3].frame.origin_m += Eigen::Vector3d(0, 0.009, 0);
  const auto r = experiment::evaluateTrajectories(est, gt);
  EXPECT_EQ(r.false_valid_frames, 2);
  EXPECT_EQ(r.hidden_valid_frames, 0);
  EXPECT_NEAR(r.azimuth_error_deg.max, 6.0, 1e-6);
}
