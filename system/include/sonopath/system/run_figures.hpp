#pragma once
// What both run summaries (summary.json, live_summary.json) count over a run's cycles: its mode intervals
// and its safety figures.

#include <nlohmann/json.hpp>
#include <optional>
#include <vector>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/system/cycle_log.hpp"

namespace sonopath::system {

struct ModeInterval {
  double start_s = 0, end_s = 0;
  navigation::Mode mode = navigation::Mode::kWaiting;
};
std::vector<ModeInterval> modeIntervals(const std::vector<CycleLog>& cycles);

// The safety figures of a run's cycles (dt: the control period): the largest true contact force and ᴱf_z,
// torque steps beyond the rate limit (control.safety.max_torque_rate_Nm_per_s), torques that were not finite,
// and the first stop.
struct SafetyFigures {
  double max_contact_force_N = 0.0, max_fz_N = 0.0;
  long torque_rate_violations = 0, torque_rate_limited_cycles = 0, torque_limited_cycles = 0, nan_torques = 0;
  control::StopReason stop_reason = control::StopReason::kNone;
  std::optional<double> stop_at_s;  // when the safety layer stopped the arm, if it did
  bool stopped() const { return stop_at_s.has_value(); }
};
// The same figures a cycle at a time, in fixed memory (a live run streams its cycles to disk).
class SafetyTally {
 public:
  SafetyTally(double dt, double max_torque_rate_Nm_per_s);
  void add(const CycleLog& c);
  const SafetyFigures& figures() const { return f_; }

 private:
  double max_torque_step_Nm_;
  SafetyFigures f_;
  core::JointVector previous_tau_Nm_ = core::JointVector::Zero();
  bool first_ = true;
};
SafetyFigures safetyFigures(const std::vector<CycleLog>& cycles, double dt, double max_torque_rate_Nm_per_s);
// The figures as summary.json and live_summary.json hold them, with the force limit they were held to.
nlohmann::json safetyJson(const SafetyFigures& safety, const control::SafetyLimits& limits);
// A time that may never have come, as JSON: null then.
nlohmann::json jsonOrNull(const std::optional<double>& value);

}  // namespace sonopath::system
