#pragma once
// `sonopath simulate (--scenario NAME | --episode-seed S) --out DIR [--seed S] [--duration S]`: the closed
// loop in MuJoCo (sim/closed_loop.hpp); writes log.csv, frames.csv, summary.json, timeline.png and
// snapshots.png.
// --episode-seed replays one fault-campaign episode exactly (campaign_command.hpp).

#include "cli.hpp"
#include "sonopath/sim/closed_loop.hpp"

namespace sonopath::apps {

int simulateCommand(int argc, char** argv);

// What simulate and campaign share: the config (--config, --set), the world from it, the data directory and
// the virtual Kinect's calibration (--calibration).
sim::ClosedLoopOptions closedLoopOptions(const Args& args);

}  // namespace sonopath::apps
