#pragma once
// live_summary.json: the timing figures of a live run (latency capture → reference, perception, the control
// period and its jitter, the cycle's compute and buffer-read times), its frame counts, the safety figures
// `simulate` reports, and for each injected fault when waiting mode came, how far the probe moved and when
// scanning resumed (docs/live.md defines each key).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/live/live_runner.hpp"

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
FaultOutcome faultOutcome(const LiveRun& run, const system::FaultWindow& window);

// `logs`: cycleLogs(run), which the caller writes too; `limits`: the controller's safety limits in the run;
// `late_threshold_us`: a cycle that starts later than this after its deadline is a missed deadline.
nlohmann::json liveSummaryJson(const LiveRun& run, const std::vector<system::CycleLog>& logs,
                               const LiveOptions& options, const control::SafetyLimits& limits,
                               double late_threshold_us = 200.0);

}  // namespace sonopath::live
