#include "sonopath/perception/colour_registration.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "sonopath/core/error.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "test_paths.hpp"

using sonopath::InputError;
using namespace sonopath::perception;

namespace {

const CameraIntrinsics& depthCamera() {
  static const auto intr =
      readCalibrationJson(sonopath::test::kCalibrationFile).depthIntrinsics(DepthMode::kNfovUnbinned);
  return intr;
}

// A colour camera that is the depth camera itself, displaced by `colour_from_depth`.
ColourStream sameLens(const Eigen::Vector3d& depth_to_colour_m) {
  ColourStream c;
  c.intrinsics = depthCamera();
  c.colour_from_depth.translation() = depth_to_colour_m;
  return c;
}

cv::Mat pattern() {  // every pixel its own colour
  cv::Mat img(depthCamera().height(), depthCamera().width(), CV_8UC3);
  for (int v = 0; v < img.rows; ++v)
    for (int u = 0; u < img.cols; ++u)
      img.at<cv::Vec3b>(v, u) = cv::Vec3b(static_cast<uchar>(u % 256), static_cast<uchar>(v % 256),
                                          static_cast<uchar>(u / 256 + 8 * (v / 256)));
  return img;
}

}  // namespace

// The same lens at the same place: every depth pixel must take exactly its own colour pixel — the
// unprojection, the projection and the 0-centred pixel convention agree.
TEST(ColourRegistration, SameCameraIsTheIdentity) {
  const RayTable rays(depthCamera());
  const cv::Mat depth(depthCamera().height(), depthCamera().width(), CV_16UC1, cv::Scalar(1200));
  const auto colour = pattern();
  const auto r = registerColourToDepth(depth, rays, sameLens(Eigen::Vector3d::Zero()), colour);
  EXPECT_EQ(cv::countNonZero(r.seen), rays.validCount());
  int wrong = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u)
      if (rays.valid(u, v)) wrong += r.bgr.at<cv::Vec3b>(v, u) != colour.at<cv::Vec3b>(v, u);
  EXPECT_EQ(wrong, 0);
}

// A board 0.5 m away in front of a wall 2 m away, seen by a colour camera 5 cm to the right of the depth
// camera: the board hides the strip of wall just left of it from the colour camera (≈ fx·5 cm·(1/0.5 − 1/2)
// = 38 px wide), so that strip has no colour; the board and the wall elsewhere do.
TEST(ColourRegistration, NearSurfacesHideWhatIsBehindThem) {
  const RayTable rays(depthCamera());
  cv::Mat depth(depthCamera().height(), depthCamera().width(), CV_16UC1, cv::Scalar(2000));
  const cv::Rect board(300, 260, 60, 60);
  depth(board).setTo(500);
  const auto r = registerColourToDepth(depth, rays, sameLens({-0.05, 0.0, 0.0}), pattern());
  const auto seen = [&](cv::Rect box) {
    return cv::countNonZero(r.seen(box)) / static_cast<double>(box.area());
  };
  EXPECT_EQ(seen(board), 1.0);
  EXPECT_LT(seen({266, 264, 30, 52}), 0.05);  // the hidden strip
  EXPECT_EQ(seen({380, 264, 60, 52}), 1.0);   // wall to the right: in view
  EXPECT_EQ(seen({150, 264, 60, 52}), 1.0);   // wall further left: in view again
}

TEST(ColourRegistration, RejectsImagesOfTheWrongSize) {
  const RayTable rays(depthCamera());
  const cv::Mat depth(depthCamera().height(), depthCamera().width(), CV_16UC1, cv::Scalar(1000));
  EXPECT_THROW(
      registerColourToDepth(depth, rays, sameLens(Eigen::Vector3d::Zero()), cv::Mat(10, 10, CV_8UC3)),
      InputError);
  EXPECT_THROW(
      registerColourToDepth(cv::Mat(10, 10, CV_16UC1), rays, sameLens(Eigen::Vector3d::Zero()), pattern()),
      InputError);
}
