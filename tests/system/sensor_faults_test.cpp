#include "sonopath/system/sensor_faults.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "sonopath/core/error.hpp"
#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/system/frame_preparer.hpp"

using namespace sonopath;
using system::SensorFaults;

TEST(SensorFaults, NoFaultChangesNothing) {
  const SensorFaults none;
  control::RobotState s;
  s.time_s = 3.0;
  s.dq.setConstant(0.1);
  s.wrench_ext_base[2] = 5.0;
  const control::RobotState before = s;
  std::mt19937_64 rng(1);
  none.corrupt(s, rng);
  EXPECT_EQ(s.dq, before.dq);
  EXPECT_EQ(s.wrench_ext_base, before.wrench_ext_base);
  EXPECT_FALSE(none.cameraDark(3.0));
  EXPECT_DOUBLE_EQ(none.deliveredAt(3.0), 3.0);
}

TEST(SensorFaults, WrenchGlitchesLastTheirCyclesAndTheBiasGrowsThenStays) {
  SensorFaults f;
  f.wrench_glitches.push_back({1.000, 2, false, Eigen::Vector3d(50, 0, 0)});
  f.wrench_glitches.push_back({2.000, 1, true, Eigen::Vector3d::Zero()});
  f.bias_drifts.push_back({{10.0, 20.0}, Eigen::Vector3d(0, 0, 0.2)});
  std::mt19937_64 rng(1);
  const auto at = [&](double t) {
    control::RobotState s;
    s.time_s = t;
    f.corrupt(s, rng);
    return s.wrench_ext_base;
  };
  EXPECT_DOUBLE_EQ(at(0.999)[0], 0.0);
  EXPECT_DOUBLE_EQ(at(1.000)[0], 50.0);
  EXPECT_DOUBLE_EQ(at(1.001)[0], 50.0);
  EXPECT_DOUBLE_EQ(at(1.002)[0], 0.0);
  EXPECT_FALSE(at(2.000).allFinite());
  EXPECT_TRUE(at(2.001).allFinite());
  EXPECT_DOUBLE_EQ(at(5.0)[2], 0.0);
  EXPECT_NEAR(at(15.0)[2], 1.0, 1e-12);
  EXPECT_NEAR(at(40.0)[2], 2.0, 1e-12);
}

TEST(SensorFaults, StallsHoldResultsUntilTheirEnd) {
  SensorFaults f;
  f.perception_stalls.push_back({5.0, 6.0});
  f.camera_blackouts.push_back({8.0, 9.5});
  EXPECT_DOUBLE_EQ(f.deliveredAt(4.9), 4.9);
  EXPECT_DOUBLE_EQ(f.deliveredAt(5.0), 6.0);
  EXPECT_DOUBLE_EQ(f.deliveredAt(5.9), 6.0);
  EXPECT_DOUBLE_EQ(f.deliveredAt(6.0), 6.0);
  EXPECT_TRUE(f.cameraDark(8.0));
  EXPECT_FALSE(f.cameraDark(9.5));
}

TEST(SensorFaults, JointVelocityNoiseHasItsSigma) {
  SensorFaults f;
  f.joint_velocity_noise_rad_per_s = 0.01;
  std::mt19937_64 rng(7);
  double sum2 = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    control::RobotState s;
    f.corrupt(s, rng);
    sum2 += s.dq.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sum2 / (7.0 * n)), 0.01, 0.0003);
}

// An outlier moves its joint in the one frame captured after its time; a walker adds a second skeleton and
// hides what lies behind its torso, never what lies in front.
TEST(SensorFaults, OutliersAndWalkersReachTheFrame) {
  perception::RawBrownConrady raw;
  raw.cx = 0.5, raw.cy = 0.5, raw.fx = 0.5, raw.fy = 0.5;
  const auto intrinsics = perception::CameraIntrinsics::fromRaw(raw, perception::DepthMode::kNfov2x2Binned);
  const perception::RayTable rays(intrinsics);
  SensorFaults f;
  f.joint_outliers.push_back({1.02, 3, Eigen::Vector3d(0.1, 0, 0)});
  f.walkers.push_back({{2.0, 4.0}, 0.5});
  const auto frame = [&] {
    perception::RecordingFrame fr;
    perception::Body patient;
    patient.id = 1;
    for (auto& p : patient.joints_m) p = Eigen::Vector3d(0, 0, 0.9);
    fr.bodies.push_back(patient);
    fr.depth_mm = cv::Mat(rays.height(), rays.width(), CV_16U, cv::Scalar(900));
    fr.depth_mm.at<std::uint16_t>(rays.height() / 2, rays.width() / 2) = 300;  // something nearer
    return fr;
  };
  auto a = frame();
  f.corrupt(a, 1.0, 0.967, &rays);
  EXPECT_DOUBLE_EQ(a.bodies[0].joints_m[3].x(), 0.0);
  auto b = frame();
  f.corrupt(b, 1.033, 1.0, &rays);
  EXPECT_DOUBLE_EQ(b.bodies[0].joints_m[3].x(), 0.1);
  EXPECT_DOUBLE_EQ(b.bodies[0].joints_m[2].x(), 0.0);
  ASSERT_EQ(b.bodies.size(), 1u);

  auto c = frame();
  f.corrupt(c, 3.0, 2.967, &rays);  // half way: the walker in the middle of the view
  ASSERT_EQ(c.bodies.size(), 2u);
  EXPECT_EQ(c.bodies[1].id, SensorFaults::kWalkerBodyId);
  EXPECT_NEAR(c.bodies[1].joints_m[0].z(), 0.62, 1e-9);
  const int v = rays.height() / 2;
  EXPECT_EQ(c.depth_mm.at<std::uint16_t>(v, rays.width() / 2), 300);      // in front of the walker: kept
  EXPECT_EQ(c.depth_mm.at<std::uint16_t>(v, rays.width() / 2 + 1), 380);  // the torso's front
  EXPECT_EQ(c.depth_mm.at<std::uint16_t>(v, 2), 900);                     // beside it
}

