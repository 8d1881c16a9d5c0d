#include "simulate_command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli.hpp"
#include "progress_bar.hpp"
#include "snapshot_montage.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/experiment/campaign_episode.hpp"
#include "sonopath/experiment/closed_loop.hpp"
#include "sonopath/experiment/closed_loop_report.hpp"
#include "sonopath/system/log_files.hpp"
#include "sonopath/system/sensor_faults.hpp"
#include "timeline_plot.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

void LoopOptions::addTo(CLI::App& app) {
  config.addTo(app);
  app.add_option("--calibration", calibration, "the virtual Kinect's calibration (default: the bundled one)")
      ->check(CLI::ExistingFile);
}

experiment::ClosedLoopOptions LoopOptions::closedLoop() const {
  experiment::ClosedLoopOptions o;
  o.data_dir = dataDir();
  o.config = config.system();
  o.calibration_path = calibration.empty() ? defaultCalibration() : calibration;
  return o;
}

namespace {

struct SimulateOptions {
  std::string scenario, out, snapshots, ft_bias_drift;
  std::optional<std::uint64_t> episode_seed, seed;
  std::optional<double> duration_s;
  LoopOptions loop;
};

int simulate(const SimulateOptions& s) {
  if (s.episode_seed && s.seed) throw UsageError("--seed: an episode's seed is its --episode-seed");
  checkOutputDirectory(s.out);
  experiment::ClosedLoopOptions o = s.loop.closedLoop();
  if (s.duration_s) o.duration_s = *s.duration_s;
  if (s.episode_seed) {
    const double duration_s = o.duration_s > 0.0 ? o.duration_s : experiment::kEpisodeDuration_s;
    o = experiment::episodeOptions(o, experiment::drawEpisode(*s.episode_seed), duration_s);
  } else {
    o.scenario = sim::closedLoopScenarioByName(s.scenario);
  }
  if (s.seed) o.seed = *s.seed;
  if (!s.ft_bias_drift.empty())
    o.faults.bias_drifts.push_back(system::parseBiasDrift(s.ft_bias_drift, "--ft-bias-drift"));
  const std::vector<double> snapshots_s =
      s.snapshots.empty() ? o.scenario.snapshot_times_s : toTimes(s.snapshots, "--snapshots");
  for (double t : snapshots_s)
    if (t < (o.duration_s > 0.0 ? o.duration_s : o.scenario.duration_s)) o.snapshot_times_s.push_back(t);
  const auto& control = o.config.control;
  const std::string& out = s.out;

  experiment::ClosedLoopRun run;
  {
    ProgressBar bar("simulate " + o.scenario.name);
    run = experiment::runClosedLoop(o, [&](double t, double total) {
      bar.update(static_cast<int>(t * 10), static_cast<int>(total * 10));
    });
  }
  createOutputDirectory(out);
  system::writeCycleCsv((fs::path(out) / "log.csv").string(), run.cycles);
  system::writeFrameCsv((fs::path(out) / "frames.csv").string(), run.frames);
  const nlohmann::json j = experiment::summaryJson(run, o, control);
  writeText(fs::path(out) / "summary.json", j.dump(2));
  drawTimeline((fs::path(out) / "timeline.png").string(), run.cycles, control.max_stiffness[0],
               o.scenario.name);
  drawSnapshots((fs::path(out) / "snapshots.png").string(), run.snapshots);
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

}  // namespace

Command simulateCommand(CLI::App& root) {
  auto* app = root.add_subcommand("simulate",
                                  "The closed loop in MuJoCo: a scenario, or one campaign episode replayed");
  app->footer(
      "Writes DIR/{log.csv,frames.csv,summary.json,timeline.png} and snapshots.png when it takes any.");
  auto o = std::make_shared<SimulateOptions>();
  auto* scenario = app->add_option("--scenario", o->scenario, "the scenario (listed by `sonopath --help`)")
                       ->check(CLI::IsMember(sim::closedLoopScenarioNames()));
  auto* episode = addSeedOption(*app, "--episode-seed", o->episode_seed, "replay this campaign episode");
  scenario->excludes(episode);
  app->add_option("--out", o->out, "the output directory")->required()->type_name("DIR");
  addSeedOption(*app, "--seed", o->seed, "the sensors' and the patient's seed (default: the scenario's)");
  addDurationOption(*app, o->duration_s, "seconds to simulate (default: the scenario's)");
  app->add_option("--ft-bias-drift", o->ft_bias_drift,
                  "the wrist sensor's force bias drifts at X,Y,Z N/s (base frame) over the window")
      ->type_name("S:D:X,Y,Z");
  app->add_option("--snapshots", o->snapshots, "scene pictures at these times, s (default: the scenario's)")
      ->type_name("T[,T...]");
  o->loop.addTo(*app);
  return {app, [o, scenario, episode] {
            if (!*scenario && !*episode)
              throw UsageError("simulate takes one of --scenario NAME or --episode-seed S");
            return simulate(*o);
          }};
}

}  // namespace sonopath::apps
