#include "simulate_command.hpp"

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "progress_bar.hpp"
#include "snapshot_montage.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/sim/campaign_episode.hpp"
#include "sonopath/sim/closed_loop.hpp"
#include "sonopath/sim/closed_loop_report.hpp"
#include "timeline_plot.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

sim::ClosedLoopOptions closedLoopOptions(const Args& args) {
  sim::ClosedLoopOptions o;
  o.data_dir = dataDir();
  o.config = loadConfig(args);
  o.world = sim::ScanWorldParams::fromConfig(o.config);
  o.calibration_path = args.get("calibration")
                           .value_or(o.data_dir + "/calibration/azure-kinect-calibration-001514394512.json");
  return o;
}

int simulateCommand(int argc, char** argv) {
  const Args args(
      argc, argv, 2,
      {"scenario", "episode-seed", "out", "seed", "duration", "snapshots", "config", "set", "calibration"});
  if (!args.positional.empty()) throw UsageError("simulate takes no positional arguments");
  if (args.has("scenario") == args.has("episode-seed"))
    throw UsageError("simulate takes one of --scenario NAME or --episode-seed S");
  if (args.has("episode-seed") && args.has("seed"))
    throw UsageError("--seed: an episode's seed is its --episode-seed");
  const std::string out = args.need("out");
  checkOutputDirectory(out);
  sim::ClosedLoopOptions o = closedLoopOptions(args);
  if (auto d = args.get("duration")) o.duration_s = toDuration(*d, "--duration");
  if (auto e = args.get("episode-seed")) {
    const double duration_s = o.duration_s > 0.0 ? o.duration_s : sim::kEpisodeDuration_s;
    o = sim::episodeOptions(o, sim::drawEpisode(toSeed(*e, "--episode-seed")), duration_s);
  } else {
    o.scenario = sim::closedLoopScenarioByName(args.need("scenario"));
  }
  if (auto s = args.get("seed")) o.seed = toSeed(*s, "--seed");
  const std::vector<double> snapshots_s =
      args.has("snapshots") ? toTimes(*args.get("snapshots"), "--snapshots") : o.scenario.snapshot_times_s;
  for (double t : snapshots_s)
    if (t < (o.duration_s > 0.0 ? o.duration_s : o.scenario.duration_s)) o.snapshot_times_s.push_back(t);
  const auto control = control::ControllerParams::fromConfig(o.config);

  sim::ClosedLoopRun run;
  {
    ProgressBar bar("simulate " + o.scenario.name);
    run = sim::runClosedLoop(o, [&](double t, double total) {
      bar.update(static_cast<int>(t * 10), static_cast<int>(total * 10));
    });
  }
  createOutputDirectory(out);
  sim::writeCycleCsv((fs::path(out) / "log.csv").string(), run.cycles);
  sim::writeFrameCsv((fs::path(out) / "frames.csv").string(), run.frames);
  const std::string summary = sim::summaryJson(run, o, control);
  writeText(fs::path(out) / "summary.json", summary);
  drawTimeline((fs::path(out) / "timeline.png").string(), run.cycles, control.max_stiffness[0],
               o.scenario.name);
  drawSnapshots((fs::path(out) / "snapshots.png").string(), run.snapshots);
  const auto j = nlohmann::json::parse(summary);
  std::cout << o.scenario.name << ": " << j["duration_s"].get<double>() << " s simulated in " << run.wall_s
            << " s (realtime factor " << j["realtime_factor"].get<double>() << "); scanning mean fz "
            << j["scanning"]["mean_fz_N"].get<double>() << " N, max a_f "
            << j["scanning"]["max_af"].get<double>() << ", max error "
            << j["scanning"]["max_err_m"].get<double>() << " m; progress "
            << (j["progress_complete"].get<bool>() ? "complete" : "incomplete") << "; wrote " << out
            << "/{log.csv,frames.csv,summary.json,timeline.png"
            << (run.snapshots.empty() ? "" : ",snapshots.png") << "}\n";
  return 0;
}

}  // namespace sonopath::apps
