#include "sonopath/core/so3.hpp"

#include <gtest/gtest.h>

#include <numbers>

using namespace sonopath::core;

TEST(So3, LogAndExpAreInverse) {
  const Eigen::Vector3d v(0.3, -1.2, 0.5);
  EXPECT_LT((rotationVector(quaternionFromRotationVector(v)) - v).norm(), 1e-12);
  const Eigen::Vector3d tiny(1e-14, 0, -2e-14);
  EXPECT_LT((rotationVector(quaternionFromRotationVector(tiny)) - tiny).norm(), 1e-20);
  EXPECT_NEAR(quaternionFromRotationVector(v).norm(), 1.0, 1e-15);
}

TEST(So3, ShorterWayRound) {
  // q and −q are the same rotation; the log takes the angle in [0, π].
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond minus_q(-q.coeffs());
  EXPECT_LT((rotationVector(minus_q) - Eigen::Vector3d(0, 0, 0.4)).norm(), 1e-12);
  const Eigen::Quaterniond big(Eigen::AngleAxisd(1.5 * std::numbers::pi, Eigen::Vector3d::UnitX()));
  EXPECT_LT((rotationVector(big) - Eigen::Vector3d(-0.5 * std::numbers::pi, 0, 0)).norm(), 1e-12);
}

TEST(So3, OrientationErrorIsInTheParentFrame) {
  const Eigen::Quaterniond b(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Vector3d e(0.1, -0.05, 0.2);
  const Eigen::Quaterniond a = quaternionFromRotationVector(e) * b;
  EXPECT_LT((orientationError(a, b) - e).norm(), 1e-12);
  EXPECT_LT(orientationError(b, b).norm(), 1e-15);
}
