#include "sonopath/core/so3.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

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

// Against Eigen's own AngleAxis over random axes and angles in [0, π): exp builds the rotation Eigen builds,
// log recovers Eigen's axis times angle, and skew(v) w is v × w.
TEST(So3, AgreesWithEigensAngleAxis) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> angle(0.0, 0.999 * std::numbers::pi), c(-1.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d axis = Eigen::Vector3d(c(rng), c(rng), c(rng)).normalized();
    const double theta = angle(rng);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(theta, axis).toRotationMatrix();
    EXPECT_LT((quaternionFromRotationVector(theta * axis).toRotationMatrix() - expected).norm(), 1e-12);
    const Eigen::AngleAxisd back{Eigen::Quaterniond(expected)};
    EXPECT_LT((rotationVector(Eigen::Quaterniond(expected)) - back.angle() * back.axis()).norm(), 1e-9);
    const Eigen::Vector3d w(c(rng), c(rng), c(rng));
    EXPECT_LT((skew(axis) * w - axis.cross(w)).norm(), 1e-15);
  }
  // The error between two orientations is the rotation vector of a·b⁻¹, as AngleAxis reads it.
  const Eigen::Quaterniond a(Eigen::AngleAxisd(1.1, Eigen::Vector3d(0, 1, 1).normalized()));
  const Eigen::Quaterniond b(Eigen::AngleAxisd(-0.4, Eigen::Vector3d(1, 0, 2).normalized()));
  const Eigen::AngleAxisd d(a * b.inverse());
  EXPECT_LT((orientationError(a, b) - d.angle() * d.axis()).norm(), 1e-12);
}
