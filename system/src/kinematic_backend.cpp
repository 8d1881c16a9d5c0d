#include "sonopath/system/kinematic_backend.hpp"

#include <cmath>

#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/control/pseudo_inverse.hpp"
#include "sonopath/core/so3.hpp"

namespace sonopath::system {

KinematicBackend::KinematicBackend(const control::RobotModel& model, const core::JointVector& q0,
                                   const ControlCycle& cycle, double period_s)
    : data_(model), cycle_(cycle), period_s_(period_s) {
  state_.q = q0;
}

void KinematicBackend::follow(const core::PoseReference& d) noexcept {
  if (!data_.compute(state_.q, core::JointVector::Zero(), terms_)) return;
  core::Vector6d v = d.velocity;  // ẋ_d plus the whole error in one period
  v.head<3>() += (d.position_m - terms_.tcp_position_m) / period_s_;
  v.tail<3>() += core::orientationError(d.orientation, terms_.tcp_orientation) / period_s_;
  const control::PseudoInverse pinv = control::dampedPseudoInverse(terms_.jacobian, 0.02, 0.05);
  state_.dq = pinv.matrix * v;
  state_.q += period_s_ * state_.dq;
}

control::BackendResult KinematicBackend::control(control::TorqueCallback& callback) {
  control::BackendResult r;
  control::PeriodicClock clock(static_cast<std::int64_t>(std::llround(period_s_ * 1e9)));
  control::CycleTiming timing = clock.start();
  for (;;) {
    const control::TorqueCommand cmd = callback(state_, timing);
    ++r.cycles;
    if (cmd.finished) {
      state_.dq.setZero();
      return r;
    }
    if (cycle_.stopReason() == control::StopReason::kNone)
      follow(cycle_.output().navigation.desired);
    else
      state_.dq.setZero();  // a stopped controller: the arm brakes where it is
    state_.time_s += period_s_;
    time_s_.store(state_.time_s, std::memory_order_relaxed);
    timing = clock.next();
  }
}

}  // namespace sonopath::system
