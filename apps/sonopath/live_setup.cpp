#include "live_setup.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "sonopath/core/error.hpp"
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

InterruptHandler::InterruptHandler() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, &old_int_);
  sigaction(SIGTERM, &sa, &old_term_);
}

InterruptHandler::~InterruptHandler() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

void addFaults(const std::string& text, const std::string& option, live::FaultKind kind,
               live::FaultSchedule& out) {
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');)
    out.windows.push_back(live::parseFaultWindow(kind, item, option));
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
