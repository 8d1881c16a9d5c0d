#include "sonopath/navigation/offset_blend.hpp"

#include <gtest/gtest.h>

using sonopath::navigation::OffsetBlend;
using V = sonopath::core::Vector6d;

TEST(OffsetBlend, StartsWithTheGivenDerivativesAndEndsAtRest) {
  V e, de, dde;
  e << 0.05, -0.02, 0.01, 0.1, 0.0, -0.2;
  de << 0.1, 0.0, -0.3, 0.0, 0.5, 0.0;
  dde << 1.0, -2.0, 0.0, 0.0, 0.0, 3.0;
  OffsetBlend b;
  b.start(10.0, e, de, dde, 0.5);
  constexpr double h = 1e-5;
  const auto d1 = [&](double t) -> V { return (b.at(t + h) - b.at(t - h)) / (2 * h); };
  const auto d2 = [&](double t) -> V { return (b.at(t + h) - 2 * b.at(t) + b.at(t - h)) / (h * h); };
  EXPECT_LT((b.at(10.0) - e).norm(), 1e-15);
  EXPECT_LT((d1(10.0) - de).norm(), 1e-8);
  EXPECT_LT((d2(10.0) - dde).norm(), 1e-3);
  // Just before the end the offset and its derivatives have reached zero (quintic, C² into the zero tail).
  EXPECT_LT(b.at(10.5 - 1e-4).norm(), 1e-10);
  EXPECT_LT(d1(10.5 - 2 * h).norm(), 1e-6);
  EXPECT_LT(d2(10.5 - 3 * h).norm(), 1e-2);
  EXPECT_TRUE(b.at(10.5).isZero());
  EXPECT_TRUE(b.at(11.0).isZero());
  EXPECT_NEAR(b.remaining(10.2), 0.3, 1e-12);
  EXPECT_EQ(b.remaining(10.5), 0.0);
  EXPECT_EQ(b.remaining(11.0), 0.0);
}

TEST(OffsetBlend, APureOffsetDecaysMonotonically) {
  // From rest, the decay is the minimum-jerk profile: never overshoots zero, never grows.
  V e = V::Zero();
  e[0] = 0.04;
  OffsetBlend b;
  b.start(0.0, e, V::Zero(), V::Zero(), 0.5);
  double last = 0.04;
  for (double t = 0.0; t <= 0.5; t += 0.001) {
    const double v = b.at(t)[0];
    EXPECT_LE(v, last + 1e-15);
    EXPECT_GE(v, 0.0);
    last = v;
  }
  EXPECT_NEAR(b.at(0.25)[0], 0.02, 1e-12);  // half way at half time
}

// A blend never started is zero at any time, before its (zero) start too: the first navigation step samples
// t − 1 ms.
TEST(OffsetBlend, NeverStartedIsZeroEverywhere) {
  const OffsetBlend blend;
  for (const double t : {-1.0, -1e-3, 0.0, 1e-3, 5.0}) EXPECT_TRUE(blend.at(t).isZero(0.0)) << t;
}
