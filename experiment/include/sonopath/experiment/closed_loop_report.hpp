#pragma once
// What `sonopath simulate` writes from a run: log.csv (every control cycle), frames.csv and summary.json
// (defined in docs/simulation.md).

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/experiment/closed_loop.hpp"
#include "sonopath/system/run_figures.hpp"

namespace sonopath::experiment {

// summary.json's `passivity`: margin_J (min over the run of S(t₀) + W − S, ≤ 0), max_rise_J,
// negative_cycles (margin below −tolerance_J), first_negative_s (null: none), tolerance_J.
nlohmann::json passivityJson(const control::PassivityMonitor& monitor);

// `control`: the controller's parameters in the run (K_g for the guided latency — until K_d,x < 5 % of it —,
// the force and torque-rate limits, whether the energy tank was on).
nlohmann::json summaryJson(const ClosedLoopRun& run, const ClosedLoopOptions& options,
                           const control::ControllerParams& control);
}  // namespace sonopath::experiment
