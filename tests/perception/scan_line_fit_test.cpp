#include "scan_line_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <random>

#include "sonopath/core/angles.hpp"

using namespace sonopath;

namespace {

// An elliptic neck about the scan frame's x-axis: y = a cos t, z = b sin t. The frame is turned and moved
// in the camera so that nothing lines up with the camera's axes.
struct Neck {
  double a = 0.055, b = 0.062;
  core::ScanFrame frame = [] {
    core::ScanFrame f;
    f.origin_m = Eigen::Vector3d(0.05, -0.1, 0.8);
    f.rotation = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    return f;
  }();

  // Points on a 3 mm grid in x and angle, with 1 mm noise along the radius; `keep` picks the visible ones.
  perception::Cloud cloud(const std::function<bool(double x, double t_deg)>& keep, double noise_m = 0.001,
                          unsigned seed = 1) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> gauss(0.0, noise_m);
    perception::Cloud c;
    for (double x = -0.03; x <= 0.12; x += 0.003)
      for (double t = -90; t <= 90; t += 3.0) {
        if (!keep(x, t)) continue;
        const double r = std::cos(t * M_PI / 180), s = std::sin(t * M_PI / 180);
        const Eigen::Vector3d n = Eigen::Vector3d(0, r / a, s / b).normalized();
        const Eigen::Vector3d p = frame.toParent(Eigen::Vector3d(x, a * r, b * s) + gauss(rng) * n);
        c.emplace_back(p.x(), p.y(), p.z());
      }
    return c;
  }
  // The true skin point at x on the scan line is (x, a, 0); its inward normal is −y.
  Eigen::Vector3d skin(double x) const { return frame.toParent({x, a, 0}); }
  Eigen::Vector3d inward() const { return -frame.rotation.col(1); }
};

void expectOnTheSkin(const perception::BuiltTrajectory& t, const Neck& neck,
                     const perception::PerceptionConfig& c, double tol_m, double tol_deg) {
  ASSERT_TRUE(t.valid) << t.reason;
  ASSERT_EQ(static_cast<int>(t.skin_points_m.size()), c.traj_points);
  for (int i = 0; i < c.traj_points; ++i) {
    const double x = c.traj_x_start_m + (c.traj_x_end_m - c.traj_x_start_m) * i / (c.traj_points - 1);
    EXPECT_LT((t.skin_points_m[i] - neck.skin(x)).norm(), tol_m) << "x = " << x;
    EXPECT_LT(core::angleBetweenDeg(t.normals[i], neck.inward()), tol_deg) << "x = " << x;
    // The probe pose sits depth_under_skin along the normal.
    EXPECT_NEAR((t.poses[i].position_m - t.skin_points_m[i]).dot(t.normals[i]), c.depth_under_skin_m, 1e-9);
  }
}

}  // namespace

TEST(ScanLineFit, FindsTheSkinAndItsNormalOnAnOpenNeck) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto t = perception::fitScanLine(neck.cloud([](double, double) { return true; }), neck.frame, c);
  expectOnTheSkin(t, neck, c, 0.0005, 2.0);
}

// The probe hides a strip around the scan line and the arm part of the side behind it: the skin on both
// sides carries the fit across (measured over five noise seeds: 0.44 mm, 1.6° at worst).
TEST(ScanLineFit, BridgesTheStripTheProbeHides) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto hidden = [](double x, double t) { return x > 0.0 && x < 0.08 && t > -40 && t < 10; };
  const auto t =
      perception::fitScanLine(neck.cloud([&](double x, double d) { return !hidden(x, d); }), neck.frame, c);
  expectOnTheSkin(t, neck, c, 0.001, 3.0);
}

// Skin on one side only (the arm hides the whole other side) is extrapolated by the quadratic: valid, but
// the normal is the weak part (five seeds: 2.4 mm, 9.6° at worst, the nearest skin 15° of arc from the line).
// The bound records today's limit; a better model of the one-sided case should tighten it.
TEST(ScanLineFit, OneSidedSkinIsExtrapolated) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto t = perception::fitScanLine(
      neck.cloud([](double x, double d) { return !(x > 0.0 && x < 0.08 && d > -90 && d < 15); }), neck.frame,
      c);
  expectOnTheSkin(t, neck, c, 0.003, 12.0);
}

