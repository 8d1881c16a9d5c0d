// The neck's cylinder: the fast fit recovers a known (elliptic) cylinder from the half of it a camera sees,
// started off by centimetres; PCL's RANSAC cylinder, the reference, agrees with it on a circular one.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "neck_cylinder.hpp"
#include "sonopath/core/random_vector.hpp"
#include "sonopath/instrumentation/neck_cylinder_sac.hpp"

using namespace sonopath;
using perception::Cloud;
using perception::CylinderFit;
using perception::CylinderMiss;

namespace {

struct Neck {
  Eigen::Vector3d centre{0.02, -0.03, 0.8};
  Eigen::Vector3d axis = Eigen::Vector3d(0.05, -1.0, -0.1).normalized();
  double semi_a_m = 0.06, semi_b_m = 0.05;  // a along `side`
  Eigen::Vector3d side = Eigen::Vector3d::UnitX();
};

// The arc of the neck facing the camera (at the origin, looking at the neck), over `length_m` of axis.
Cloud visibleArc(const Neck& n, double noise_m, std::uint64_t seed, double half_arc_rad = M_PI,
                 double length_m = 0.10) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise_m);
  const Eigen::Vector3d u = (n.side - n.side.dot(n.axis) * n.axis).normalized();
  const Eigen::Vector3d v = n.axis.cross(u);
  // Toward the camera, across the axis: where the visible arc is centred.
  Eigen::Vector3d view = -n.centre;
  view = (view - view.dot(n.axis) * n.axis).normalized();
  const double centre_angle = std::atan2(view.dot(v), view.dot(u));
  Cloud cloud;
  for (double s = -0.01; s <= length_m; s += 0.002)
    for (double a = centre_angle - half_arc_rad; a <= centre_angle + half_arc_rad; a += 0.02) {
      const Eigen::Vector3d radial = n.semi_a_m * std::cos(a) * u + n.semi_b_m * std::sin(a) * v;
      const Eigen::Vector3d normal =
          (std::cos(a) / n.semi_a_m * u + std::sin(a) / n.semi_b_m * v).normalized();
      const Eigen::Vector3d on = n.centre + s * n.axis + radial;
      if (normal.dot(on) > -0.05 * on.norm()) continue;             // facing away, or grazing: not seen
      const Eigen::Vector3d p = on + gauss(rng) * on.normalized();  // depth noise is along the ray
      cloud.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
    }
  return cloud;
}

// The skeleton's guess: origin off by (15, -10, 8) mm, axis tilted by ≈ 6°.
core::ScanFrame guessFor(const Neck& n) {
  core::ScanFrame f;
  f.origin_m = n.centre + Eigen::Vector3d(0.015, -0.010, 0.008);
  const Eigen::Vector3d x = (n.axis + Eigen::Vector3d(0.08, 0.0, 0.06)).normalized();
  f.rotation.col(0) = x;
  f.rotation.col(1) = (Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(x) * x).normalized();
  f.rotation.col(2) = x.cross(f.rotation.col(1));
  return f;
}

double angleDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), std::abs(a.dot(b))) * 180 / M_PI;
}

// Distance from the true axis to the fitted axis point.
double offAxisMm(const Neck& n, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - n.centre;
  return 1e3 * (d - d.dot(n.axis) * n.axis).norm();
}

perception::PerceptionConfig config() {
  perception::PerceptionConfig c;
  c.cylinder_x_min_m = -0.02;
  c.cylinder_x_max_m = 0.12;
  return c;
}

}  // namespace

TEST(NeckCylinder, FastFitRecoversAnEllipticNeckFromTheHalfInView) {
  const Neck neck;
  const auto cloud = visibleArc(neck, 0.0015, 1);
  CylinderFit fit(config());
  CylinderMiss miss = CylinderMiss::kNone;
  const auto c = fit.fit(cloud, guessFor(neck), &miss);
  ASSERT_TRUE(c) << perception::cylinderMissName(miss);
  EXPECT_LT(offAxisMm(neck, c->point_m), 1.0);
  EXPECT_LT(angleDeg(c->axis, neck.axis), 0.5);
  EXPECT_NEAR(c->radius_m, 0.055, 0.003);
  EXPECT_LT(c->rms_m, 0.0015);
  EXPECT_GT(c->axis.dot(guessFor(neck).rotation.col(0)), 0.0);  // oriented as the guess
  // The reported uncertainty holds the floors and is no smaller than the error.
  EXPECT_GE(std::sqrt(c->point_covariance_m2.trace()), 1e-3);
  EXPECT_GE(std::sqrt(c->axis_covariance_rad2.trace()), 0.01);
}