TEST(SensorFaults, ASkeletonLossEmptiesTheFramesInsideItsWindow) {
  SensorFaults f;
  f.skeleton_losses.push_back({2.0, 3.0});
  const auto at = [&](double t) {
    perception::RecordingFrame fr;
    fr.bodies.emplace_back();
    f.corrupt(fr, t, t - 0.033, nullptr);
    return fr.bodies.size();
  };
  EXPECT_EQ(at(1.99), 1u);
  EXPECT_EQ(at(2.0), 0u);
  EXPECT_EQ(at(2.99), 0u);
  EXPECT_EQ(at(3.0), 1u);
}

TEST(SensorFaults, ListsItsWindowsByKind) {
  SensorFaults f;
  f.perception_stalls.push_back({5.0, 6.0});
  f.camera_blackouts.push_back({8.0, 9.5});
  f.skeleton_losses.push_back({1.0, 2.0});
  f.wrench_glitches.push_back({1.0, 2, false, Eigen::Vector3d(50, 0, 0)});
  const auto w = f.windows();
  ASSERT_EQ(w.size(), 3u);
  EXPECT_STREQ(w[0].kind, "camera_blackout");
  EXPECT_DOUBLE_EQ(w[0].when.start_s, 8.0);
  EXPECT_STREQ(w[1].kind, "perception_stall");
  EXPECT_STREQ(w[2].kind, "skeleton_loss");
  EXPECT_TRUE(f.touchRobotState());
  EXPECT_FALSE(SensorFaults{}.touchRobotState());
}

TEST(SensorFaults, ParsesAWindowAsStartAndDuration) {
  const auto w = system::parseFaultWindow("12.5:2", "--camera-blackout");
  EXPECT_DOUBLE_EQ(w.start_s, 12.5);
  EXPECT_DOUBLE_EQ(w.end_s, 14.5);
  EXPECT_TRUE(w.contains(12.5));
  EXPECT_FALSE(w.contains(14.5));  // [start, end)
}

TEST(SensorFaults, RejectsWhatIsNotAWindowNamingTheOption) {
  for (const char* bad :
       {"", "5", "5:", ":2", "a:1", "1:b", "-1:2", "1:0", "1:-2", "nan:1", "1:inf", "1:2:3", "1 :2"}) {
    try {
      (void)system::parseFaultWindow(bad, "--skeleton-loss");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--skeleton-loss"), std::string::npos) << e.what();
    }
  }
}

// The preparer remembers the previous capture: an outlier lands in exactly one frame.
TEST(FramePreparer, AppliesEachOutlierOnceAndPlacesTheProbe) {
  perception::RawBrownConrady raw;
  raw.cx = 0.5, raw.cy = 0.5, raw.fx = 0.5, raw.fy = 0.5;
  const auto intrinsics = perception::CameraIntrinsics::fromRaw(raw, perception::DepthMode::kNfov2x2Binned);
  SensorFaults f;
  f.joint_outliers.push_back({1.02, 3, Eigen::Vector3d(0.1, 0, 0)});
  system::FramePreparer prep(f, intrinsics, control::ToolParams{}, 0.005);
  double moved = 0;
  for (double t : {1.0, 1.033, 1.066, 1.1}) {
    perception::RecordingFrame fr;
    fr.bodies.emplace_back();
    fr.bodies[0].id = f.patient_body_id;
    prep.corrupt(fr, t);
    moved += fr.bodies[0].joints_m[3].x();
  }
  EXPECT_DOUBLE_EQ(moved, 0.1);
  perception::RecordingFrame fr;
  prep.placeArm(fr, Eigen::Isometry3d(Eigen::Translation3d(0, 0, 0.5)));
  ASSERT_FALSE(fr.robot.empty());
  EXPECT_TRUE(prep.cameraLive(0.0));
}
