#include "sonopath/perception/camera_intrinsics.hpp"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "test_paths.hpp"

using namespace sonopath::perception;

namespace {
DeviceCalibration realCalibration() {
  return readCalibrationJson(sonopath::test::kCalibrationFile);
}
}  // namespace

TEST(CameraIntrinsics, RealFactoryCalibrationNfovUnbinned) {
  const auto c = realCalibration().depthIntrinsics(DepthMode::kNfovUnbinned);
  EXPECT_EQ(c.width(), 640);
  EXPECT_EQ(c.height(), 576);
  EXPECT_NEAR(c.fx(), 504.608, 1e-3);
  EXPECT_NEAR(c.fy(), 504.733, 1e-3);
  EXPECT_NEAR(c.cx(), 332.781, 1e-3);
  EXPECT_NEAR(c.cy(), 348.830, 1e-3);
  EXPECT_NEAR(c.distortion().k1, 0.54794, 1e-5);
  EXPECT_NEAR(c.distortion().p1, 2.05575e-5, 1e-9);
  EXPECT_NEAR(c.distortion().p2, -7.21042e-5, 1e-9);
  EXPECT_NEAR(c.distortion().metric_radius, 1.74, 1e-5);
}

TEST(CameraIntrinsics, OtherModesFromTheSameDevice) {
  const auto cal = realCalibration();
  const auto b = cal.depthIntrinsics(DepthMode::kNfov2x2Binned);
  EXPECT_EQ(b.width(), 320);
  EXPECT_NEAR(b.fx(), 252.30, 0.01);
  EXPECT_NEAR(b.cx(), 166.14, 0.01);
  EXPECT_NEAR(b.cy(), 174.17, 0.01);
  const auto w = cal.depthIntrinsics(DepthMode::kWfovUnbinned);
  EXPECT_EQ(w.width(), 1024);
  EXPECT_NEAR(w.fx(), 504.61, 0.01);
  EXPECT_NEAR(w.cx(), 524.78, 0.01);
  EXPECT_NEAR(w.cy(), 528.83, 0.01);
}

TEST(CameraIntrinsics, ProjectUnprojectRoundTripOverTheImage) {
  for (auto mode : {DepthMode::kNfovUnbinned, DepthMode::kWfovUnbinned}) {
    const auto c = realCalibration().depthIntrinsics(mode);
    double worst = 0;
    int valid = 0;
    for (int v = 0; v < c.height(); v += 3)
      for (int u = 0; u < c.width(); u += 3) {
        const auto p = c.unproject({u, v}, 1.3);
        if (!p) continue;
        ++valid;
        const auto back = c.project(*p);
        ASSERT_TRUE(back.has_value());
        worst = std::max(worst, (*back - Eigen::Vector2d(u, v)).norm());
      }
    EXPECT_LT(worst, 0.01) << toString(mode);
    EXPECT_GT(valid, 0.5 * c.width() * c.height() / 9) << toString(mode);
  }
}

TEST(CameraIntrinsics, MatchesOpenCvRationalModel) {
  // OpenCV's projectPoints with distCoeffs [k1,k2,p1,p2,k3,k4,k5,k6] is the reference implementation.
  const auto c = realCalibration().depthIntrinsics(DepthMode::kNfovUnbinned);
  const cv::Matx33d k(c.fx(), 0, c.cx(), 0, c.fy(), c.cy(), 0, 0, 1);
  const auto d = c.opencvDistortion();
  const std::vector<double> dist(d.begin(), d.end());
  std::vector<cv::Point3d> points;
  for (double x = -0.9; x <= 0.9; x += 0.15)
    for (double y = -0.8; y <= 0.8; y += 0.15) points.emplace_back(x, y, 1.0);
  std::vector<cv::Point2d> ref;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), k, dist, ref);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto px = c.project({points[i].x, points[i].y, points[i].z});
    ASSERT_TRUE(px.has_value());
    EXPECT_NEAR(px->x(), ref[i].x, 1e-6);
    EXPECT_NEAR(px->y(), ref[i].y, 1e-6);
  }
}

TEST(CameraIntrinsics, InvalidOutsideTheMetricRadiusAndBehindTheCamera) {
  const auto c = realCalibration().depthIntrinsics(DepthMode::kNfovUnbinned);
  EXPECT_FALSE(c.project({2.0, 0.0, 1.0}).has_value());  // r = 2 > 1.74
  EXPECT_FALSE(c.project({0.0, 0.0, -1.0}).has_value());
  EXPECT_FALSE(c.unproject({320, 288}, 0.0).has_value());
  // A pixel far outside the image maps beyond the metric radius.
  EXPECT_FALSE(c.unprojectToRay({-2000, 288}).has_value());
}

TEST(RayTable, AgreesWithUnprojection) {
  const auto c = realCalibration().depthIntrinsics(DepthMode::kNfov2x2Binned);
  const RayTable rays(c);
  EXPECT_GT(rays.validCount(), 0.6 * 320 * 288);
  for (int v = 10; v < 288; v += 37)
    for (int u = 10; u < 320; u += 41) {
      const auto p = c.unproject({u, v}, 2.0);
      ASSERT_EQ(p.has_value(), rays.valid(u, v));
      if (p) {
        EXPECT_LT((rays.point(u, v, 2.0f).cast<double>() - *p).norm(), 1e-5);
      }
    }
}
