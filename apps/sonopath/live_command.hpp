#pragma once
// `sonopath live --source sim --scenario NAME | --source RECORDING [--bodies FILE] --out DIR [...]`: camera,
// perception and the 1 kHz controller concurrently in wall-clock time (live/live_runner.hpp); writes
// live_summary.json, log.csv, frames.csv, trajectory.json and timeline.png.

namespace sonopath::apps {

int liveCommand(int argc, char** argv);

}  // namespace sonopath::apps
