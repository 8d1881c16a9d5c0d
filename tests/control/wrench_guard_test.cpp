#include "sonopath/control/wrench_guard.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace sonopath;
using control::WrenchGuard;

namespace {

core::Vector6d force(double x_N) {
  core::Vector6d w = core::Vector6d::Zero();
  w[0] = x_N;
  return w;
}

}  // namespace

TEST(WrenchGuard, PlausibleSamplesPassUnchanged) {
  WrenchGuard guard{control::SafetyLimits{}};
  core::Vector6d out;
  EXPECT_EQ(guard.filter(force(12.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, force(12.0));
  core::Vector6d torque = core::Vector6d::Zero();
  torque[4] = 3.9;
  EXPECT_EQ(guard.filter(torque, out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, torque);
}

// A dropped packet and a spike are bridged by the last plausible sample for hold_cycles cycles; a longer run
// is passed on as it is (the controller then stops), and a plausible sample ends the hold.
TEST(WrenchGuard, HoldsImplausibleSamplesForHoldCyclesOnly) {
  control::SafetyLimits limits;
  limits.wrench_hold_cycles = 3;
  WrenchGuard guard(limits);
  core::Vector6d out;
  EXPECT_EQ(guard.filter(force(10.0), out), WrenchGuard::Status::kPassed);
  const core::Vector6d nan = core::Vector6d::Constant(std::numeric_limits<double>::quiet_NaN());
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(guard.filter(k == 1 ? force(80.0) : nan, out), WrenchGuard::Status::kHeld) << k;
    EXPECT_EQ(out, force(10.0)) << k;
  }
  EXPECT_EQ(guard.filter(force(80.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, force(80.0));
  EXPECT_EQ(guard.filter(nan, out), WrenchGuard::Status::kPassed);
  EXPECT_FALSE(out.allFinite());
  EXPECT_EQ(guard.filter(force(11.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(guard.filter(nan, out), WrenchGuard::Status::kHeld);  // a fresh run is bridged again
  EXPECT_EQ(out, force(11.0));
}

// A force that climbs through the limit a little each cycle is a real one: no hold, so the safety layer stops
// on the first sample over the limit. A jump over the limit from there is still a spike.
TEST(WrenchGuard, AForceClimbingThroughTheLimitIsPassedAtOnce) {
  const control::SafetyLimits limits;  // 30 N, 5 N spike step
  WrenchGuard guard(limits);
  core::Vector6d out;
  for (double f = 28.0; f < 31.0; f += 0.4) {
    EXPECT_EQ(guard.filter(force(f), out), WrenchGuard::Status::kPassed) << f;
    EXPECT_EQ(out, force(f));
  }
  EXPECT_EQ(guard.filter(force(40.0), out), WrenchGuard::Status::kHeld);
  EXPECT_NEAR(out[0], 30.8, 1e-9);  // the last plausible sample, itself over the limit
  core::Vector6d twist = core::Vector6d::Zero();
  twist[5] = limits.max_torque_Nm + 0.1;
  guard.reset();
  EXPECT_EQ(guard.filter(core::Vector6d::Zero(), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(guard.filter(twist, out), WrenchGuard::Status::kHeld);  // 4.1 N·m in one cycle
}

TEST(WrenchGuard, ZeroHoldCyclesPassesEverything) {
  control::SafetyLimits limits;
  limits.wrench_hold_cycles = 0;
  WrenchGuard guard(limits);
  core::Vector6d out;
  EXPECT_EQ(guard.filter(force(31.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, force(31.0));
}

// Campaign --seed 1, episode 33: a 2-cycle +20 N spike on a 10-N contact whose first sample read 29.9 N, just
// under the 30-N limit. Judged against that sample the second (30.06 N) was a 0.16-N climb and stopped the
// arm; judged against the confirmed 10 N it is a spike, held at 10 N, and the contact goes on.
TEST(WrenchGuard, ASpikeWhoseFirstSampleIsUnderTheLimitIsStillASpike) {
  WrenchGuard guard{control::SafetyLimits{}};  // 30 N, 5 N spike step
  core::Vector6d out;
  for (int k = 0; k < 5; ++k) EXPECT_EQ(guard.filter(force(10.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(guard.filter(force(29.9), out), WrenchGuard::Status::kPassed);  // under the limit: used
  EXPECT_EQ(out, force(29.9));
  EXPECT_EQ(guard.filter(force(30.06), out), WrenchGuard::Status::kHeld);
  EXPECT_EQ(out, force(10.0));  // the confirmed sample, not the jump
  EXPECT_EQ(guard.filter(force(10.1), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, force(10.1));
  // A step under the limit that stays is confirmed by its second sample and is then the reference: a climb
  // from there through the limit is passed at once.
  EXPECT_EQ(guard.filter(force(27.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(guard.filter(force(27.5), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(guard.filter(force(31.0), out), WrenchGuard::Status::kPassed);
  EXPECT_EQ(out, force(31.0));
}
