#include "sonopath/core/quantile_sketch.hpp"

#include <gtest/gtest.h>

#include <random>

#include "sonopath/core/quantile.hpp"

using sonopath::core::QuantileSketch;

// The oracle is core::quantile on every value kept: a log-normal spread over five decades (a control period's
// jitter and its rare long stalls), each quantile within the sketch's relative resolution of the exact one.
TEST(QuantileSketch, AgreesWithTheExactQuantileWithinItsResolution) {
  std::mt19937_64 rng(7);
  std::lognormal_distribution<double> spread(std::log(1000.0), 1.5);
  QuantileSketch sketch(1e-3, 1e8, 1e-3);
  std::vector<double> all;
  for (int i = 0; i < 200000; ++i) {
    const double v = spread(rng);
    sketch.add(v);
    all.push_back(v);
  }
  for (const double q : {0.0, 0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) {
    const double exact = sonopath::core::quantile(all, q);
    EXPECT_NEAR(sketch.quantile(q), exact, 1e-3 * exact) << q;
  }
  EXPECT_EQ(sketch.max(), sonopath::core::quantile(all, 1.0));
  EXPECT_EQ(sketch.count(), all.size());
}

// Equal values come back exactly (a steady 1-ms period is 1000 µs, not 999.7), and the rank rule is
// core::quantile's: the upper median of an even count.
TEST(QuantileSketch, EqualValuesAndTheRankRuleAreExact) {
  QuantileSketch sketch;
  EXPECT_EQ(sketch.quantile(0.5), 0.0);  // empty
  for (int i = 0; i < 99; ++i) sketch.add(1000.0);
  sketch.add(5000.0);
  EXPECT_DOUBLE_EQ(sketch.quantile(0.5), 1000.0);
  EXPECT_DOUBLE_EQ(sketch.quantile(0.98), 1000.0);
  EXPECT_DOUBLE_EQ(sketch.quantile(0.99), 5000.0);  // rank 99 of 100
  QuantileSketch two;
  two.add(1.0);
  two.add(2.0);
  EXPECT_DOUBLE_EQ(two.quantile(0.5), sonopath::core::quantile({1.0, 2.0}, 0.5));
}

// Out of range: zeros and negatives share the first bin, values beyond the top the last; the maximum stays
// exact, and no quantile exceeds it.
TEST(QuantileSketch, ValuesOutsideItsRangeAreKeptAtItsEnds) {
  QuantileSketch sketch(1.0, 100.0, 1e-2);
  sketch.add(0.0);
  sketch.add(-3.0);
  sketch.add(1e6);
  EXPECT_DOUBLE_EQ(sketch.quantile(0.0), -1.5);  // the first bin's mean
  EXPECT_DOUBLE_EQ(sketch.quantile(1.0), 1e6);
  EXPECT_DOUBLE_EQ(sketch.max(), 1e6);
  EXPECT_THROW(QuantileSketch(0.0, 1.0, 1e-3), std::invalid_argument);
}