// Points on the probe or a finger stand off the skin, never inside it: the passes drop them (five seeds: ten
// on the line move it by 0.19 mm, forty by 1.05 mm and 1.5°). The probe itself is removed before, by the
// self-filter, and hands by the crop's exclusion spheres.
TEST(ScanLineFit, PointsOffTheSkinAreDropped) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto with_outliers = [&](double x0, double x1, double step) {
    auto cloud = neck.cloud([&](double x, double t) { return !(x > x0 && x < x1 && std::abs(t) < 6); });
    for (double x = x0; x < x1; x += step)
      for (double lift = 0.01; lift < 0.035; lift += 0.005) {
        const Eigen::Vector3d p = neck.frame.toParent({x, neck.a + lift, 0.004});
        cloud.emplace_back(p.x(), p.y(), p.z());
      }
    return perception::fitScanLine(cloud, neck.frame, c);
  };
  expectOnTheSkin(with_outliers(0.02, 0.025, 0.004), neck, c, 0.0005, 2.0);  // ten stray points
  const auto finger = with_outliers(0.02, 0.05, 0.004);                      // forty
  expectOnTheSkin(finger, neck, c, 0.0015, 2.5);
}

TEST(ScanLineFit, AGapWiderThanTheLimitIsInvalidWithTheReason) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto t = perception::fitScanLine(
      neck.cloud([](double x, double d) { return !(x > -0.02 && std::abs(d) < 30); }), neck.frame, c);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.reason, core::InvalidReason::kMeasurementTooFar);
  EXPECT_GT(t.detail.value, c.fast_max_gap_m);
  EXPECT_EQ(t.detail.limit, c.fast_max_gap_m);
  EXPECT_NE(core::describe(t.reason, t.detail).find("artery side not measured at x = "), std::string::npos);
  EXPECT_TRUE(t.skin_points_m.empty());
}

// The frame anchor still gets the skin where it was measured when an abscissa in the middle is hidden. At the
// hole's edges the fit bridges ≈ 20 mm from the skin beside it (measured: 2.3 mm at worst there).
TEST(ScanLineFit, AHiddenStretchLeavesTheRestMeasured) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto t = perception::fitScanLine(
      neck.cloud([](double x, double d) { return !(x > 0.0 && x < 0.08 && std::abs(d) < 45); }), neck.frame,
      c);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.reason, core::InvalidReason::kMeasurementTooFar);
  EXPECT_TRUE(t.poses.empty());
  ASSERT_EQ(static_cast<int>(t.measured_skin_m.size()), c.traj_points);
  int missed = 0;
  for (int i = 0; i < c.traj_points; ++i) {
    if (!t.measured_skin_m[i].allFinite()) {
      ++missed;
      // Only inside the hole (x 0 to 80 mm), less what its edges bridge.
      EXPECT_GT(c.trajectoryX(i), 0.02);
      EXPECT_LT(c.trajectoryX(i), 0.065);
      continue;
    }
    EXPECT_LT((t.measured_skin_m[i] - neck.skin(c.trajectoryX(i))).norm(), 0.0025)
        << "x = " << c.trajectoryX(i);
  }
  EXPECT_GT(missed, 10);
  EXPECT_LT(missed, c.traj_points - 20);
}

TEST(ScanLineFit, NoNeckIsInvalid) {
  const perception::PerceptionConfig c;
  const auto t = perception::fitScanLine(perception::Cloud{}, core::ScanFrame{}, c);
  EXPECT_FALSE(t.valid);
  EXPECT_EQ(t.reason, core::InvalidReason::kScanLineHidden);
  EXPECT_EQ(t.detail.value, 0.0);
}

// A point cloud's invalid points (NaN in a PCD) are no measurement and poison no fit.
TEST(ScanLineFit, NonFinitePointsAreLeftOut) {
  const Neck neck;
  const perception::PerceptionConfig c;
  auto cloud = neck.cloud([](double, double) { return true; });
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int k = 0; k < 50; ++k) cloud.emplace_back(nan, nan, nan);
  expectOnTheSkin(perception::fitScanLine(cloud, neck.frame, c), neck, c, 0.0005, 2.0);
}

TEST(ScanLineFit, NoisyPointsAverageOut) {
  const Neck neck;
  const perception::PerceptionConfig c;
  const auto t =
      perception::fitScanLine(neck.cloud([](double, double) { return true; }, 0.003, 7), neck.frame, c);
  expectOnTheSkin(t, neck, c, 0.0012, 4.5);  // 3 mm noise per point (five seeds: 0.92 mm, 3.5°)
}
