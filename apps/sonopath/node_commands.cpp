#include "node_commands.hpp"

#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <thread>

#include "live_recorder.hpp"
#include "live_setup.hpp"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/dds/camera_link.hpp"
#include "sonopath/dds/driver_source.hpp"
#include "sonopath/dds/robot_link.hpp"
#include "sonopath/live/live_report.hpp"
#include "sonopath/live/live_runner.hpp"
#include "sonopath/live/recording_source.hpp"
#include "sonopath/perception_io/recording_yaml.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/live_world.hpp"
#include "sonopath/system/camera_rate_perception.hpp"
#include "sonopath/system/kinematic_backend.hpp"
#include "sonopath/system/system_config.hpp"
#include "timeline_plot.hpp"
#include "world_link.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

constexpr int kMaxDomain = 232;  // the highest domain ROS 2's port mapping allows

dds::LinkNames linkNames(const system::SystemConfig& config, const control::RobotModel& model) {
  dds::LinkNames n;
  n.base_frame = config.robot.base_link;
  for (const auto& link : model.description().links)
    if (link.revolute) n.joints.push_back(link.joint_name);
  return n;
}

void addDomainOption(CLI::App& app, int& domain) {
  app.add_option("--domain", domain, "the DDS domain (ROS_DOMAIN_ID), 0 to 232")
      ->check(CLI::Range(0, kMaxDomain))
      ->default_val(0);
}

void addSecurityOption(CLI::App& app, std::string& keystore) {
  app.add_option("--security", keystore,
                 "DDS Security: the SROS2-layout keystore (scripts/make-keystore.sh); overrides "
                 "link.security_keystore")
      ->type_name("DIR");
}

// The domain the node joins: under DDS Security with its enclave of the keystore (the option's, else the
// config's), or open, which it says once. A keystore that is not valid ends the node (ConfigError, exit 2):
// never an open link instead.
dds::Domain nodeDomain(const char* node, int id, const std::string& keystore_option,
                       const system::LinkParams& link, const std::string& enclave) {
  const std::string keystore = keystore_option.empty() ? link.security_keystore : keystore_option;
  if (keystore.empty()) {
    std::cerr << "sonopath " << node
              << ": note: the DDS link is not authenticated or encrypted (no --security): "
              << "anyone on domain " << id << " can publish on its topics and read them\n";
    return {id};
  }
  dds::Domain d(id, dds::Enclave::open(keystore, enclave));
  std::cerr << "sonopath " << node << ": DDS Security on domain " << id << " as enclave " << enclave << " ("
            << d.security->dir().string() << ")\n";
  return d;
}

// A replay waits (up to 10 s) for a control node to match before its first frame: a message
// published before the match completes (DDS Security's handshake takes a while) would never arrive. A live
// camera does not wait; its frames are current whenever the controller comes.
void waitForController(const dds::CameraLink& link, int domain) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (link.matchedControllers() == 0 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  if (link.matchedControllers() == 0)
    std::cerr << "sonopath perceive: no control node on domain " << domain
              << " after 10 s; replaying anyway\n";
}

// The summary's word on how the link was secured.
nlohmann::json securityJson(const dds::Domain& d) {
  if (!d.security) return {{"enabled", false}};
  return {{"enabled", true}, {"enclave", d.security->name()}, {"dir", d.security->dir().string()}};
}

// ---- perceive -----------------------------------------------------------------------------------------

struct PerceiveOptions {
  std::string source, bodies, out, calibration, recording_config, driver_namespace;
  FaultOptions faults;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  int domain = 0;
  std::string security;
  double inject_delay_ms = 0.0;
  ConfigOptions config;
};

// `tally`: the recorder's figures of the run's frames.
nlohmann::json perceiveSummary(const live::LiveRun& run, const nlohmann::json& tally,
                               const dds::CameraLink& link, long world_received,
                               const dds::DriverSource* driver) {
  const auto& frames = tally.at("frames");
  return {
      {"source", run.source},
      {"wall_s", run.wall_s},
      {"interrupted", run.interrupted},
      {"frames",
       {{"captured", frames.at("captured")},
        {"processed", frames.at("processed")},
        {"valid", frames.at("valid")},
        {"dropped", frames.at("dropped")},
        {"blacked_out", frames.at("blacked_out")}}},
      {"perception_ms",
       {{"p50", tally.at("perception_ms").at("p50")}, {"p99", tally.at("perception_ms").at("p99")}}},
      {"link",
       {{"trajectories", link.counters().json()},
        {"controllers_matched", link.matchedControllers()},
        {"joint_states_received", link.jointStatesReceived()},
        {"world_snapshots_received", world_received}}},
      {"driver", driver ? nlohmann::json{{"images", driver->counts().images},
                                         {"marker_arrays", driver->counts().marker_arrays},
                                         {"camera_infos", driver->counts().camera_infos},
                                         {"frames", driver->counts().frames},
                                         {"frames_without_bodies", driver->counts().frames_without_bodies},
                                         {"rejected_images", driver->counts().rejected_images}}
                        : nlohmann::json(nullptr)}};
}

