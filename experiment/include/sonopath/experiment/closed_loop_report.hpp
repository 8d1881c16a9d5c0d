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

// `control`: the controller's parameters in the run (K_g for the guided latency — until k_d1 < 5 % of it —,
// the force and torque-rate limits, whether the energy tank was on).
nlohmann::json summaryJson(const ClosedLoopRun& run, const ClosedLoopOptions& options,
                           const control::ControllerParams& control);
}  // namespace sonopath::experiment
