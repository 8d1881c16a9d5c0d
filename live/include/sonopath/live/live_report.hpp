#pragma once
// live_summary.json: the timing figures of a live run (latency capture → reference, perception, the control
// period and its jitter, the cycle's compute and buffer-read times), its frame counts, the safety figures
// `simulate` reports, and for each injected fault when waiting mode came, how far the probe moved and when
// scanning resumed (docs/live.md defines each key). Gathered a record at a time, in fixed memory, so that a
// run of hours can stream its records to disk (live_recorder.hpp); the quantiles are core::QuantileSketch's,
// within 0.1 % of the exact ones.

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/core/quantile_sketch.hpp"
#include "sonopath/live/live_runner.hpp"
#include "sonopath/system/run_figures.hpp"

namespace sonopath::live {

// What happened around one fault window (times on the controller's clock, s).
struct FaultOutcome {
  system::FaultWindow window;
  std::optional<double> waiting_after_s;    // from the window's start to the first cycle in waiting
  double probe_motion_m = 0.0;              // the largest distance of the TCP from where it was at the start
  double hold_motion_m = 0.0;               // … from where it was on entering waiting, while waiting
  double reference_motion_m = 0.0;          // x_d's largest distance from where waiting began, while waiting
  std::optional<double> reference_after_s;  // from the window's end to the first cycle with a trajectory
  std::optional<double> scanning_after_s;   // from the window's end to the first scanning cycle
  bool scanning_at_start = false;           // the arm was scanning when the fault began
};

// One window's outcome, a cycle at a time.
class FaultWatch {
 public:
  explicit FaultWatch(const system::FaultWindow& window);
  void add(const LiveCycleRecord& r);
  const FaultOutcome& outcome() const { return f_; }

 private:
  FaultOutcome f_;
  std::optional<Eigen::Vector3d> start_x_, hold_x_, hold_x_d_;
  bool done_ = false;  // scanning resumed after the window
};
FaultOutcome faultOutcome(const LiveRun& run, const system::FaultWindow& window);

// The summary's figures: cycle() on the thread that drains the control ring, frame() on perception's (each
// touches only its own members), json() once both have ended.
class LiveTally {
 public:
  // `limits`: the controller's safety limits in the run; `late_threshold_us`: a cycle that starts later than
  // this after its deadline is a missed deadline.
  LiveTally(const LiveOptions& options, const control::SafetyLimits& limits, double control_rate_hz,
            double late_threshold_us = 200.0);
  void cycle(const LiveCycleRecord& r);
  void frame(const LiveFrame& f);
  // `run`: its names, counts and clocks (its records are this tally's, kept or not).
  nlohmann::json json(const LiveRun& run) const;

 private:
  const LiveOptions& options_;
  control::SafetyLimits limits_;
  double dt_s_, late_threshold_us_;
  // cycles
  core::QuantileSketch latency_ms_, period_us_, compute_us_, read_ns_;
  long cycles_ = 0, missed_ = 0, stale_events_ = 0;
  std::vector<long> missed_by_minute_;  // a long run's trend: one entry a minute
  bool was_available_ = false;
  std::optional<double> first_scanning_s_, last_t_s_;
  system::SafetyTally safety_;
  std::vector<FaultWatch> faults_;
  // frames
  core::QuantileSketch perception_ms_, camera_ms_, waited_ms_;
  long frames_ = 0, valid_ = 0;
  std::map<std::string, int> reasons_;
};

// The summary of a run that kept its records (LiveRun::cycles, ::frames).
nlohmann::json liveSummaryJson(const LiveRun& run, const LiveOptions& options,
                               const control::SafetyLimits& limits, double late_threshold_us = 200.0);

}  // namespace sonopath::live
