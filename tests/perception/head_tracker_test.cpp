// The head's rotation from its surface: a known turn of a head-shaped surface (skull and jaw as ellipsoids,
// the half a camera sees, 1 mm of depth noise) is followed within 1.5° and within its own σ through renewed
// references; PCL's point-to-plane ICP, the reference, agrees with the tracker's own registration; what is
// no head (too few points, a wall) is no measurement, and a head lost for long enough starts a new reference.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <optional>
#include <random>

#include "head_tracker.hpp"
#include "sonopath/instrumentation/head_icp.hpp"

using namespace sonopath;
using perception::Cloud;
using perception::HeadTracker;

namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr std::int64_t kFrameUsec = 33333;

struct Ellipsoid {
  Eigen::Vector3d centre, semi;  // head frame: x forward, y left, z up
  bool inside(const Eigen::Vector3d& p) const {
    return ((p - centre).array() / semi.array()).matrix().squaredNorm() < 1.0;
  }
};

// The head faces the camera (at the origin, looking along +z; image y down) from 0.9 m, turned by `yaw`
// about its vertical axis through the neck and moved by `shift_m`; the surface the camera sees — and, given
// `also_at_yaw`, only the part of it the camera would also see with the head turned that far unmoved.
Cloud visibleHead(double yaw, const Eigen::Vector3d& shift_m, double noise_m, std::uint64_t seed,
                  std::optional<double> also_at_yaw = std::nullopt) {
  const Ellipsoid skull{{0.015, 0.0, 0.085}, {0.095, 0.075, 0.11}},
      jaw{{0.06, 0.0, 0.0}, {0.05, 0.045, 0.035}};
  Eigen::Matrix3d camera_from_head;  // forward → −z, left → −x... a right-handed frame: up → −y
  camera_from_head.col(0) = -Eigen::Vector3d::UnitZ();
  camera_from_head.col(2) = -Eigen::Vector3d::UnitY();
  camera_from_head.col(1) = camera_from_head.col(2).cross(camera_from_head.col(0));
  const auto turnBy = [](double a) {
    return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  };
  const Eigen::Matrix3d turn = turnBy(yaw);
  const Eigen::Vector3d neck(0.0, 0.12, 0.9);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise_m);
  Cloud cloud;
  for (const auto* e : {&skull, &jaw})
    for (double theta = 0.01; theta < M_PI; theta += 0.02)
      for (double phi = 0.0; phi < 2 * M_PI; phi += 0.02 / std::sin(theta)) {
        const Eigen::Vector3d unit(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                   std::cos(theta));
        const Eigen::Vector3d local = e->centre + e->semi.cwiseProduct(unit);
        const Eigen::Vector3d normal_local = unit.cwiseQuotient(e->semi).normalized();
        if ((e == &skull ? jaw : skull).inside(local)) continue;  // inside the other: not on the surface
        const Eigen::Vector3d p = neck + shift_m + camera_from_head * turn * local;
        const Eigen::Vector3d n = camera_from_head * turn * normal_local;
        const auto seen = [](const Eigen::Vector3d& at, const Eigen::Vector3d& normal) {
          return normal.dot(at) <= -0.1 * at.norm();  // not facing away, not grazing
        };
        if (!seen(p, n)) continue;
        if (also_at_yaw && !seen(neck + camera_from_head * turnBy(*also_at_yaw) * local,
                                 camera_from_head * turnBy(*also_at_yaw) * normal_local))
          continue;
        const Eigen::Vector3d q = p + gauss(rng) * p.normalized();  // depth noise along the ray
        cloud.emplace_back(static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()));
      }
  return cloud;
}

// The head's turn about its vertical axis (camera −y) that a rotation taking now to the reference undoes.
double turnDeg(const Eigen::Matrix3d& to_reference) {
  const Eigen::AngleAxisd aa(to_reference);
  return (aa.angle() * aa.axis()).dot(Eigen::Vector3d::UnitY()) / kDeg;
}

}  // namespace

TEST(HeadTracker, FollowsATurnThroughRenewedReferences) {
  const perception::PerceptionConfig config;
  HeadTracker tracker(config);
  int renewals = 0;
  Eigen::Matrix3d links = Eigen::Matrix3d::Zero();  // the renewals' errors, which every later frame shares
  double worst_z = 0;
  for (int i = 0; i <= 16; ++i) {
    const double yaw = 2.5 * i * kDeg;
    const auto r =
        tracker.track(visibleHead(yaw, Eigen::Vector3d(0.002 * i, 0.0, 0.001 * i), 0.001, i), kFrameUsec * i);
    ASSERT_TRUE(r) << "frame " << i;
    EXPECT_EQ(r->reference, 1u);
    const bool renewed = !r->renewal_covariance_rad2.isZero();
    renewals += renewed;
    links += r->renewal_covariance_rad2;
    const double sigma_deg =
        std::sqrt((renewed ? links : Eigen::Matrix3d(links + r->covariance_rad2))(1, 1)) / kDeg;
    const double error_deg = turnDeg(r->to_reference) - yaw / kDeg;
    // Within a degree and a half through the renewals, and within what the tracker says of itself.
    EXPECT_LT(std::abs(error_deg), 1.5) << "frame " << i;
    if (i > 0) {
      EXPECT_GT(r->points, config.head_min_points) << "frame " << i;
      worst_z = std::max(worst_z, std::abs(error_deg) / sigma_deg);
    }
  }
  EXPECT_LT(worst_z, 3.0);
  EXPECT_GE(renewals, 2);  // 40° with references renewed every 15°
}

