#include "sonopath/navigation/weighting_factors.hpp"

#include <gtest/gtest.h>

using namespace sonopath::navigation;

TEST(WeightingFactors, BasisFunction) {
  EXPECT_DOUBLE_EQ(basis(0.0), 1.0);
  EXPECT_DOUBLE_EQ(basis(1.0), 0.5);
  EXPECT_DOUBLE_EQ(basis(2.0), 1.0 / 65.0);
  EXPECT_DOUBLE_EQ(basis(-0.3), 1.0);
}

TEST(WeightingFactors, HandFactor) {
  const WeightingParams p;
  EXPECT_NEAR(handFactor(0.1, p), 1.0 / (1.0 + std::pow(0.5, 6)), 1e-12);  // 0.985
  EXPECT_DOUBLE_EQ(handFactor(0.2, p), 0.5);
  EXPECT_NEAR(handFactor(0.3, p), 1.0 / (1.0 + std::pow(1.5, 6)), 1e-12);  // 0.081
  EXPECT_GE(handFactor(0.1587, p), 0.8);  // a_ht = 0.8 ⇔ within 0.2·0.25^(1/6) = 0.1587 m
  EXPECT_LT(handFactor(0.1588, p), 0.8);
}

TEST(WeightingFactors, PositionFactor) {
  const WeightingParams p;
  EXPECT_DOUBLE_EQ(positionFactor({0.04, 0, 0}, p), 1.0);  // centre of the region
  EXPECT_NEAR(positionFactor({0.04, 0.055, 0}, p), 1.0 / (1.0 + std::pow(0.055 / 0.15, 6)), 1e-12);
  EXPECT_DOUBLE_EQ(positionFactor({0.10, 0, 0}, p), 0.5);   // at x_top
  EXPECT_DOUBLE_EQ(positionFactor({-0.02, 0, 0}, p), 0.5);  // at x_bottom
  EXPECT_LT(positionFactor({0.04, 0.3, 0}, p), 0.02);       // far from the neck
  EXPECT_LT(positionFactor({0.0, 0.055, 0}, p), 0.92);      // the a_p > a_pt band ends near 0 and 0.08 m …
  EXPECT_LT(positionFactor({-0.002, 0.045, 0}, p), 0.9);
  EXPECT_GT(positionFactor({0.01, 0.055, 0}, p), 0.98);  // … the trajectory's ends keep a margin
  EXPECT_GT(positionFactor({0.07, 0.055, 0}, p), 0.98);
}

TEST(WeightingFactors, ForceFactor) {
  const WeightingParams p;
  EXPECT_DOUBLE_EQ(forceFactor(0.0, p), 0.0);
  EXPECT_NEAR(forceFactor(10.0, p), 1.0 - 1.0 / (1.0 + std::pow(0.8, 6)), 1e-12);  // 0.208
  EXPECT_DOUBLE_EQ(forceFactor(12.5, p), 0.5);
  EXPECT_NEAR(forceFactor(20.0, p), 1.0 - 1.0 / (1.0 + std::pow(1.6, 6)), 1e-12);  // 0.944
  EXPECT_DOUBLE_EQ(forceFactor(-3.0, p), 0.0);  // pulling away is no contact
}
