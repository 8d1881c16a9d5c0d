#include "sonopath/navigation/navigation_params.hpp"

namespace sonopath::navigation {

namespace {

double fraction(const core::ConfigTree& t, const std::string& key, double fallback) {
  const double v = t.getDouble(key, fallback);
  if (!(v > 0.0 && v < 1.0))
    throw ConfigError(t.sourceOf(key) + ": " + key + " must lie strictly between 0 and 1, got " +
                      std::to_string(v));
  return v;
}

}  // namespace

NavigationParams NavigationParams::fromConfig(const core::ConfigTree& t) {
  NavigationParams p;
  p.weights = WeightingParams::fromConfig(t);
  p.a_ht = fraction(t, "task.a_ht", p.a_ht);
  p.a_pt = fraction(t, "task.a_pt", p.a_pt);
  p.a_ft = fraction(t, "task.a_ft", p.a_ft);
  p.epsilon_m = t.getPositive("task.epsilon_m", p.epsilon_m);
  p.task_duration_s = t.getPositive("task.T_s", p.task_duration_s);
  p.recovery_duration_s = t.getPositive("task.T_rec_s", p.recovery_duration_s);
  p.frame.stale_after_s = t.getPositive("navigation.stale_after_s", p.frame.stale_after_s);
  p.frame.horizon_s = t.getPositive("navigation.extrapolation_horizon_s", p.frame.horizon_s);
  p.frame.velocity_time_constant_s =
      t.getPositive("navigation.frame_velocity_time_constant_s", p.frame.velocity_time_constant_s);
  p.mode_blend_s = t.getPositive("navigation.blend.mode_switch_s", p.mode_blend_s);
  p.update_blend_s = t.getPositive("navigation.blend.update_s", p.update_blend_s);
  p.switch_debounce_s = t.getDouble("navigation.switch_debounce_s", p.switch_debounce_s);
  if (!(p.switch_debounce_s >= 0.0))
    throw ConfigError(t.sourceOf("navigation.switch_debounce_s") +
                      ": navigation.switch_debounce_s must not be negative, got " +
                      std::to_string(p.switch_debounce_s));
  p.blend_max_speed_mps = t.getPositive("navigation.blend.max_speed_mps", p.blend_max_speed_mps);
  p.blend_max_turn_rate_rad_s =
      t.getPositive("navigation.blend.max_turn_rate_rad_s", p.blend_max_turn_rate_rad_s);
  p.force_filter_s = t.getNonNegative("navigation.force_filter_s", p.force_filter_s);
  p.path_smoothing_s = t.getNonNegative("navigation.path_smoothing_s", p.path_smoothing_s);
  if (const auto source = t.getString("navigation.trajectory_source", "per_frame"); source == "prescan")
    p.trajectory_source = TrajectorySource::kPrescan;
  else if (source != "per_frame")
    throw ConfigError(t.sourceOf("navigation.trajectory_source") +
                      ": navigation.trajectory_source must be per_frame or prescan, got " + source);
  p.withdraw.after_s = t.getPositive("navigation.waiting_withdraw.after_s", p.withdraw.after_s);
  p.withdraw.min_force_N =
      t.getNonNegative("navigation.waiting_withdraw.min_force_N", p.withdraw.min_force_N);
  p.withdraw.distance_m = t.getNonNegative("navigation.waiting_withdraw.distance_m", p.withdraw.distance_m);
  p.withdraw.duration_s = t.getPositive("navigation.waiting_withdraw.duration_s", p.withdraw.duration_s);
  p.park.after_s = t.getPositive("navigation.waiting_park.after_s", p.park.after_s);
  p.park.duration_s = t.getPositive("navigation.waiting_park.duration_s", p.park.duration_s);
  p.recovery_qdn_period_cycles =
      t.getInt("navigation.recovery_qdn_period_cycles", p.recovery_qdn_period_cycles);
  if (p.recovery_qdn_period_cycles < 1)
    throw ConfigError(t.sourceOf("navigation.recovery_qdn_period_cycles") +
                      ": navigation.recovery_qdn_period_cycles must be at least 1, got " +
                      std::to_string(p.recovery_qdn_period_cycles));
  return p;
}

}  // namespace sonopath::navigation
