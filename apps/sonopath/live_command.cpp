#include "live_command.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/live/live_report.hpp"
#include "sonopath/live/live_runner.hpp"
#include "sonopath/perception/trajectory_json.hpp"
#include "sonopath/sim/closed_loop_report.hpp"
#include "timeline_plot.hpp"

namespace fs = std::filesystem;

namespace sonopath::apps {

namespace {

std::atomic<int> g_interrupts{0};

// First SIGINT/SIGTERM: the run winds down (the arm to rest, the summary written). Second: out at once.
extern "C" void onInterrupt(int) {
  if (g_interrupts.fetch_add(1) >= 1) _exit(130);
}

class InterruptHandler {
 public:
  InterruptHandler() {
    struct sigaction sa {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptHandler() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction old_int_ = {};
  struct sigaction old_term_ = {};
};

// "S:D[,S:D…]" for one fault option.
void addFaults(const Args& args, const std::string& option, live::FaultKind kind, live::FaultSchedule& out) {
  const auto text = args.get(option);
  if (!text) return;
  std::stringstream in(*text);
  for (std::string item; std::getline(in, item, ',');) {
    out.windows.push_back(live::parseFaultWindow(kind, item, "--" + option));
  }
}

}  // namespace

int liveCommand(int argc, char** argv) {
  const Args args(argc, argv, 2,
                  {"source", "scenario", "bodies", "duration", "seed", "out", "config", "set", "calibration",
                   "camera-blackout", "perception-stall", "skeleton-loss"},
                  {"no-realtime"});
  if (!args.positional.empty())
    throw UsageError("live takes no positional arguments (the source is --source)");
  const std::string source = args.need("source");
  const std::string out = args.need("out");
  checkOutputDirectory(out);
  live::LiveOptions o;
  if (source == "sim") {
    o.scenario = sim::closedLoopScenarioByName(args.need("scenario"));
    if (args.has("bodies")) throw UsageError("--bodies is for a recording source, not --source sim");
  } else {
    if (args.has("scenario")) throw UsageError("--scenario needs --source sim");
    if (!fs::exists(source))
      throw InputError(source + ": no such recording (--source takes sim or a recording)");
    o.recording = source;
    o.bodies = args.get("bodies");
    if (!fs::is_directory(source) && !o.bodies)
      std::cerr << "sonopath: note: no --bodies given: " << source
                << " is replayed without skeletons (every frame: no patient)\n";
  }
  if (auto d = args.get("duration")) o.duration_s = toDuration(*d, "--duration");
  if (auto s = args.get("seed")) o.seed = toSeed(*s, "--seed");
  addFaults(args, "camera-blackout", live::FaultKind::CameraBlackout, o.faults);
  addFaults(args, "perception-stall", live::FaultKind::PerceptionStall, o.faults);
  addFaults(args, "skeleton-loss", live::FaultKind::SkeletonLoss, o.faults);
  o.realtime = !args.has("no-realtime");
  o.on_realtime_warning = [](const std::string& w) { std::cerr << "sonopath: warning: " << w << '\n'; };
  o.data_dir = dataDir();
  o.config = loadConfig(args);
  o.calibration_path = args.get("calibration")
                           .value_or(o.data_dir + "/calibration/azure-kinect-calibration-001514394512.json");
  const auto control = control::ControllerParams::fromConfig(o.config);

  live::LiveRun run;
  {
    const InterruptHandler handler;
    run = live::runLive(o, g_interrupts);
  }

  createOutputDirectory(out);
  const auto cycles = live::cycleLogs(run);
  std::vector<sim::FrameLog> frames;
  for (const auto& f : run.frames) frames.push_back(f.log);
  sim::writeCycleCsv((fs::path(out) / "log.csv").string(), cycles);
  sim::writeFrameCsv((fs::path(out) / "frames.csv").string(), frames);
  perception::writeTrajectoryJson((fs::path(out) / "trajectory.json").string(), run.trajectories);
  const std::string summary = live::liveSummaryJson(run, cycles, o, control.safety);
  writeText(fs::path(out) / "live_summary.json", summary);
  if (!cycles.empty())
    drawTimeline((fs::path(out) / "timeline.png").string(), cycles, control.max_stiffness[0],
                 "live " + run.source);
  const auto j = nlohmann::json::parse(summary);
  std::cout << "live " << run.source << ": " << j["duration_s"].get<double>() << " s"
            << (run.interrupted ? " (interrupted)" : "") << "; frames " << j["frames"]["processed"] << " of "
            << j["frames"]["captured"] << " processed (" << j["frames"]["valid"]
            << " valid); frame → reference p50 " << j["frame_to_reference_ms"]["p50"].get<double>()
            << " ms; control period p99 " << j["control_period_us"]["p99"].get<double>()
            << " µs, missed deadlines " << j["missed_deadlines"] << "; wrote " << out
            << "/{live_summary.json,log.csv,frames.csv,trajectory.json,timeline.png}\n";
  return 0;
}

}  // namespace sonopath::apps
