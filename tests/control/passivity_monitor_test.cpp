#include "sonopath/control/passivity_monitor.hpp"

#include <gtest/gtest.h>

using namespace sonopath;
using control::PassivityMonitor;
using control::PassivitySample;

namespace {

// A 1-D spring-mass along x with unit inertia: S = ½ v² + ½ k x² + T.
PassivitySample sample(double x, double v, double k, double tank_J, double work_J) {
  PassivitySample s;
  s.error[0] = x;
  s.error_rate[0] = v;
  s.inertia.setOnes();
  s.stiffness[0] = k;
  s.tank_J = tank_J;
  s.environment_work_J = work_J;
  return s;
}

}  // namespace

TEST(PassivityMonitor, StorageIsTheKineticAndSpringEnergyPlusTheTank) {
  EXPECT_DOUBLE_EQ(control::passivityStorageJ(sample(0.1, 2.0, 100.0, 0.5, 0.0)), 2.0 + 0.5 + 0.5);
}

// Energy the environment put in may be stored; energy that appears without it is a negative margin.
TEST(PassivityMonitor, StorageBeyondTheWorkPutInIsANegativeMargin) {
  PassivityMonitor m(1e-6);
  m.observe(0.0, sample(0.0, 0.0, 100.0, 1.0, 0.0));
  m.observe(0.001, sample(0.1, 0.0, 100.0, 1.0, 0.5));  // the push's 0.5 J is in the spring
  EXPECT_DOUBLE_EQ(m.marginJ(), 0.0);
  m.observe(0.002, sample(0.1, 0.0, 100.0, 0.9, 0.5));  // the tank spent 0.1 J: a surplus
  EXPECT_NEAR(m.marginJ(), 0.0, 1e-12);
  EXPECT_EQ(m.negativeCycles(), 0);
  m.observe(0.003, sample(0.1, 0.0, 100.0, 1.3, 0.5));  // 0.4 J from nowhere, 0.3 J beyond the start
  EXPECT_NEAR(m.marginJ(), -0.3, 1e-12);
  EXPECT_EQ(m.negativeCycles(), 1);
  ASSERT_TRUE(m.firstNegativeS());
  EXPECT_DOUBLE_EQ(*m.firstNegativeS(), 0.003);
}

// Losses accumulate as margin, so the rise over any interval is reported too: a system that dissipated
// first and then created energy has a margin ≥ 0 from its start but a rise.
TEST(PassivityMonitor, ARiseAfterALossShowsInTheRiseNotTheMargin) {
  PassivityMonitor m;
  m.observe(0.0, sample(0.0, 1.0, 0.0, 1.0, 0.0));  // 0.5 J of motion
  m.observe(1.0, sample(0.0, 0.0, 0.0, 1.0, 0.0));  // damped away
  m.observe(2.0, sample(0.0, 0.6, 0.0, 1.0, 0.0));  // 0.18 J from nowhere
  EXPECT_DOUBLE_EQ(m.marginJ(), 0.0);
  EXPECT_NEAR(m.maxRiseJ(), 0.18, 1e-12);
  EXPECT_EQ(m.negativeCycles(), 0);
}

// A stop hands the arm to a passive law the monitor does not model: the balance starts again when the
// impedance law resumes, from what it finds.
TEST(PassivityMonitor, AStopRestartsTheBalance) {
  PassivityMonitor m;
  m.observe(0.0, sample(0.0, 0.0, 0.0, 1.0, 0.0));
  m.pause();
  m.observe(1.0, sample(0.0, 1.0, 0.0, 0.5, 0.0));  // the law resumes with the arm moving, a poorer tank
  m.observe(1.001, sample(0.0, 1.0, 0.0, 0.5, 0.0));
  EXPECT_DOUBLE_EQ(m.marginJ(), 0.0);
  m.observe(1.002, sample(0.0, 1.0, 0.0, 0.6, 0.0));
  EXPECT_NEAR(m.marginJ(), -0.1, 1e-12);
}

TEST(PassivityMonitor, WithinTheToleranceIsNotCounted) {
  PassivityMonitor m(1e-6);
  m.observe(0.0, sample(0.0, 0.0, 0.0, 1.0, 0.0));
  m.observe(0.001, sample(0.0, 0.0, 0.0, 1.0 + 5e-7, 0.0));
  EXPECT_EQ(m.negativeCycles(), 0);
  EXPECT_NEAR(m.marginJ(), -5e-7, 1e-15);
}
