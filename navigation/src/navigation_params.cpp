#include "sonopath/navigation/navigation_params.hpp"

#include "sonopath/core/config_schema.hpp"

namespace sonopath::navigation {

namespace {

using N = NavigationParams;
using R = core::ConfigRange;

const core::ConfigSection<N>& section() {
  static const auto s =
      core::ConfigSection<N>()
          .heading("task", "The paper's table task2_params.")
          .number(
              "task.r_h_m", [](N& p) -> double& { return p.weights.r_h_m; }, R::positive(), "a_h radius")
          .number(
              "task.r_p_m", [](N& p) -> double& { return p.weights.r_p_m; }, R::positive(), "a_p radius")
          .number(
              "task.x_top_m", [](N& p) -> double& { return p.weights.x_top_m; }, R::any(),
              "a_p region along the scan frame's x")
          .number(
              "task.x_bottom_m", [](N& p) -> double& { return p.weights.x_bottom_m; }, R::any(), "")
          .number("task.epsilon_m", &N::epsilon_m, R::positive(), "ε: scanning needs ‖x̃‖ below it")
          .number(
              "task.f0_N", [](N& p) -> double& { return p.weights.f0_N; }, R::positive(), "the table's f_z")
          .number("task.T_s", &N::task_duration_s, R::positive(), "T: the scan's duration")
          .number("task.T_rec_s", &N::recovery_duration_s, R::positive(), "T_rec: a recovery's duration")
          .number("task.a_ht", &N::a_ht, R::open(0, 1), "human-guided when a_h ≥ a_ht")
          .number("task.a_ft", &N::a_ft, R::open(0, 1), "")
          .number("task.a_pt", &N::a_pt, R::open(0, 1), "")
          .heading("navigation", "Navigation choices the paper leaves open (docs/navigation.md).")
          .number(
              "navigation.stale_after_s", [](N& p) -> double& { return p.frame.stale_after_s; },
              R::positive(), "no scan frame this long: waiting mode")
          .number(
              "navigation.extrapolation_horizon_s", [](N& p) -> double& { return p.frame.horizon_s; },
              R::positive(), "the frame moves on at constant velocity this long")
          .number(
              "navigation.frame_velocity_time_constant_s",
              [](N& p) -> double& { return p.frame.velocity_time_constant_s; }, R::positive(),
              "memory of the frame's α-β tracker")
          .choice<TrajectorySource>(
              "navigation.trajectory_source", &N::trajectory_source,
              {{"per_frame", TrajectorySource::kPerFrame}, {"prescan", TrajectorySource::kPrescan}},
              "prescan (the paper's): the first path, carried with the frame")
          .number("navigation.path_smoothing_s", &N::path_smoothing_s, R::nonNegative(),
                  "the path smoothed across updates; 0: none")
          .number("navigation.force_filter_s", &N::force_filter_s, R::nonNegative(),
                  "ᴱf_z low-passed for a_f")
          .heading("navigation.blend", "x_d, ẋ_d, ẍ_d stay continuous: the old reference fades into the new")
          .number("navigation.blend.mode_switch_s", &N::mode_blend_s, R::positive(), "")
          .number("navigation.blend.mode_switch_max_speed_m_per_s", &N::mode_blend_max_speed_m_per_s,
                  R::positive(), "… longer for a longer jump (at most T_rec)")
          .number("navigation.blend.mode_switch_max_turn_rate_rad_per_s",
                  &N::mode_blend_max_turn_rate_rad_per_s, R::positive(), "")
          .number("navigation.blend.update_s", &N::update_blend_s, R::positive(),
                  "also averages perception's jitter")
          .number("navigation.blend.max_speed_m_per_s", &N::blend_max_speed_m_per_s, R::positive(),
                  "an update's fade never moves x_d faster")
          .number("navigation.blend.max_turn_rate_rad_per_s", &N::blend_max_turn_rate_rad_per_s,
                  R::positive(), "")
          .integer("navigation.recovery_qdn_period_cycles", &N::recovery_qdn_period_cycles, R::atLeast(1),
                   "table_mode")
          .number("navigation.switch_debounce_s", &N::switch_debounce_s, R::nonNegative(),
                  "scanning ↔ recovery once Algorithm 1's test held this long")
          .heading("navigation.waiting_withdraw", "waiting, pressing: the probe withdraws along its beam")
          .number(
              "navigation.waiting_withdraw.after_s", [](N& p) -> double& { return p.withdraw.after_s; },
              R::positive(), "")
          .number(
              "navigation.waiting_withdraw.min_force_N",
              [](N& p) -> double& { return p.withdraw.min_force_N; }, R::nonNegative(), "")
          .number(
              "navigation.waiting_withdraw.distance_m", [](N& p) -> double& { return p.withdraw.distance_m; },
              R::nonNegative(), "")
          .number(
              "navigation.waiting_withdraw.duration_s", [](N& p) -> double& { return p.withdraw.duration_s; },
              R::positive(), "")
          .heading("navigation.waiting_park", "waiting long: the probe goes back to its start-up pose")
          .number(
              "navigation.waiting_park.after_s", [](N& p) -> double& { return p.park.after_s; },
              R::positive(), "")
          .number(
              "navigation.waiting_park.duration_s", [](N& p) -> double& { return p.park.duration_s; },
              R::positive(), "");
  return s;
}

}  // namespace

core::ConfigSchema NavigationParams::configSchema() {
  return section().schema();
}

NavigationParams NavigationParams::fromConfig(const core::ConfigTree& t) {
  const NavigationParams p = section().read(t);
  if (!(p.weights.x_bottom_m < p.weights.x_top_m))
    throw ConfigError(t.sourceOfAny({"task.x_bottom_m", "task.x_top_m"}) +
                      ": task.x_bottom_m must be below task.x_top_m");
  return p;
}

}  // namespace sonopath::navigation