int runPerceive(const PerceiveOptions& c) {
  checkOutputDirectory(c.out);
  const auto config = c.config.system();
  const auto model = control::RobotModel::fromRobotConfig(config.robot, dataDir());
  live::LiveOptions o;
  if (c.seed) o.seed = *c.seed;
  o.faults = c.faults.faults();

  const dds::Domain domain =
      nodeDomain("perceive", c.domain, c.security, config.link, config.link.camera_enclave);
  auto link = std::make_unique<dds::CameraLink>(domain, linkNames(config, model), 1e-3 * c.inject_delay_ms);
  live::LiveParts parts;
  parts.model = &model;
  parts.sink = link.get();
  std::unique_ptr<control::LatestValueBuffer<sim::WorldSnapshot>> snapshots;
  std::unique_ptr<WorldSubscriber> world;
  std::unique_ptr<system::FrameSource> source;
  if (c.source != "sim" && c.source != "ros2") waitForController(*link, c.domain);
  const std::int64_t start_ns = control::monotonicNowNs();
  if (c.source == "sim") {
    if (!c.bodies.empty()) throw UsageError("--bodies is for a recording source, not --source sim");
    // The world the control node simulates, rendered here from its snapshots; its clock is the snapshots'.
    sim::LiveWorldOptions w;
    w.seed = o.seed;
    w.world = config.simulation;
    w.calibration_path = c.calibration.empty() ? defaultCalibration() : c.calibration;
    snapshots = std::make_unique<control::LatestValueBuffer<sim::WorldSnapshot>>();
    auto camera = std::make_unique<sim::SimCameraSource>(model, w, *snapshots);
    world = std::make_unique<WorldSubscriber>(domain, *snapshots);
    source = std::move(camera);
    parts.perception = sim::virtualCameraPerception(config, w.joint_noise_m);
    parts.arm_in_view = true;
    parts.robot_states = &link->robotStates();
    // The fault windows' clock here: seconds since this node started (the frames carry the robot's).
    parts.robot_time_s = [start_ns] {
      return static_cast<double>(control::monotonicNowNs() - start_ns) * 1e-9;
    };
    parts.source_name = "sim";
    o.duration_s = c.duration_s.value_or(3600.0);
    std::cerr << "sonopath perceive: rendering the world the control node publishes on domain " << c.domain
              << " (" << dds::kWorldTopic << ")\n";
  } else if (c.source == "ros2") {
    if (!c.bodies.empty()) throw UsageError("--bodies is for a recording source, not --source ros2");
    // The Azure Kinect ROS 2 driver's topics; the scene's facts (artery side, patient, extrinsics) from
    // --recording-config, else the artery on the right and the camera where the simulator's stands.
    dds::DriverSourceOptions d;
    if (!c.recording_config.empty()) d.recording = perception::readRecordingYaml(c.recording_config);
    d.topic_prefix = "rt/" + c.driver_namespace;
    const auto clock = [start_ns] {
      return static_cast<double>(control::monotonicNowNs() - start_ns) * 1e-9;
    };
    d.robot_time_s = clock;
    auto driver = std::make_unique<dds::DriverSource>(domain, d);
    if (!d.recording.base_from_camera) {
      const sim::ScanWorld placement(model.description(), sim::PatientShape{}, system::SimulationParams{},
                                     o.seed);
      driver->setDefaultBaseFromCamera(
          sim::ClinicCamera(placement, driver->depthIntrinsics(), driver->recordingConfig().depth_mode, 0.0)
              .baseFromCamera());
    }
    source = std::move(driver);
    parts.perception = system::cameraRatePerception(config);
    parts.arm_in_view = true;
    parts.robot_states = &link->robotStates();
    parts.robot_time_s = clock;
    parts.source_name = "ros2:" + d.topic_prefix;
    o.duration_s = c.duration_s.value_or(3600.0);
  } else {
    if (!c.recording_config.empty()) throw UsageError("--recording-config is for --source ros2");
    auto recording = openSourceRecording(c.source, c.bodies);
    const Eigen::Isometry3d placement = simulatorCameraPlacement(model, *recording, o.seed);
    const auto clock = [start_ns] {
      return static_cast<double>(control::monotonicNowNs() - start_ns) * 1e-9;
    };
    auto replay = std::make_unique<live::RecordingSource>(std::move(recording), clock, placement);
    o.duration_s = c.duration_s.value_or(replay->lengthS() + 1.0);
    source = std::move(replay);
    parts.perception = system::cameraRatePerception(config);
    parts.robot_time_s = clock;
    parts.source_name = c.source;
  }
  parts.source = source.get();

  LiveRecorder recorder(c.out, {.cycles = false, .frames = true}, o, config.control.safety,
                        parts.control_rate_hz);
  o.records = &recorder;
  live::LiveRun run;
  {
    const InterruptHandler handler("perceive");
    run = live::runLive(parts, o, interrupts());
  }
  recorder.close();
  nlohmann::json j = perceiveSummary(run, recorder.tally().json(run), *link, world ? world->received() : 0,
                                     dynamic_cast<const dds::DriverSource*>(source.get()));
  j["link"]["security"] = securityJson(domain);
  writeText(fs::path(c.out) / "perceive_summary.json", j.dump(2));
  std::cout << "perceive " << run.source << ": " << run.frames_processed << " frames processed, "
            << j["frames"]["valid"] << " valid; " << j["link"]["trajectories"]["published"]
            << " trajectories published to " << j["link"]["controllers_matched"] << " control node(s); wrote "
            << c.out << "/{perceive_summary.json,frames.csv,trajectory.json}\n";
  return 0;
}

