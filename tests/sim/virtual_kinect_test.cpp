#include "sonopath/sim/virtual_kinect.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "test_paths.hpp"

using namespace sonopath;

namespace {
struct Rig {
  sim::ClinicScene scene;
  perception::CameraIntrinsics intr = perception::readCalibrationJson(test::kCalibrationFile)
                                          .depthIntrinsics(perception::DepthMode::kNfovUnbinned);
  sim::VirtualKinect cam{
      intr, perception::DepthMode::kNfovUnbinned,
      sim::VirtualKinect::lookAt(scene.restNeck() + Eigen::Vector3d(0.7, -0.5, 0.1), scene.restNeck())};
};
}  // namespace

TEST(VirtualKinect, CleanDepthUnprojectsOntoTheTrueNeck) {
  Rig r;
  std::mt19937_64 rng(1);
  const cv::Mat depth = r.cam.render(r.scene, rng, true);
  const perception::RayTable rays(r.intr);
  const auto neck = r.scene.neckSurface();
  int on_neck = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const auto z = depth.at<std::uint16_t>(v, u);
      if (!z || !rays.valid(u, v)) continue;
      const Eigen::Vector3d p = r.cam.worldFromCamera() * rays.point(u, v, 1e-3f * z).cast<double>();
      const Eigen::Vector3d l = neck.pose.inverse() * p;
      if (l.z() < 0.01 || l.z() > 0.08 || neck.distance(p) > 0.01) continue;  // clear of jaw and shoulders
      ++on_neck;
      // Rounding Z to whole mm moves a point by ≤ 0.5 mm·|ray| (|ray| < 1.3 here); the mesh adds 0.03 mm.
      EXPECT_LT(neck.distance(p), 0.0007);
    }
  EXPECT_GT(on_neck, 2000);
}

TEST(VirtualKinect, NoiseGrowsWithTheSquareOfDepth) {
  Rig r;
  std::mt19937_64 rng(2);
  const cv::Mat clean = r.cam.render(r.scene, rng, true);
  const cv::Mat noisy = r.cam.render(r.scene, rng, false);
  // Background wall pixels at ~2 m: σ ≈ 1.5 mm·Z².
  double sum2 = 0, z2 = 0;
  int n = 0, dropped = 0;
  for (int v = 0; v < clean.rows; ++v)
    for (int u = 0; u < clean.cols; ++u) {
      const double zc = clean.at<std::uint16_t>(v, u), zn = noisy.at<std::uint16_t>(v, u);
      if (zc < 1800 || zc > 2600) continue;
      if (zn == 0) {
        ++dropped;
        continue;
      }
      sum2 += (zn - zc) * (zn - zc);
      z2 += (zc / 1000) * (zc / 1000);
      ++n;
    }
  ASSERT_GT(n, 10000);
  const double sigma_mm = std::sqrt(sum2 / n), expected_mm = 1.5 * z2 / n;
  EXPECT_NEAR(sigma_mm, expected_mm, 0.15 * expected_mm);
  EXPECT_LT(dropped, n / 20);  // walls face the camera: few grazing drops
}

TEST(VirtualKinect, MeasuresOnlyVisibleNonGrazingPoints) {
  Rig r;
  const auto neck = r.scene.neckSurface();
  const Eigen::Vector3d eye = r.cam.worldFromCamera().translation();
  const Eigen::Vector3d centre = neck.pose * Eigen::Vector3d(0, 0, 0.05);
  Eigen::Vector3d toward = eye - centre;
  toward.z() = 0;
  const auto front = neck.exitPoint(centre, toward.normalized());
  const auto back = neck.exitPoint(centre, -toward.normalized());
  Eigen::Vector3d nf, nb;
  neck.distance(*front, &nf);
  neck.distance(*back, &nb);
  EXPECT_TRUE(r.cam.measures(r.scene, *front, nf));
  EXPECT_FALSE(r.cam.measures(r.scene, *back, nb));  // hidden behind the neck
}

// The tiled renderer casts each ray among the geoms its tile's cone can reach, and meets the neck as the
// exact surface its mesh approximates: off the neck every pixel equals MuJoCo's own mj_ray over all geoms,
// on it they agree to the millimetre (the 96-sided mesh is ≤ 0.03 mm inside; only rounding can flip), here
// with the arm reaching across the neck.
TEST(VirtualKinect, TiledRenderEqualsMjRayOverAllGeoms) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  sim::ScanWorld world(model.description(), sim::PatientShape{}, system::SimulationParams{}, 1);
  core::JointVector q;
  q << 0.3, 0.2, 0.0, -1.8, 0.0, 2.0, 0.8;
  world.reset(q, sim::PeoplePose{});
  const auto intr = perception::readCalibrationJson(test::kCalibrationFile)
                        .depthIntrinsics(perception::DepthMode::kNfov2x2Binned);
  const sim::VirtualKinect cam(
      intr, perception::DepthMode::kNfov2x2Binned,
      sim::VirtualKinect::lookAt(world.scene().restNeck() + Eigen::Vector3d(0.7, -0.5, 0.1),
                                 world.scene().restNeck()));
  std::mt19937_64 rng(1);
  const cv::Mat depth = cam.render(world.scene(), rng, true);
  const perception::RayTable rays(intr);
  const Eigen::Isometry3d pose = cam.worldFromCamera();
  const mjModel* m = world.scene().mujocoModel();
  const int arm_root = m->body_rootid[mj_name2id(m, mjOBJ_BODY, sim::kArmBaseBody)];
  int off_neck = 0, on_neck = 0, arm = 0, off_differ = 0, on_flipped = 0, on_far = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if (!rays.valid(u, v)) continue;
      int geom = -1;
      const double t = world.scene().castRay(pose.translation(),
                                             pose.linear() * rays.point(u, v, 1.0f).cast<double>(), &geom);
      // The renderer keeps depth as float before rounding to mm: compare through the same steps.
      const long want = t > 0 ? std::lround(static_cast<double>(static_cast<float>(t)) * 1000.0) : 0;
      const long got = depth.at<std::uint16_t>(v, u);
      if (geom >= 0 && m->body_rootid[m->geom_bodyid[geom]] == arm_root) ++arm;
      if (world.scene().isNeckGeom(geom)) {
        ++on_neck;
        on_flipped += got != want;
        on_far += std::abs(got - want) > 1;
      } else {
        ++off_neck;
        off_differ += got != want;
      }
    }
  EXPECT_EQ(off_differ, 0) << "of " << off_neck;
  EXPECT_EQ(on_far, 0) << "of " << on_neck;
  EXPECT_LT(on_flipped, on_neck / 20) << "of " << on_neck;  // measured: 46 of 1515
  EXPECT_GT(on_neck, 1000);
  EXPECT_GT(arm, 1000);  // the arm is in the picture
}
