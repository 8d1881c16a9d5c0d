#pragma once
// `sonopath simulate (--scenario NAME | --episode-seed S) --out DIR [...]`: the closed loop in MuJoCo
// (experiment/closed_loop.hpp); writes log.csv, frames.csv, summary.json, timeline.png and snapshots.png.
// --episode-seed replays one fault-campaign episode exactly (campaign_command.hpp).

#include "cli.hpp"
#include "sonopath/experiment/closed_loop.hpp"

namespace sonopath::apps {

Command simulateCommand(CLI::App& root);

// What simulate and campaign share: the config (--config, --set) and the virtual Kinect's calibration
// (--calibration); from them, the closed loop's options with the world and the data directory.
struct LoopOptions {
  ConfigOptions config;
  std::string calibration;  // empty: the bundled one

  void addTo(CLI::App& app);
  experiment::ClosedLoopOptions closedLoop() const;
};

}  // namespace sonopath::apps
