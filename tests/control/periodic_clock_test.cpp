#include "sonopath/control/periodic_clock.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

using namespace sonopath;

// Only lower bounds, which a sleep guarantees however loaded the machine: a cycle never starts before its
// deadline, and a cycle that starts a whole period late begins a new schedule instead of a burst of
// back-to-back cycles catching up with the old one.
TEST(PeriodicClock, AnOverrunStartsANewScheduleRatherThanABurst) {
  constexpr std::int64_t kPeriodNs = 1'000'000;
  control::PeriodicClock clock(kPeriodNs);
  const control::CycleTiming first = clock.start();
  EXPECT_EQ(first.lateness_ns, 0);
  EXPECT_EQ(first.period_s, 0.0);

  const control::CycleTiming on_time = clock.next();
  EXPECT_GE(on_time.start_ns, first.start_ns + kPeriodNs);  // not before its deadline
  EXPECT_GE(on_time.lateness_ns, 0);

  std::this_thread::sleep_for(std::chrono::microseconds(5500));  // the cycle's work overruns 5.5 periods
  const control::CycleTiming late = clock.next();
  // Its deadline was one period after on_time's; it started ≥ 5.5 periods after on_time did.
  EXPECT_GE(late.lateness_ns, 4'500'000);
  EXPECT_GE(late.period_s, 5.5e-3);

  // The next deadline is one period after the late start, so that cycle sleeps a whole period, where the
  // old schedule (deadlines long past) would have returned at once, again and again.
  const control::CycleTiming after = clock.next();
  EXPECT_EQ(after.start_ns - after.lateness_ns, late.start_ns + kPeriodNs);  // its deadline
  EXPECT_GE(after.period_s, 1e-3);
  EXPECT_GE(after.lateness_ns, 0);
}