TEST(NeckCylinder, FastFitAgreesWithPclSacOnACircularNeck) {
  Neck neck;
  neck.semi_a_m = neck.semi_b_m = 0.055;
  const auto cloud = visibleArc(neck, 0.001, 2);
  const auto guess = guessFor(neck);
  CylinderFit fit(config());
  const auto fast = fit.fit(cloud, guess);
  const auto sac = instrumentation::fitNeckCylinderSac(cloud, guess, config());
  ASSERT_TRUE(fast);
  ASSERT_TRUE(sac);
  EXPECT_LT(offAxisMm(neck, fast->point_m), 1.0);
  EXPECT_LT(offAxisMm(neck, sac->point_m), 1.5);
  EXPECT_LT(1e3 * (fast->point_m - sac->point_m).norm(), 2.0);
  EXPECT_LT(angleDeg(fast->axis, sac->axis), 1.0);
  EXPECT_NEAR(fast->radius_m, sac->radius_m, 0.0015);
}

TEST(NeckCylinder, OutliersDoNotMoveTheFit) {
  const Neck neck;
  auto cloud = visibleArc(neck, 0.001, 3);
  // A finger's worth of points (2.5 % of the neck's) 3 cm in front of the skin, beside the hand capsule.
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  const Eigen::Vector3d hand = neck.centre + 0.04 * neck.axis - 0.09 * neck.centre.normalized();
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p = hand + sonopath::core::randomVector3(u, rng);
    cloud.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
  }
  CylinderFit fit(config());
  CylinderMiss miss = CylinderMiss::kNone;
  const auto c = fit.fit(cloud, guessFor(neck), &miss);
  ASSERT_TRUE(c) << perception::cylinderMissName(miss);
  EXPECT_LT(offAxisMm(neck, c->point_m), 1.5);
  EXPECT_LT(angleDeg(c->axis, neck.axis), 1.0);
}

TEST(NeckCylinder, WhatIsNoNeckIsNoMeasurement) {
  const Neck neck;
  CylinderFit fit(config());
  CylinderMiss miss = CylinderMiss::kNone;
  Cloud few;
  for (int i = 0; i < 50; ++i) few.push_back(visibleArc(neck, 0.001, 5)[static_cast<std::size_t>(i)]);
  EXPECT_FALSE(fit.fit(few, guessFor(neck), &miss));
  EXPECT_EQ(miss, CylinderMiss::kTooFewPoints);

  Neck thick = neck;  // a torso, not a neck
  thick.semi_a_m = thick.semi_b_m = 0.16;
  EXPECT_FALSE(fit.fit(visibleArc(thick, 0.001, 6), guessFor(thick), &miss));
  EXPECT_EQ(miss, CylinderMiss::kRadius);

  // A flat wall: no cylinder of a neck's radius fits it.
  Cloud wall;
  for (double a = -0.08; a <= 0.08; a += 0.003)
    for (double b = -0.01; b <= 0.1; b += 0.003)
      wall.emplace_back(static_cast<float>(neck.centre.x() + a), static_cast<float>(neck.centre.y() - b),
                        static_cast<float>(neck.centre.z() - 0.05));
  EXPECT_FALSE(fit.fit(wall, guessFor(neck), &miss));
  EXPECT_NE(miss, CylinderMiss::kNone);
}

// A probe or a hand in the crop takes its skin out of the arc the fit sees: such a frame is no measurement.
TEST(NeckCylinder, AProbeOrAHandInTheCropIsAnOcclusion) {
  const Neck neck;
  const auto guess = guessFor(neck);
  const CylinderFit fit(config());
  const Eigen::Vector3d skin = guess.toParent({0.04, 0.055, 0.0});  // on the neck's side, mid-fit
  const Eigen::Vector3d out = guess.rotation.col(1);
  perception::ExclusionCapsule probe{skin + 0.01 * out, skin + 0.15 * out, 0.02};
  EXPECT_TRUE(fit.occluded(guess, {probe}, {}));
  probe.a_m = skin + 0.12 * out, probe.b_m = skin + 0.25 * out;  // 17 cm from the axis
  EXPECT_FALSE(fit.occluded(guess, {probe}, {}));
  EXPECT_TRUE(fit.occluded(guess, {probe}, {skin + 0.05 * out}));   // a hand on the neck
  EXPECT_FALSE(fit.occluded(guess, {probe}, {skin + 0.30 * out}));  // a hand away from it
  EXPECT_FALSE(fit.occluded(guess, {}, {}));
}
