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

SafetyFigures safetyFigures(const std::vector<CycleLog>& cs, double dt, double max_torque_rate_Nm_per_s) {
  SafetyFigures f;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    f.max_contact_force_N = std::max(f.max_contact_force_N, c.contact_force_N);
    f.max_fz_N = std::max(f.max_fz_N, c.fz_N);
    if (!c.tau_Nm.allFinite()) ++f.nan_torques;
    if (i > 0 &&
        ((c.tau_Nm - cs[i - 1].tau_Nm).cwiseAbs().array() > max_torque_rate_Nm_per_s * dt + 1e-9).any())
      ++f.torque_rate_violations;
    f.torque_rate_limited_cycles += (c.flags & control::kTorqueRateLimited) != 0;
    f.torque_limited_cycles += (c.flags & control::kTorqueLimited) != 0;
    if (c.stopped && !f.stopped()) f.stop_reason = c.stop_reason, f.stop_at_s = c.t_s;
  }
  return f;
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
