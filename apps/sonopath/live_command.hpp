#pragma once
// `sonopath live --source sim --scenario NAME | --source RECORDING [--bodies FILE] --out DIR [...]`: camera,
// perception and the 1 kHz controller concurrently in wall-clock time (live/live_runner.hpp); writes
// live_summary.json, log.csv, frames.csv, trajectory.json and timeline.png.

#include "cli.hpp"

namespace sonopath::apps {

Command liveCommand(CLI::App& root);

}  // namespace sonopath::apps
