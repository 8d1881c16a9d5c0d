#pragma once
// Absolute deadlines on CLOCK_MONOTONIC (clock_nanosleep with TIMER_ABSTIME): a period's error does not
// accumulate into the next one. A cycle that starts more than one period late moves the schedule to now
// instead of running the missed cycles back to back. noexcept and allocation-free.

#include <cstdint>

#include "sonopath/control/robot_backend.hpp"

namespace sonopath::control {

std::int64_t monotonicNowNs() noexcept;
// CLOCK_REALTIME, ns since the epoch: the clock of stamps that cross machines (as ROS 2 header stamps).
std::int64_t realtimeNowNs() noexcept;
// Sleeps until `deadline_ns` on CLOCK_MONOTONIC (returns at once if it has passed).
void sleepUntilNs(std::int64_t deadline_ns) noexcept;

class PeriodicClock {
 public:
  explicit PeriodicClock(std::int64_t period_ns) noexcept : period_ns_(period_ns) {}

  // The first cycle starts now.
  CycleTiming start() noexcept;
  // Sleeps until the next deadline and returns that cycle's timing.
  CycleTiming next() noexcept;
  std::int64_t periodNs() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t deadline_ns_ = 0, last_start_ns_ = 0;
};

}  // namespace sonopath::control
