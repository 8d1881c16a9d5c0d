#pragma once
// A span of time [start_s, end_s) on a run's clock: when a scripted person acts, when a fault is active.

namespace sonopath::core {

struct Interval {
  double start_s = 0, end_s = 0;
  bool contains(double t_s) const noexcept { return t_s >= start_s && t_s < end_s; }
};

}  // namespace sonopath::core