// ---- control ------------------------------------------------------------------------------------------

struct ControlOptions {
  std::string backend, scenario, out;
  std::optional<double> duration_s;
  std::optional<std::uint64_t> seed;
  double clock_offset_s = 0.0;
  int domain = 0;
  std::string security;
  bool no_realtime = false;
  ConfigOptions config;
};

int runControl(const ControlOptions& c) {
  checkOutputDirectory(c.out);
  if (c.backend == "sim" && c.scenario.empty()) throw UsageError("--backend sim needs --scenario NAME");
  if (c.backend == "kinematic" && !c.scenario.empty()) throw UsageError("--scenario needs --backend sim");
  const auto config = c.config.system();
  const auto model = control::RobotModel::fromRobotConfig(config.robot, dataDir());
  live::LiveOptions o;
  if (c.seed) o.seed = *c.seed;
  o.realtime = !c.no_realtime;
  o.on_realtime_warning = [](const std::string& w) { std::cerr << "sonopath: warning: " << w << '\n'; };

  live::LiveParts parts;
  const auto scenario =
      c.backend == "sim" ? std::optional(sim::closedLoopScenarioByName(c.scenario)) : std::nullopt;
  const RobotHalf robot = buildRobotHalf(config, model, scenario, defaultCalibration(), o, parts);
  o.duration_s = c.duration_s.value_or(scenario ? scenario->duration_s : 3600.0);
  const dds::Domain domain =
      nodeDomain("control", c.domain, c.security, config.link, config.link.control_enclave);
  dds::RobotLinkOptions link_options;
  link_options.clock_offset_s = c.clock_offset_s;
  control::RobotBackend* backend = parts.backend;
  auto link = std::make_unique<dds::RobotLink>(
      domain, linkNames(config, model), *robot.buffer, [backend] { return backend->timeS(); }, link_options);
  parts.state_publisher = link.get();
  parts.source_name = "dds:" + std::to_string(c.domain);
  std::unique_ptr<WorldPublisher> world_out;
  if (robot.world) world_out = std::make_unique<WorldPublisher>(domain, robot.world->backend().snapshots());

  LiveRecorder recorder(c.out, {.cycles = true, .frames = false}, o, config.control.safety,
                        parts.control_rate_hz);
  o.records = &recorder;
  live::LiveRun run;
  {
    const InterruptHandler handler("control");
    run = live::runLive(parts, o, interrupts());
  }
  world_out.reset();
  recorder.close();
  nlohmann::json j = recorder.tally().json(run);
  j["link"] = {{"trajectories", link->counters().json()},
               {"cameras_matched", link->matchedCameras()},
               {"clock_offset_s", c.clock_offset_s},
               {"security", securityJson(domain)}};
  writeText(fs::path(c.out) / "control_summary.json", j.dump(2));
  if (!recorder.timeline().empty())
    drawTimeline((fs::path(c.out) / "timeline.png").string(), recorder.timeline(),
                 config.control.max_stiffness[0], "control " + run.backend);
  std::cout << "control " << run.backend << ": " << j["duration_s"].get<double>() << " s"
            << (run.interrupted ? " (interrupted)" : "") << "; trajectories "
            << j["link"]["trajectories"]["accepted"] << " accepted of "
            << j["link"]["trajectories"]["received"] << " received (" << j["link"]["trajectories"]["lost"]
            << " lost); frame → reference p50 " << j["frame_to_reference_ms"]["p50"].get<double>()
            << " ms; scanning " << (j["scanning_reached"].get<bool>() ? "reached" : "not reached")
            << "; wrote " << c.out << "/{control_summary.json,log.csv,timeline.png}\n";
  return 0;
}

}  // namespace

