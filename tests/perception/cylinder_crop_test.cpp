#include "sonopath/perception/cylinder_crop.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "test_paths.hpp"

using namespace sonopath::perception;

namespace {

CylinderCrop uprightCrop() {
  // Neck axis pointing up in the camera frame (−y), 0.9 m in front of the camera.
  CylinderCrop c;
  c.frame.origin_m = {0.0, 0.05, 0.9};
  c.frame.rotation.col(0) = Eigen::Vector3d(0, -1, 0);
  c.frame.rotation.col(1) = Eigen::Vector3d(0, 0, -1);
  c.frame.rotation.col(2) = c.frame.rotation.col(0).cross(c.frame.rotation.col(1));
  c.radius_m = 0.08;
  c.x_min_m = -0.02;
  c.x_max_m = 0.12;
  return c;
}

}  // namespace

TEST(CylinderCrop, ContainsIsTheCylinderMinusTheExclusions) {
  auto c = uprightCrop();
  EXPECT_TRUE(c.contains(c.frame.toParent({0.05, 0.07, 0.0})));
  EXPECT_FALSE(c.contains(c.frame.toParent({0.05, 0.07, 0.04})));  // radius 0.081
  EXPECT_FALSE(c.contains(c.frame.toParent({0.13, 0.0, 0.0})));
  EXPECT_FALSE(c.contains(c.frame.toParent({-0.03, 0.0, 0.0})));
  EXPECT_FALSE(
      c.contains(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN())));  // PCD's holes
  c.exclusions_m = {c.frame.toParent({0.05, 0.07, 0.0})};
  c.exclusion_radius_m = 0.02;
  EXPECT_FALSE(c.contains(c.frame.toParent({0.05, 0.07, 0.0})));
  EXPECT_TRUE(c.contains(c.frame.toParent({0.05, -0.07, 0.0})));
  // The probe's volume, known from the joints: a capsule from (0.04, −0.07, 0) to (0.06, −0.07, 0), 1 cm.
  c.robot = {{c.frame.toParent({0.04, -0.07, 0.0}), c.frame.toParent({0.06, -0.07, 0.0}), 0.01}};
  EXPECT_FALSE(c.contains(c.frame.toParent({0.05, -0.07, 0.009})));
  EXPECT_FALSE(c.contains(c.frame.toParent({0.065, -0.07, 0.0})));  // in the end cap
  EXPECT_TRUE(c.contains(c.frame.toParent({0.05, -0.07, 0.011})));
  EXPECT_TRUE(c.contains(c.frame.toParent({0.071, -0.07, 0.0})));
}

TEST(CylinderCrop, ImageBoundsHoldEveryProjectedPointOfTheCylinder) {
  const auto intr =
      readCalibrationJson(sonopath::test::kCalibrationFile).depthIntrinsics(DepthMode::kNfovUnbinned);
  const auto c = uprightCrop();
  const cv::Rect box = c.imageBounds(intr);
  ASSERT_GT(box.area(), 0);
  EXPECT_LT(box.area(), 640 * 576 / 4);  // a neck-sized window, not the whole image
  for (double x = c.x_min_m; x <= c.x_max_m; x += 0.01)
    for (double a = 0; a < 2 * M_PI; a += 0.1) {
      const auto px = intr.project(c.frame.toParent({x, c.radius_m * std::cos(a), c.radius_m * std::sin(a)}));
      ASSERT_TRUE(px.has_value());
      EXPECT_TRUE(box.contains(
          cv::Point(static_cast<int>(std::round(px->x())), static_cast<int>(std::round(px->y())))));
    }
}

TEST(CylinderCrop, FromDepthKeepsOnlyPointsInsideAndMatchesTheCloudPath) {
  const auto intr =
      readCalibrationJson(sonopath::test::kCalibrationFile).depthIntrinsics(DepthMode::kNfovUnbinned);
  const RayTable rays(intr);
  const auto c = uprightCrop();
  // A flat wall at 0.92 m crosses the cylinder.
  cv::Mat depth(intr.height(), intr.width(), CV_16U, cv::Scalar(920));
  const auto from_depth = c.apply(depth, rays, intr);
  ASSERT_GT(from_depth->size(), 100u);
  for (const auto& p : from_depth->points) EXPECT_TRUE(c.contains(Eigen::Vector3d(p.x, p.y, p.z)));
  Cloud all;
  for (int v = 0; v < intr.height(); ++v)
    for (int u = 0; u < intr.width(); ++u)
      if (rays.valid(u, v)) {
        const auto p = rays.point(u, v, 0.92f);
        all.emplace_back(p.x(), p.y(), p.z());
      }
  EXPECT_EQ(c.apply(all)->size(), from_depth->size());  // the image window loses nothing
}
