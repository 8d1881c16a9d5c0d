#include "surface_slicer.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "trajectory_builder.hpp"

using namespace sonopath;
using namespace sonopath::perception;

namespace {

// The front half of a vertical cylinder (radius r, axis through `centre` along −y of the camera), as a
// camera sees it, with outward normals.
NormalCloud halfCylinder(const Eigen::Vector3d& centre, double r) {
  NormalCloud c;
  for (double a = -1.3; a <= 1.3; a += 0.03)
    for (double h = -0.04; h <= 0.14; h += 0.003) {
      pcl::PointNormal p;
      const Eigen::Vector3d n(std::sin(a), 0, -std::cos(a));
      p.getVector3fMap() = (centre + Eigen::Vector3d(0, -h, 0) + r * n).cast<float>();
      p.getNormalVector3fMap() = n.cast<float>();
      c.push_back(p);
    }
  return c;
}

core::ScanFrame frameAt(const Eigen::Vector3d& centre, double angle) {
  core::ScanFrame f;
  f.origin_m = centre;
  f.rotation.col(0) = Eigen::Vector3d(0, -1, 0);
  f.rotation.col(1) = Eigen::Vector3d(std::sin(angle), 0, -std::cos(angle));  // toward the camera, turned
  f.rotation.col(2) = f.rotation.col(0).cross(f.rotation.col(1));
  return f;
}

}  // namespace

TEST(SurfaceSlicer, PlaneCutsTheReconstructedCylinderOnItsSurface) {
  const Eigen::Vector3d centre(0, 0, 0.9);
  const auto cloud = halfCylinder(centre, 0.06);
  const auto frame = frameAt(centre, 0.4);
  const auto slice = sliceSurface(cloud, frame);
  EXPECT_GT(slice.triangles, 1000u);
  ASSERT_FALSE(slice.polylines_m.empty());
  // AFSR may close the half cylinder's open back with a lid; the artery side (+y) is the measured skin.
  std::size_t points = 0;
  for (const auto& line : slice.polylines_m)
    for (const auto& p : line) {
      if (frame.toLocal(p).y() < 0.03) continue;
      ++points;
      EXPECT_NEAR(frame.toLocal(p).z(), 0.0, 1e-9);                                   // on the plane
      EXPECT_NEAR(std::hypot(p.x() - centre.x(), p.z() - centre.z()), 0.06, 0.0005);  // on the cylinder
    }
  EXPECT_GT(points, 20u);
}

TEST(TrajectoryBuilder, ResamplesTheArterySideWithInwardNormalsAndPosesUnderTheSkin) {
  const Eigen::Vector3d centre(0, 0, 0.9);
  const auto cloud = halfCylinder(centre, 0.06);
  const auto frame = frameAt(centre, 0.4);
  PerceptionConfig c;
  const auto t = buildTrajectory(sliceSurface(cloud, frame), cloud, frame, c);
  ASSERT_TRUE(t.valid) << t.reason;
  ASSERT_EQ(t.skin_points_m.size(), 100u);
  const Eigen::Vector3d y = frame.rotation.col(1);
  for (std::size_t i = 0; i < t.skin_points_m.size(); ++i) {
    const Eigen::Vector3d l = frame.toLocal(t.skin_points_m[i]);
    EXPECT_NEAR(l.x(), c.traj_x_start_m + (c.traj_x_end_m - c.traj_x_start_m) * static_cast<double>(i) / 99.0,
                1e-9);                       // evenly spaced along x
    EXPECT_NEAR(l.y(), 0.06, 0.0005);        // on the +y side, on the skin
    EXPECT_GT(t.normals[i].dot(-y), 0.999);  // inward
    EXPECT_NEAR((t.poses[i].position_m - t.skin_points_m[i]).norm(), 0.03, 1e-9);
    const Eigen::Matrix3d r = t.poses[i].orientation.toRotationMatrix();
    EXPECT_GT(r.col(2).dot(t.normals[i]), 1 - 1e-9);        // probe z = inward normal
    EXPECT_GT(r.col(0).dot(frame.rotation.col(0)), 0.999);  // probe x along the neck
  }
}

TEST(TrajectoryBuilder, HoleInTheMeasuredSurfaceIsOccluded) {
  const Eigen::Vector3d centre(0, 0, 0.9);
  const auto full = halfCylinder(centre, 0.06);
  const auto frame = frameAt(centre, 0.4);
  NormalCloud holed;
  for (const auto& p : full.points)
    if ((p.getVector3fMap().cast<double>() - frame.toParent({0.04, 0.06, 0})).norm() > 0.025)
      holed.push_back(p);
  const PerceptionConfig c;
  const auto t = buildTrajectory(sliceSurface(holed, frame), holed, frame, c);
  EXPECT_FALSE(t.valid);
  EXPECT_NE(t.reason, core::InvalidReason::kNone);
  EXPECT_TRUE(t.poses.empty());
  // Around the hole the skin is missing; on either side it is measured (the frame anchor's input).
  ASSERT_EQ(static_cast<int>(t.measured_skin_m.size()), c.traj_points);
  EXPECT_FALSE(t.measured_skin_m.front().hasNaN());
  EXPECT_FALSE(t.measured_skin_m.back().hasNaN());
  const auto hidden = std::count_if(t.measured_skin_m.begin(), t.measured_skin_m.end(),
                                    [](const Eigen::Vector3d& p) { return p.hasNaN(); });
  EXPECT_GT(hidden, 0);
}

TEST(TrajectoryBuilder, ArterySideOutOfView) {
  const Eigen::Vector3d centre(0, 0, 0.9);
  const auto cloud = halfCylinder(centre, 0.06);
  const auto frame = frameAt(centre, 2.2);  // y points away from the camera: nothing measured there
  const auto t = buildTrajectory(sliceSurface(cloud, frame), cloud, frame, PerceptionConfig{});
  EXPECT_FALSE(t.valid);
  EXPECT_TRUE(t.reason == core::InvalidReason::kScanPlaneMisses ||
              t.reason == core::InvalidReason::kNoSurfaceAt)
      << t.reason;
}
