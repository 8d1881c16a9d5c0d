#include "sonopath/navigation/minimum_jerk.hpp"

#include <gtest/gtest.h>

using sonopath::navigation::minimumJerkPhase;

TEST(MinimumJerk, EndsAtRest) {
  constexpr double kT = 8.0;  // T_rec of table task2_params
  const auto start = minimumJerkPhase(0.0, kT), end = minimumJerkPhase(kT, kT);
  EXPECT_DOUBLE_EQ(start.phi, 0.0);
  EXPECT_DOUBLE_EQ(end.phi, 1.0);
  EXPECT_DOUBLE_EQ(start.dphi, 0.0);
  EXPECT_DOUBLE_EQ(end.dphi, 0.0);
  EXPECT_DOUBLE_EQ(start.ddphi, 0.0);
  EXPECT_DOUBLE_EQ(end.ddphi, 0.0);
  // Just inside the ends the derivatives are already tiny: the profile is smooth there.
  EXPECT_NEAR(minimumJerkPhase(1e-6, kT).dphi, 0.0, 1e-12);
  EXPECT_NEAR(minimumJerkPhase(kT - 1e-6, kT).ddphi, 0.0, 1e-6);
  EXPECT_DOUBLE_EQ(minimumJerkPhase(-1.0, kT).phi, 0.0);
  EXPECT_DOUBLE_EQ(minimumJerkPhase(9.0, kT).phi, 1.0);
}

TEST(MinimumJerk, HandComputedMidpointAndPeakSpeed) {
  constexpr double kT = 8.0;
  const auto mid = minimumJerkPhase(4.0, kT);
  EXPECT_DOUBLE_EQ(mid.phi, 0.5);              // 10/8 − 15/16 + 6/32
  EXPECT_DOUBLE_EQ(mid.dphi, 30.0 / 16 / kT);  // peak speed 1.875/T
  EXPECT_NEAR(mid.ddphi, 0.0, 1e-15);
  EXPECT_NEAR(minimumJerkPhase(2.0, kT).phi, 10.0 / 64 - 15.0 / 256 + 6.0 / 1024, 1e-15);
}

TEST(MinimumJerk, DerivativesMatchFiniteDifferences) {
  constexpr double kT = 8.0, kH = 1e-5;
  for (double t = 0.3; t < kT; t += 0.7) {
    const auto p = minimumJerkPhase(t, kT);
    EXPECT_NEAR(p.dphi, (minimumJerkPhase(t + kH, kT).phi - minimumJerkPhase(t - kH, kT).phi) / (2 * kH),
                1e-8);
    EXPECT_NEAR(p.ddphi, (minimumJerkPhase(t + kH, kT).dphi - minimumJerkPhase(t - kH, kT).dphi) / (2 * kH),
                1e-7);
  }
}