TEST(HeadTracker, AgreesWithPclIcp) {
  const perception::PerceptionConfig config;
  HeadTracker tracker(config);
  const Cloud reference = visibleHead(0.0, Eigen::Vector3d::Zero(), 0.001, 1);
  ASSERT_TRUE(tracker.track(reference, 0));
  const Eigen::Vector3d shift_m(0.005, -0.003, 0.004), centre(0.0, 0.0, 0.9);
  // The surface both views see: the two registrations of one model agree within the fit's σ (≈ 0.5° about
  // this round head's vertical axis; PCL's has no robust weights and no boundary rule).
  const Cloud overlap = visibleHead(6 * kDeg, shift_m, 0.001, 2, 0.0);
  const auto own = tracker.registerToReference(overlap, {});
  const auto pcl = instrumentation::registerHeadIcp(overlap, reference, config);
  ASSERT_TRUE(own);
  ASSERT_TRUE(pcl);
  EXPECT_NEAR(turnDeg(own->rotation), 6.0, 0.3);
  EXPECT_NEAR(turnDeg(pcl->rotation), 6.0, 0.5);
  EXPECT_LT(Eigen::AngleAxisd(own->rotation.transpose() * pcl->rotation).angle() / kDeg, 0.5);
  // Both take the moved head's centre to the reference's.
  EXPECT_LT(
      ((own->rotation * centre + own->translation_m) - (pcl->rotation * centre + pcl->translation_m)).norm(),
      0.001);
  // All the turned head shows, with the surface come into view that the reference lacks: the tracker's
  // boundary rule keeps the turn whole (PCL's ICP, without one, measures it 0.7° short).
  const auto whole = tracker.registerToReference(visibleHead(6 * kDeg, shift_m, 0.001, 2), {});
  ASSERT_TRUE(whole);
  const double sigma_deg = std::sqrt(whole->rotation_covariance_rad2(1, 1)) / kDeg;
  EXPECT_NEAR(turnDeg(whole->rotation), 6.0, 0.3);
  // Its own statistics: about a millimetre of residual, the turn known to under a degree, the error within
  // that.
  EXPECT_LT(whole->rms_m, 0.002);
  EXPECT_LT(sigma_deg, 1.0);
  EXPECT_LT(std::abs(turnDeg(whole->rotation) - 6.0), 2 * sigma_deg);
}

TEST(HeadTracker, WhatIsNoHeadIsNoMeasurementAndALostHeadANewReference) {
  const perception::PerceptionConfig config;
  HeadTracker tracker(config);
  ASSERT_TRUE(tracker.track(visibleHead(0.0, Eigen::Vector3d::Zero(), 0.001, 1), 0));
  // A wall where the head was: matched, it would not fit.
  Cloud wall;
  for (double x = -0.1; x <= 0.1; x += 0.003)
    for (double y = 0.0; y <= 0.25; y += 0.003)
      wall.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.86f);
  EXPECT_FALSE(tracker.track(wall, kFrameUsec));
  EXPECT_FALSE(tracker.track(Cloud(), 2 * kFrameUsec));  // nothing in the crop
  // Within head_max_misses the head is still the reference's; beyond, the next one seen starts a new one.
  const auto again = tracker.track(visibleHead(3 * kDeg, Eigen::Vector3d::Zero(), 0.001, 2), 3 * kFrameUsec);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->reference, 1u);
  for (int i = 0; i <= config.head_max_misses; ++i)
    EXPECT_FALSE(tracker.track(Cloud(), (4 + i) * kFrameUsec));
  const auto fresh = tracker.track(visibleHead(3 * kDeg, Eigen::Vector3d::Zero(), 0.001, 3), 20 * kFrameUsec);
  ASSERT_TRUE(fresh);
  EXPECT_EQ(fresh->reference, 2u);
  EXPECT_TRUE(fresh->to_reference.isIdentity());
  tracker.reset();
  const auto after_reset =
      tracker.track(visibleHead(3 * kDeg, Eigen::Vector3d::Zero(), 0.001, 4), 21 * kFrameUsec);
  ASSERT_TRUE(after_reset);
  EXPECT_EQ(after_reset->reference, 3u);
}
