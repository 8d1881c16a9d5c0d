#include "live_command.hpp"

#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "cli.hpp"
#include "live_recorder.hpp"
#include "live_setup.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/live/live_report.hpp"
#include "sonopath/live/live_runner.hpp"
#include "sonopath/live/recording_source.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/live_world.hpp"
#include "sonopath/system/camera_rate_perception.hpp"
#include "sonopath/system/system_config.hpp"
#include "timeline_plot.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

struct LiveCommandOptions {
  std::string source, scenario, bodies, out, calibration;
  FaultOptions faults;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  bool no_realtime = false, every_frame = false;
  ConfigOptions config;
};

int runLiveCommand(const LiveCommandOptions& c) {
  checkOutputDirectory(c.out);
  live::LiveOptions o;
  std::optional<sim::ClosedLoopScenario> scenario;
  std::unique_ptr<perception::Recording> recording;
  if (c.source == "sim") {
    if (c.scenario.empty()) throw UsageError("--source sim needs --scenario NAME");
    scenario = sim::closedLoopScenarioByName(c.scenario);
    if (!c.bodies.empty()) throw UsageError("--bodies is for a recording source, not --source sim");
    if (c.every_frame) throw UsageError("--every-frame is for a recording source, not --source sim");
  } else {
    if (!c.scenario.empty()) throw UsageError("--scenario needs --source sim");
    o.every_frame = c.every_frame;
    recording = openSourceRecording(c.source, c.bodies);
  }
  if (c.seed) o.seed = *c.seed;
  o.faults = c.faults.faults();
  o.realtime = !c.no_realtime;
  o.on_realtime_warning = [](const std::string& w) { std::cerr << "sonopath: warning: " << w << '\n'; };
  const auto config = c.config.system();
  const auto model = control::RobotModel::fromRobotConfig(config.robot, dataDir());

  // The robot's half, then the camera: the simulator's world renders itself; a recording is replayed while
  // the stand-in arm follows.
  live::LiveParts parts;
  const RobotHalf robot = buildRobotHalf(
      config, model, scenario, c.calibration.empty() ? defaultCalibration() : c.calibration, o, parts);
  std::unique_ptr<live::RecordingSource> replay;
  if (scenario) {
    parts.source = &robot.world->source();
    parts.arm_in_view = true;
    parts.perception = sim::virtualCameraPerception(config, sim::LiveWorldOptions{}.joint_noise_m);
    parts.source_name = "sim:" + scenario->name;
    o.duration_s = c.duration_s.value_or(scenario->duration_s);
  } else {
    const Eigen::Isometry3d placement = simulatorCameraPlacement(model, *recording, o.seed);
    replay = std::make_unique<live::RecordingSource>(
        std::move(recording), [a = robot.arm.get()] { return a->timeS(); }, placement);
    parts.source = replay.get();
    parts.perception = system::cameraRatePerception(config);
    parts.source_name = c.source;
    o.duration_s = c.duration_s.value_or(replay->lengthS() + 1.0);
  }

  LiveRecorder recorder(c.out, {}, o, config.control.safety, parts.control_rate_hz);
  o.records = &recorder;
  live::LiveRun run;
  {
    const InterruptHandler handler("live");
    run = live::runLive(parts, o, interrupts());
  }
  recorder.close();
  const nlohmann::json j = recorder.tally().json(run);
  writeText(fs::path(c.out) / "live_summary.json", j.dump(2));
  if (!recorder.timeline().empty())
    drawTimeline((fs::path(c.out) / "timeline.png").string(), recorder.timeline(),
                 config.control.max_stiffness[0], "live " + run.source);
  std::cout << "live " << run.source << ": " << j["duration_s"].get<double>() << " s"
            << (run.interrupted ? " (interrupted)" : "") << "; frames " << j["frames"]["processed"] << " of "
            << j["frames"]["captured"] << " processed (" << j["frames"]["valid"]
            << " valid); frame → reference p50 " << j["frame_to_reference_ms"]["p50"].get<double>()
            << " ms; control period p99 " << j["control_period_us"]["p99"].get<double>()
            << " µs, missed deadlines " << j["missed_deadlines"] << "; wrote " << c.out
            << "/{live_summary.json,log.csv,frames.csv,trajectory.json,timeline.png}\n";
  return 0;
}

}  // namespace

Command liveCommand(CLI::App& root) {
  auto* app = root.add_subcommand(
      "live", "Camera, perception and the 1 kHz controller concurrently, in wall time (docs/live.md)");
  app->footer(
      "Writes DIR/{live_summary.json,log.csv,frames.csv,trajectory.json,timeline.png}. A fault window is "
      "S:D, from S seconds for D seconds; several, comma-separated.");
  auto c = std::make_shared<LiveCommandOptions>();
  app->add_option("--source", c->source, "sim (the MuJoCo world) or a recording (directory or .mkv)")
      ->required();
  app->add_option("--scenario", c->scenario, "with --source sim: the scenario")
      ->check(CLI::IsMember(sim::closedLoopScenarioNames()));
  app->add_option("--bodies", c->bodies, "with an .mkv source: its body-tracking JSON")
      ->check(CLI::ExistingFile);
  app->add_option("--out", c->out, "the output directory")->required()->type_name("DIR");
  addDurationOption(*app, c->duration_s, "seconds to run (default: the scenario's, or the recording's)");
  addSeedOption(*app, "--seed", c->seed, "the simulated world's seed (default: the scenario's)");
  app->add_flag("--no-realtime", c->no_realtime, "ask for no SCHED_FIFO, mlockall or core of its own");
  app->add_flag("--every-frame", c->every_frame,
                "a recording: hold each frame until perception takes it (none dropped; the replay may lag)");
  c->faults.addTo(*app);
  app->add_option("--calibration", c->calibration, "with --source sim: the virtual Kinect's calibration")
      ->check(CLI::ExistingFile);
  c->config.addTo(*app);
  return {app, [c] { return runLiveCommand(*c); }};
}

}  // namespace sonopath::apps
