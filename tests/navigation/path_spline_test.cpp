#include "sonopath/navigation/path_spline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sonopath/core/so3.hpp"

using namespace sonopath;
using navigation::PathSpline;

namespace {

struct Curve {
  std::vector<Eigen::Vector3d> p;
  std::vector<Eigen::Quaterniond> q;
};

// A curved path like a trajectory around the neck: x along the neck, the normal turning 30° over it.
Curve curve(int n) {
  Curve c;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / (n - 1);
    c.p.emplace_back(0.08 * s, 0.025 * std::cos(0.5 * s), 0.025 * std::sin(0.5 * s) + 0.01 * s * s);
    c.q.emplace_back(Eigen::AngleAxisd(0.5 * s, Eigen::Vector3d::UnitX()) *
                     Eigen::AngleAxisd(0.1 * s, Eigen::Vector3d::UnitY()));
  }
  return c;
}

}  // namespace

TEST(PathSpline, ProgressMapsOntoTheFirstMiddleAndLastPoint) {
  // eq_calc_desired, interpolated, T = 30 s, N = 100.
  EXPECT_DOUBLE_EQ(navigation::pathParameter(0.0, 30.0, 100), 0.0);
  EXPECT_DOUBLE_EQ(navigation::pathParameter(15.0, 30.0, 100), 49.5);
  EXPECT_DOUBLE_EQ(navigation::pathParameter(30.0, 30.0, 100), 99.0);
}

TEST(PathSpline, PassesThroughEveryPose) {
  const Curve c = curve(100);
  PathSpline s;
  ASSERT_TRUE(s.set(c.p.data(), c.q.data(), 100));
  for (int i = 0; i < 100; ++i) {
    const auto pose = s.at(i);
    EXPECT_LT((pose.position_m - c.p[i]).norm(), 1e-12) << i;
    EXPECT_LT(core::orientationError(pose.orientation, c.q[i]).norm(), 1e-12) << i;
  }
  EXPECT_LT((s.at(-3.0).position_m - c.p.front()).norm(), 1e-12);  // clamped
  EXPECT_LT((s.at(250.0).position_m - c.p.back()).norm(), 1e-12);
}

TEST(PathSpline, IsSmoothAcrossKnotsAndNearTheTruth) {
  const Curve c = curve(100);
  PathSpline s;
  ASSERT_TRUE(s.set(c.p.data(), c.q.data(), 100));
  // First and second differences just left and right of a knot agree: C².
  constexpr double h = 1e-4;
  for (int knot : {1, 37, 98}) {
    const auto y = [&](double u) { return s.at(u).position_m; };
    const Eigen::Vector3d d_left = (y(knot) - y(knot - h)) / h, d_right = (y(knot + h) - y(knot)) / h;
    const Eigen::Vector3d dd_left = (y(knot) - 2 * y(knot - h) + y(knot - 2 * h)) / (h * h);
    const Eigen::Vector3d dd_right = (y(knot + 2 * h) - 2 * y(knot + h) + y(knot)) / (h * h);
    EXPECT_LT((d_left - d_right).norm(), 1e-7) << knot;
    EXPECT_LT((dd_left - dd_right).norm(), 1e-4) << knot;
  }
  // Between knots it follows the underlying curve (a fine sampling of it) to well under a micrometre.
  const Curve fine = curve(991);
  for (int j = 0; j < 991; ++j) {
    const auto pose = s.at(j * 99.0 / 990.0);
    EXPECT_LT((pose.position_m - fine.p[j]).norm(), 1e-6) << j;
    EXPECT_LT(core::orientationError(pose.orientation, fine.q[j]).norm(), 1e-6) << j;
    EXPECT_NEAR(pose.orientation.norm(), 1.0, 1e-12);
  }
}

TEST(PathSpline, FewPointsAndBadCounts) {
  const Curve c = curve(2);
  PathSpline s;
  EXPECT_FALSE(s.set(c.p.data(), c.q.data(), 0));
  EXPECT_FALSE(s.set(c.p.data(), c.q.data(), PathSpline::kMaxPoints + 1));
  ASSERT_TRUE(s.set(c.p.data(), c.q.data(), 2));
  EXPECT_LT((s.at(0.5).position_m - 0.5 * (c.p[0] + c.p[1])).norm(), 1e-12);  // two points: a straight line
  ASSERT_TRUE(s.set(c.p.data(), c.q.data(), 1));
  EXPECT_LT((s.at(0.7).position_m - c.p[0]).norm(), 1e-12);
}
