#include "sonopath/system/run_figures.hpp"

#include <algorithm>

namespace sonopath::system {

std::vector<ModeInterval> modeIntervals(const std::vector<CycleLog>& cycles) {
  std::vector<ModeInterval> out;
  for (const auto& c : cycles) {
    if (out.empty() || out.back().mode != c.mode) out.push_back({c.t_s, c.t_s, c.mode});
    out.back().end_s = c.t_s;
  }
  return out;
}

SafetyTally::SafetyTally(double dt, double max_torque_rate_Nm_per_s)
    : max_torque_step_Nm_(max_torque_rate_Nm_per_s * dt + 1e-9) {}

void SafetyTally::add(const CycleLog& c) {
  f_.max_contact_force_N = std::max(f_.max_contact_force_N, c.contact_force_N);
  f_.max_fz_N = std::max(f_.max_fz_N, c.fz_N);
  if (!c.tau_Nm.allFinite()) ++f_.nan_torques;
  if (!first_ && ((c.tau_Nm - previous_tau_Nm_).cwiseAbs().array() > max_torque_step_Nm_).any())
    ++f_.torque_rate_violations;
  f_.torque_rate_limited_cycles += (c.flags & control::kTorqueRateLimited) != 0;
  f_.torque_limited_cycles += (c.flags & control::kTorqueLimited) != 0;
  if (c.stopped && !f_.stopped()) f_.stop_reason = c.stop_reason, f_.stop_at_s = c.t_s;
  previous_tau_Nm_ = c.tau_Nm;
  first_ = false;
}

SafetyFigures safetyFigures(const std::vector<CycleLog>& cs, double dt, double max_torque_rate_Nm_per_s) {
  SafetyTally tally(dt, max_torque_rate_Nm_per_s);
  for (const auto& c : cs) tally.add(c);
  return tally.figures();
}

nlohmann::json jsonOrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json safetyJson(const SafetyFigures& safety, const control::SafetyLimits& limits) {
  return {{"max_contact_force_N", safety.max_contact_force_N},
          {"max_fz_N", safety.max_fz_N},
          {"safety_force_limit_N", limits.max_force_N},
          {"estop",
           {{"stopped", safety.stopped()},
            {"reason", control::stopReasonName(safety.stop_reason)},
            {"at_s", jsonOrNull(safety.stop_at_s)}}},
          {"torque_rate_violations", safety.torque_rate_violations},
          {"torque_rate_limited_cycles", safety.torque_rate_limited_cycles},
          {"torque_limited_cycles", safety.torque_limited_cycles},
          {"nan_torques", safety.nan_torques}};
}

}  // namespace sonopath::system
