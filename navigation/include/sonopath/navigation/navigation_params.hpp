#pragma once
// Everything navigation reads from the system config: the paper's table task2_params (section "task") and the
// choices the paper leaves open (section "navigation", documented in docs/navigation.md).

#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/navigation/scan_frame_track.hpp"
#include "sonopath/navigation/weighting_factors.hpp"

namespace sonopath::navigation {

// Where the path comes from (docs/conventions.md, "Trajectory source"): each perception update's own (the
// default), or the first one perception gives for a patient, before scanning starts, carried with the scan
// frame from then on (the paper's "pre-scan" trajectory).
enum class TrajectorySource { kPerFrame, kPrescan };

struct NavigationParams {
  WeightingParams weights;
  double a_ht = 0.8;                 // human-guided when a_h ≥ a_ht
  double a_pt = 0.9;                 // scanning needs a_p > a_pt …
  double a_ft = 0.5;                 // … or a_f > a_ft
  double epsilon_m = 0.05;           // … with ‖x̃‖ < ε
  double task_duration_s = 30.0;     // T: t_p ∈ [0, T]
  double recovery_duration_s = 8.0;  // T_rec
  ScanFrameTrack::Params frame;
  double mode_blend_s = 0.5;              // offset decay after a mode switch or the end of the task
  double update_blend_s = 0.3;            // offset decay after a perception update (filters its jitter)
  double blend_max_speed_m_per_s = 0.05;  // a blend lasts long enough to stay below these rates
  double blend_max_turn_rate_rad_per_s = 0.3;
  // A mode switch's fade lasts long enough to stay below these (within T_rec): a recovery's own peak rates
  // for a reach-sized jump (1.875 × 1 m or π rad over T_rec = 8 s).
  double mode_blend_max_speed_m_per_s = 0.25;
  double mode_blend_max_turn_rate_rad_per_s = 0.75;
  TrajectorySource trajectory_source = TrajectorySource::kPerFrame;
  double path_smoothing_s = 0.6;         // time constant of the path's smoothing across updates; 0: none
  double force_filter_s = 0.1;           // ᴱf_z low-pass for a_f; 0: none
  int recovery_qdn_period_cycles = 100;  // table_mode: q_dn follows q every 100 cycles in recovery
  double switch_debounce_s = 0.05;       // scanning ↔ recovery only once alg_1's test has held this long
  // Beyond the paper (docs/navigation.md, "Waiting long"): waiting this long with the probe pressing
  // (filtered ᴱf_z above the force), the probe withdraws along its beam by the distance, minimum jerk over
  // the duration — it does not press on a patient nobody sees; …
  struct Withdraw {
    double after_s = 3.0;
    double min_force_N = 1.0;
    double distance_m = 0.05;
    double duration_s = 2.0;
  } withdraw;
  // … and waiting this long, it goes back to where it started (the probe's pose on the first cycle), from
  // where the camera saw the patient before the arm came near: the arm may be what hides the neck.
  struct Park {
    double after_s = 10.0;
    double duration_s = 8.0;
  } park;

  // Sections task and navigation; throws ConfigError.
  static NavigationParams fromConfig(const core::ConfigTree& tree);
  static core::ConfigSchema configSchema();
};

}  // namespace sonopath::navigation
