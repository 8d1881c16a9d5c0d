#include "sonopath/live/live_controller.hpp"

#include <gtest/gtest.h>

#include "live_cycle_fixture.hpp"
#include "sonopath/control/periodic_clock.hpp"

using namespace sonopath;
using test::LiveCycleFixture;

namespace {

constexpr double kDt = 1e-3;

}  // namespace

// Every cycle leaves a record; the cycle on which a new message becomes visible carries its age since the
// capture, and the others none.
TEST(LiveController, RecordsEachCycleAndTheAgeOfANewReference) {
  LiveCycleFixture f(10.0);
  f.publish(0.0, control::monotonicNowNs() - 40'000'000);  // captured 40 ms ago
  f.step(kDt);
  f.step(2 * kDt);
  live::LiveCycleRecord r;
  ASSERT_TRUE(f.ring.pop(r));
  ASSERT_TRUE(r.frame_to_reference_ms.has_value());
  EXPECT_GE(*r.frame_to_reference_ms, 40.0);
  EXPECT_LT(*r.frame_to_reference_ms, 40.0 + 60'000.0);  // the same clock, not another epoch
  EXPECT_GE(r.compute_ns, r.read_ns);
  EXPECT_DOUBLE_EQ(r.log.t_s, kDt);
  ASSERT_TRUE(f.ring.pop(r));
  EXPECT_FALSE(r.frame_to_reference_ms.has_value());  // nothing new on the second cycle
  EXPECT_FALSE(f.ring.pop(r));
}

// Ctrl-C: the messages are no longer taken, the reference goes stale (0.5 s), waiting mode holds the arm, and
// once it has rested 0.1 s the callback finishes — while perception keeps publishing.
TEST(LiveController, InterruptBringsTheArmToRestBeforeFinishing) {
  LiveCycleFixture f(100.0);
  double finished_at = -1.0;
  navigation::Mode mode_at_1s = navigation::Mode::kWaiting;
  for (int k = 1; k <= 5000 && finished_at < 0.0; ++k) {
    const double t = k * kDt;
    if (k % 33 == 1) f.publish(t, control::monotonicNowNs());
    if (k == 1000) {
      mode_at_1s = f.cycle->output().navigation.mode;
      f.interrupts = 1;
    }
    if (f.step(t).finished) finished_at = t;
  }
  EXPECT_NE(mode_at_1s, navigation::Mode::kWaiting);  // it had a reference to leave
  ASSERT_GT(finished_at, 0.0) << "never finished";
  EXPECT_EQ(f.cycle->output().navigation.mode, navigation::Mode::kWaiting);
  EXPECT_GE(finished_at, 1.0 + 0.5);        // not before the reference went stale …
  EXPECT_LE(finished_at, 1.0 + 0.5 + 0.2);  // … and rested
  EXPECT_TRUE(f.controller->interrupted());
  EXPECT_DOUBLE_EQ(f.controller->stopRequestedAtS().value(), 1.0);
}

// The end of the run's duration, or a failed worker (abort), winds down the same way.
TEST(LiveController, DurationAndAbortEndTheRunTheSameWay) {
  for (const bool by_abort : {false, true}) {
    LiveCycleFixture f(by_abort ? 100.0 : 0.8);
    double finished_at = -1.0;
    for (int k = 1; k <= 5000 && finished_at < 0.0; ++k) {
      const double t = k * kDt;
      if (k % 33 == 1) f.publish(t, control::monotonicNowNs());
      if (by_abort && k == 800) f.abort = true;
      if (f.step(t).finished) finished_at = t;
    }
    EXPECT_GE(finished_at, 0.8 + 0.5) << by_abort;
    EXPECT_LE(finished_at, 0.8 + 0.5 + 0.2) << by_abort;
    EXPECT_FALSE(f.controller->interrupted());
  }
}

// A full ring (the logger fell behind) costs records, counted, never a blocked cycle.
TEST(LiveController, FullRingDropsAndCounts) {
  LiveCycleFixture f(10.0, 8);
  for (int k = 1; k <= 20; ++k) f.step(k * kDt);
  EXPECT_EQ(f.controller->droppedRecords(), 12);
}