Command perceiveCommand(CLI::App& root) {
  auto* app = root.add_subcommand(
      "perceive", "The camera PC: camera → perception → the trajectory topic over DDS (docs/deployment.md)");
  app->footer("Writes DIR/{perceive_summary.json,frames.csv,trajectory.json}.");
  auto c = std::make_shared<PerceiveOptions>();
  app->add_option(
         "--source", c->source,
         "sim (the world the control node simulates), ros2 (the Azure Kinect ROS 2 driver) or a recording")
      ->required();
  app->add_option("--recording-config", c->recording_config,
                  "with --source ros2: a recording.yaml with the artery side, patient id and camera_to_base")
      ->check(CLI::ExistingFile);
  app->add_option("--driver-namespace", c->driver_namespace,
                  "with --source ros2: the driver's namespace, e.g. k4a/ (default: none)");
  app->add_option("--bodies", c->bodies, "with an .mkv source: its body-tracking JSON")
      ->check(CLI::ExistingFile);
  app->add_option("--out", c->out, "the output directory")->required()->type_name("DIR");
  addDomainOption(*app, c->domain);
  addSecurityOption(*app, c->security);
  addDurationOption(*app, c->duration_s, "seconds to run (default: the recording's length, or an hour)");
  addSeedOption(*app, "--seed", c->seed, "the simulated world's seed (default: 1)");
  c->faults.addTo(*app);
  app->add_option("--calibration", c->calibration, "with --source sim: the virtual Kinect's calibration")
      ->check(CLI::ExistingFile);
  app->add_option("--inject-delay-ms", c->inject_delay_ms,
                  "hold every trajectory this long before publishing it (tests of a slow link)")
      ->check(CLI::Range(0.0, 1000.0))
      ->default_val(0.0);
  c->config.addTo(*app);
  return {app, [c] { return runPerceive(*c); }};
}

Command controlCommand(CLI::App& root) {
  auto* app = root.add_subcommand(
      "control", "The robot PC: the trajectory topic over DDS → the 1 kHz controller (docs/deployment.md)");
  app->footer("Writes DIR/{control_summary.json,log.csv,timeline.png}.");
  auto c = std::make_shared<ControlOptions>();
  app->add_option("--backend", c->backend, "sim (the MuJoCo Panda) or kinematic (the stand-in arm)")
      ->required()
      ->check(CLI::IsMember({"sim", "kinematic"}));
  app->add_option("--scenario", c->scenario, "with --backend sim: the scenario")
      ->check(CLI::IsMember(sim::closedLoopScenarioNames()));
  app->add_option("--out", c->out, "the output directory")->required()->type_name("DIR");
  addDomainOption(*app, c->domain);
  addSecurityOption(*app, c->security);
  addDurationOption(*app, c->duration_s, "seconds to run (default: the scenario's, or an hour)");
  addSeedOption(*app, "--seed", c->seed, "the simulated world's seed (default: 1)");
  app->add_option("--clock-offset", c->clock_offset_s,
                  "the camera PC's clock minus this PC's, seconds, as chrony or PTP measures it")
      ->check(CLI::Range(-10.0, 10.0))
      ->default_val(0.0);
  app->add_flag("--no-realtime", c->no_realtime, "ask for no SCHED_FIFO, mlockall or core of its own");
  c->config.addTo(*app);
  return {app, [c] { return runControl(*c); }};
}

}  // namespace sonopath::apps
