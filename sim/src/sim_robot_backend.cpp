#include "sonopath/sim/sim_robot_backend.hpp"

#include <cmath>

#include "sonopath/control/periodic_clock.hpp"

namespace sonopath::sim {

SimRobotBackend::SimRobotBackend(ScanWorld& world, ClosedLoopScenario scenario,
                                 const control::RobotModel& model, const core::JointVector& q0)
    : world_(world), script_(std::move(scenario)), model_data_(model) {
  script_.at(0.0, world_, people_, disturbance_);
  world_.reset(q0, people_);
  WorldSnapshot& s = snapshots_.writeSlot();
  s.time_s = 0.0;
  s.realtime_ns = control::realtimeNowNs();
  s.q = q0;
  s.people = people_;
  snapshots_.publish();
}

control::BackendResult SimRobotBackend::control(control::TorqueCallback& callback) {
  control::BackendResult r;
  const double dt = world_.timestep();
  control::PeriodicClock clock(static_cast<std::int64_t>(std::llround(dt * 1e9)));
  control::CycleTiming timing = clock.start();
  for (long k = 0;; ++k) {
    const double t = static_cast<double>(k) * dt;
    script_.at(t, world_, people_, disturbance_);
    const control::RobotState state = world_.robotState(t);
    const control::TorqueCommand cmd = callback(state, timing);
    ++r.cycles;
    if (cmd.finished) return r;
    if (!model_data_.compute(state.q, state.dq, terms_)) {
      r.status = control::BackendStatus::kCommunicationError;
      r.message = "the simulated robot's model failed at this state (gravity not computed)";
      return r;
    }
    world_.step(cmd.tau_Nm + terms_.gravity, people_, disturbance_);
    time_s_.store(t + dt, std::memory_order_relaxed);
    WorldSnapshot& s = snapshots_.writeSlot();
    s.time_s = t + dt;
    s.realtime_ns = control::realtimeNowNs();
    s.q = world_.jointPositions();
    s.people = people_;
    snapshots_.publish();
    timing = clock.next();
  }
}

}  // namespace sonopath::sim
