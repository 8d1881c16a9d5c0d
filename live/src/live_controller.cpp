#include "sonopath/live/live_controller.hpp"

#include "sonopath/control/periodic_clock.hpp"

namespace sonopath::live {

LiveController::LiveController(system::ControlCycle& cycle, control::SpscRing<LiveCycleRecord>& log,
                               double duration_s, const std::atomic<int>& interrupts,
                               const std::atomic<bool>& abort, const system::TruthAnnotator* truth,
                               const WindDown& wind_down)
    : cycle_(cycle),
      log_(log),
      duration_s_(duration_s),
      interrupts_(interrupts),
      abort_(abort),
      truth_(truth),
      wind_down_(wind_down) {}

control::TorqueCommand LiveController::operator()(const control::RobotState& state,
                                                  const control::CycleTiming& timing) noexcept {
  const std::int64_t entry_ns = control::monotonicNowNs();
  robot_zero_realtime_end_s_ = 1e-9 * static_cast<double>(control::realtimeNowNs()) - state.time_s;
  if (!robot_zero_realtime_s_) robot_zero_realtime_s_ = robot_zero_realtime_end_s_;
  if (!stop_at_s_) {
    const bool interrupt = interrupts_.load(std::memory_order_relaxed) > 0;
    if (interrupt || abort_.load(std::memory_order_relaxed) || state.time_s >= duration_s_) {
      stop_at_s_ = state.time_s;
      interrupted_ = interrupt;
    }
  }
  bool fresh = false;
  const navigation::TrajectoryUpdate* newest = cycle_.buffer().readLatest(&fresh);
  const std::int64_t read_end_ns = control::monotonicNowNs();
  // Winding down: the messages are left unread by navigation, so the reference goes stale.
  const bool take = fresh && !stop_at_s_;
  const control::StopReason stop = cycle_.step(state, take ? newest : nullptr);
  const system::CycleOutput& out = cycle_.output();

  control::RobotState& published = states_.writeSlot();
  published = state;
  states_.publish();
  system::ControlStatus& st = status_.writeSlot();
  st.time_s = state.time_s;
  st.mode = out.navigation.mode;
  st.a_h = out.navigation.a_h, st.a_p = out.navigation.a_p, st.a_f = out.navigation.a_f;
  st.progress_s = out.navigation.progress_s;
  st.progress_complete = out.navigation.progress_complete;
  st.trajectory_available = out.navigation.trajectory_available;
  st.stopped = stop != control::StopReason::kNone;
  st.stop_reason = stop;
  status_.publish();

  record_.log = system::cycleLog(state, out, stop);
  if (truth_) truth_->annotate(record_.log);
  record_.period_ns = static_cast<std::int64_t>(timing.period_s * 1e9);
  record_.lateness_ns = timing.lateness_ns;
  record_.read_ns = read_end_ns - entry_ns;
  record_.frame_to_reference_ms.reset();
  if (take && newest->capture_monotonic_ns > 0)
    record_.frame_to_reference_ms = static_cast<double>(read_end_ns - newest->capture_monotonic_ns) * 1e-6;
  record_.reference_available = out.navigation.trajectory_available;

  control::TorqueCommand cmd;
  cmd.tau_Nm = out.control.tau_libfranka_Nm;
  if (stop_at_s_) {
    const bool at_rest = out.navigation.mode == navigation::Mode::kWaiting &&
                         state.dq.cwiseAbs().maxCoeff() < wind_down_.rest_speed_rad_per_s;
    if (!at_rest)
      rest_since_s_.reset();
    else if (!rest_since_s_)
      rest_since_s_ = state.time_s;
    cmd.finished = (rest_since_s_ && state.time_s - *rest_since_s_ >= wind_down_.rest_hold_s) ||
                   state.time_s - *stop_at_s_ >= wind_down_.wind_down_limit_s ||
                   stop != control::StopReason::kNone;
  }
  record_.compute_ns = control::monotonicNowNs() - entry_ns;
  if (!log_.push(record_)) ++dropped_;
  return cmd;
}

}  // namespace sonopath::live
