#include "live_setup.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/sim/clinic_camera.hpp"
#include "sonopath/sim/scan_world.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

std::atomic<int> g_interrupts{0};

extern "C" void onInterrupt(int) {
  if (g_interrupts.fetch_add(1) >= 1) _exit(130);
}

}  // namespace

const std::atomic<int>& interrupts() {
  return g_interrupts;
}

InterruptHandler::InterruptHandler(const std::string& command) {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
  std::cerr << "sonopath " << command
            << ": running; Ctrl-C (or SIGTERM) winds it down, a second one exits at once" << std::endl;
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

namespace {

void addWindows(const std::string& text, const std::string& option, std::vector<core::Interval>& out) {
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) out.push_back(system::parseFaultWindow(item, option));
}

}  // namespace

void FaultOptions::addTo(CLI::App& app) {
  app.add_option("--camera-blackout", camera_blackout, "no frames in these windows")->type_name("S:D[,S:D]");
  app.add_option("--perception-stall", perception_stall, "perception blocked in these windows")
      ->type_name("S:D[,S:D]");
  app.add_option("--skeleton-loss", skeleton_loss, "frames without skeletons in these windows")
      ->type_name("S:D[,S:D]");
}

system::SensorFaults FaultOptions::faults() const {
  system::SensorFaults f;
  addWindows(camera_blackout, "--camera-blackout", f.camera_blackouts);
  addWindows(perception_stall, "--perception-stall", f.perception_stalls);
  addWindows(skeleton_loss, "--skeleton-loss", f.skeleton_losses);
  return f;
}

RobotHalf buildRobotHalf(const system::SystemConfig& config, const control::RobotModel& model,
                         const std::optional<sim::ClosedLoopScenario>& scenario,
                         const std::string& calibration, live::LiveOptions& o, live::LiveParts& parts) {
  RobotHalf h;
  h.buffer = std::make_unique<system::TrajectoryBuffer>();
  // The kinematic stand-in ignores torques: its q̇ obeys no dynamics, so the F/T bias cannot be estimated
  // against the model there (it has no sensor to drift either).
  control::ControllerParams control = config.control;
  if (!scenario) control.wrench_bias.enabled = false;
  h.cycle = std::make_unique<system::ControlCycle>(model, control, config.navigation, *h.buffer);
  parts.model = &model;
  parts.cycle = h.cycle.get();
  if (scenario) {
    sim::LiveWorldOptions w;
    w.scenario = *scenario;
    w.seed = o.seed;
    w.world = config.simulation;
    w.calibration_path = calibration;
    h.world = std::make_unique<sim::LiveWorld>(model, w);
    parts.backend = &h.world->backend();
    parts.truth = &h.world->backend();
    parts.control_rate_hz = h.world->controlRateHz();
    parts.backend_name = "sim";
    o.scenario = scenario->name;
  } else {
    h.arm = std::make_unique<system::KinematicBackend>(model, readyPose(), *h.cycle);
    parts.backend = h.arm.get();
    parts.backend_name = "kinematic";
  }
  return h;
}

core::JointVector readyPose() {
  core::JointVector q;
  q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  return q;
}

std::unique_ptr<perception::Recording> openSourceRecording(const std::string& source,
                                                           const std::string& bodies) {
  if (!fs::exists(source))
    throw InputError(source + ": no such recording (--source takes sim or a recording)");
  if (!fs::is_directory(source) && bodies.empty())
    std::cerr << "sonopath: note: no --bodies given: " << source
              << " is replayed without skeletons (every frame: no patient)\n";
  return perception::openRecording(source,
                                   bodies.empty() ? std::nullopt : std::optional<std::string>(bodies));
}

Eigen::Isometry3d simulatorCameraPlacement(const control::RobotModel& model,
                                           const perception::Recording& recording, std::uint64_t seed) {
  const sim::ScanWorld placement(model.description(), sim::PatientShape{}, system::SimulationParams{}, seed);
  return sim::ClinicCamera(placement, recording.depthIntrinsics(), recording.config().depth_mode, 0.0)
      .baseFromCamera();
}

}  // namespace sonopath::apps
