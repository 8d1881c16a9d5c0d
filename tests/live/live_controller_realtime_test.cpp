// The 1 kHz callback of live mode allocates nothing, with new perception messages arriving as from a 30 Hz
// camera and through a wind-down (the malloc interposition of instrumentation/ counts this thread's calls).

#include <gtest/gtest.h>

#include "live_cycle_fixture.hpp"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"

using namespace sonopath;

TEST(LiveControllerRealtime, CallbackNeverAllocates) {
  test::LiveCycleFixture f(3.0);
  for (int k = 1; k <= 200; ++k) f.step(k * 1e-3);  // first-call set-up, if any, is allowed before
  bool finished = false;
  instrumentation::CountAllocations count;
  for (int k = 201; k <= 6000 && !finished; ++k) {
    if (k % 33 == 0) f.publish(k * 1e-3, control::monotonicNowNs());
    finished = f.step(k * 1e-3).finished;
    live::LiveCycleRecord r;
    while (f.ring.pop(r)) {
    }
  }
  EXPECT_EQ(count.count(), 0);
  EXPECT_TRUE(finished);  // the wind-down ran under the counter too
}
