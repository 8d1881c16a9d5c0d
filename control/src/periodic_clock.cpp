#include "sonopath/control/periodic_clock.hpp"

#include <cerrno>
#include <ctime>

namespace sonopath::control {

namespace {

constexpr std::int64_t kNsPerS = 1'000'000'000;

}  // namespace

std::int64_t monotonicNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

std::int64_t realtimeNowNs() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * kNsPerS + ts.tv_nsec;
}

void sleepUntilNs(std::int64_t deadline_ns) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(deadline_ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(deadline_ns % kNsPerS);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

CycleTiming PeriodicClock::start() noexcept {
  deadline_ns_ = last_start_ns_ = monotonicNowNs();
  return {0.0, last_start_ns_, 0};
}

CycleTiming PeriodicClock::next() noexcept {
  deadline_ns_ += period_ns_;
  sleepUntilNs(deadline_ns_);
  const std::int64_t now = monotonicNowNs();
  CycleTiming t;
  t.start_ns = now;
  t.lateness_ns = now - deadline_ns_;
  t.period_s = static_cast<double>(now - last_start_ns_) * 1e-9;
  if (t.lateness_ns > period_ns_) deadline_ns_ = now;  // overrun: a new schedule from here
  last_start_ns_ = now;
  return t;
}

}  // namespace sonopath::control
