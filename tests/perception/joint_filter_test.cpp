#include "sonopath/perception/joint_filter.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace sonopath::perception;

namespace {
Body bodyAt(const Eigen::Vector3d& p) {
  Body b;
  b.id = 1;
  b.joints_m.fill(p);
  return b;
}
}  // namespace

TEST(JointFilter, GainsAreKalatasSteadyState) {
  const JointFilter f(0.008, 0.5, 0.5);
  const auto [alpha, beta] = f.gains(1.0 / 30.0);
  // λ = 0.5·(1/30)²/0.008 = 0.0694; r = (4 + λ − √(8λ + λ²))/4; α = 1 − r²; β = 2(2 − α) − 4√(1 − α).
  const double lambda = 0.5 / 900.0 / 0.008;
  const double r = (4 + lambda - std::sqrt(8 * lambda + lambda * lambda)) / 4;
  EXPECT_NEAR(alpha, 1 - r * r, 1e-12);
  EXPECT_NEAR(beta, 2 * (2 - alpha) - 4 * std::sqrt(1 - alpha), 1e-12);
  EXPECT_GT(alpha, 0.2);
  EXPECT_LT(alpha, 0.6);
}

TEST(JointFilter, ReducesJitterOfAStillJoint) {
  JointFilter f(0.008, 0.5, 0.5);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0, 0.008);
  double raw2 = 0, filt2 = 0;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d noise(n(rng), n(rng), n(rng));
    const auto out = f.update(bodyAt(noise), 1'000'000 + i * 33'333);
    if (i < 30) continue;  // converged
    raw2 += noise.squaredNorm();
    filt2 += out.joints_m[3].squaredNorm();
  }
  EXPECT_LT(filt2, 0.35 * raw2);  // RMS below 0.6 of the raw jitter
}

TEST(JointFilter, FollowsConstantSpeedWithoutLag) {
  JointFilter f(0.008, 0.5, 0.5);
  Body out;
  for (int i = 0; i < 120; ++i) out = f.update(bodyAt({0.2 * i / 30.0, 0, 0}), 1'000'000 + i * 33'333);
  EXPECT_NEAR(out.joints_m[0].x(), 0.2 * 119 / 30.0, 1e-4);  // 0.2 m/s, no steady-state error
}

TEST(JointFilter, RestartsAfterAGapOrANewBody) {
  JointFilter f(0.008, 0.5, 0.5);
  f.update(bodyAt({0, 0, 0}), 0);
  f.update(bodyAt({0, 0, 0}), 33'333);
  EXPECT_EQ(f.updatesSinceReset(), 2);
  const auto jumped = f.update(bodyAt({1, 0, 0}), 2'000'000);  // 2 s gap > reset_s
  EXPECT_EQ(jumped.joints_m[0].x(), 1.0);
  EXPECT_EQ(f.updatesSinceReset(), 1);
  auto other = bodyAt({2, 0, 0});
  other.id = 9;
  EXPECT_EQ(f.update(other, 2'033'333).joints_m[0].x(), 2.0);
}
