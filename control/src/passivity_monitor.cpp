#include "sonopath/control/passivity_monitor.hpp"

#include <algorithm>

namespace sonopath::control {

double passivityStorageJ(const PassivitySample& s) noexcept {
  return 0.5 * s.error_rate.dot(s.inertia.cwiseProduct(s.error_rate)) +
         0.5 * s.error.dot(s.stiffness.cwiseProduct(s.error)) + s.tank_J;
}

void PassivityMonitor::observe(double time_s, const PassivitySample& sample) noexcept {
  // V = S − W: passive is V never above its start; the rise is V above its lowest earlier value.
  const double v = passivityStorageJ(sample) - sample.environment_work_J;
  if (!running_) {
    running_ = true;
    start_J_ = lowest_J_ = v;
  }
  const double margin = start_J_ - v;
  margin_J_ = std::min(margin_J_, margin);
  lowest_J_ = std::min(lowest_J_, v);
  max_rise_J_ = std::max(max_rise_J_, v - lowest_J_);
  if (margin < -tolerance_J_) {
    ++negative_cycles_;
    if (!first_negative_s_) first_negative_s_ = time_s;
  }
}

}  // namespace sonopath::control
