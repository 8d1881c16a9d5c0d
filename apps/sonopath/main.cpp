// sonopath: the command-line tool. Exit codes: 0 success, 2 bad input or usage, 1 internal error.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "campaign_command.hpp"
#include "cli.hpp"
#include "config_command.hpp"
#include "export_command.hpp"
#include "figures.hpp"
#include "live_command.hpp"
#include "model_command.hpp"
#include "node_commands.hpp"
#include "progress_bar.hpp"
#include "simulate_command.hpp"
#include "sonopath/control/robot_description.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/quantile.hpp"
#include "sonopath/experiment/trajectory_evaluation.hpp"
#include "sonopath/perception/depth_mode.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/recording_scenario.hpp"
#include "sonopath/sim/synthetic_recording.hpp"

namespace fs = std::filesystem;
using namespace sonopath;
using apps::checkOutputDirectory;
using apps::Command;
using apps::createOutputDirectory;
using apps::writeText;

namespace {

double median(const std::vector<double>& v) {
  return core::quantile(v, 0.5);
}

Command synthCommand(CLI::App& root) {
  auto* app = root.add_subcommand("synth", "Write a synthetic recording with ground truth (docs/formats.md)");
  app->footer("Writes DIR/{recording.yaml,calibration.json,body_tracking.json,depth/,ground_truth.json}.");
  auto o = std::make_shared<sim::SynthOptions>();
  auto joint_noise_mm = std::make_shared<double>(1e3 * o->joint_noise_m);
  auto side = std::make_shared<std::string>("right"), mode = std::make_shared<std::string>("NFOV_UNBINNED");
  app->add_option("--scenario", o->scenario, "what the patient does")
      ->required()
      ->check(CLI::IsMember(sim::recordingScenarioNames()));
  app->add_option("--out", o->out_dir, "the recording's directory")->required()->type_name("DIR");
  apps::addSeedOption(*app, "--seed", o->seed, "the noise's and the motion's seed");
  app->add_option("--frames", o->max_frames, "frames to write (default: the scenario's)")
      ->check(CLI::Range(1, 100000));
  app->add_option("--side", *side, "the artery side")
      ->check(CLI::IsMember({"left", "right"}))
      ->capture_default_str();
  app->add_option("--calibration", o->calibration_path, "the Kinect calibration (default: the bundled one)")
      ->check(CLI::ExistingFile);
  app->add_option("--joint-noise-mm", *joint_noise_mm, "skeleton joint noise per axis, 1σ")
      ->check(apps::finiteIn(0.0, 1000.0))
      ->capture_default_str();
  std::vector<std::string> modes;
  for (auto m : {perception::DepthMode::kNfovUnbinned, perception::DepthMode::kNfov2x2Binned,
                 perception::DepthMode::kWfov2x2Binned, perception::DepthMode::kWfovUnbinned})
    modes.push_back(perception::toString(m));
  app->add_option("--depth-mode", *mode, "the Azure Kinect depth mode")
      ->check(CLI::IsMember(modes))
      ->capture_default_str();
  return {app, [=] {
            sim::SynthOptions options = *o;
            checkOutputDirectory(options.out_dir);
            if (options.calibration_path.empty()) options.calibration_path = apps::defaultCalibration();
            options.joint_noise_m = 1e-3 * *joint_noise_mm;
            options.side = *side == "left" ? perception::ArterySide::kLeft : perception::ArterySide::kRight;
            options.depth_mode = perception::depthModeFromString(*mode);
            apps::ProgressBar bar("synth " + options.scenario);
            const auto summary =
                sim::writeSyntheticRecording(options, [&](int done, int total) { bar.update(done, total); });
            std::cout << "wrote " << summary.frames << " frames to " << options.out_dir << " ("
                      << summary.occluded_frames << " with the trajectory occluded, " << summary.absent_frames
                      << " without the patient)\n";
            return 0;
          }};
}

struct ProcessOptions {
  std::string recording, out, bodies;
  apps::ConfigOptions config;
  std::optional<int> show_frame;
  bool causal = false;
};

int process(const ProcessOptions& o) {
  checkOutputDirectory(o.out);
  const auto tree = o.config.load();
  const auto config = system::SystemConfig::fromConfig(tree).perception;

  const auto bodies = o.bodies.empty() ? std::nullopt : std::optional(o.bodies);
  const auto recording = perception::openRecording(o.recording, bodies);
  if (!fs::is_directory(o.recording) && !bodies)
    std::cerr << "sonopath: note: no --bodies given: " << o.recording
              << " is processed without skeletons (every frame: no patient)\n";
  const auto intrinsics = recording->depthIntrinsics();
  perception::NeckPipeline pipeline(config, intrinsics, recording->config());

  std::vector<core::ScanTrajectory> trajectories;
  std::vector<double> total, head, frame_ms, crop, cylinder, mls, surface, traj;
  std::map<std::string, int> reasons;
  // Pictures (a) and (b) show --show-frame, else the first valid frame, else the first frame.
  std::optional<perception::FrameResult> shown;
  std::optional<perception::RecordingFrame> shown_frame;
  const int n = recording->frameCount();
  if (o.show_frame && (*o.show_frame < 0 || *o.show_frame >= n))
    throw UsageError("--show-frame must be in 0.." + std::to_string(n - 1));
  {
    apps::ProgressBar bar("process");
    perception::processRecording(
        *recording, pipeline,
        o.causal ? perception::FrameSmoothing::kCausal : perception::FrameSmoothing::kWholeRecording,
        [&](const perception::RecordingFrame& frame, perception::FrameResult& r) {
          trajectories.push_back(r.trajectory);
          total.push_back(r.times.total_ms);
          head.push_back(r.times.head_ms), frame_ms.push_back(r.times.frame_ms);
          crop.push_back(r.times.crop_ms);
          cylinder.push_back(r.times.cylinder_ms), mls.push_back(r.times.mls_ms);
          surface.push_back(r.times.surface_ms), traj.push_back(r.times.trajectory_ms);
          if (!r.trajectory.valid) ++reasons[core::invalidReasonName(r.trajectory.reason)];
          const bool better = !shown || (!shown->trajectory.valid && r.trajectory.valid);
          if (o.show_frame ? frame.index == *o.show_frame : better) shown = r, shown_frame = frame;
        },
        [&](int done, int all) { bar.update(done, all); });
  }
  // The colour picture's image is read before anything is written: a broken one leaves no output behind.
  cv::Mat colour_image;
  if (shown && recording->colourStream()) {
    colour_image = recording->colourImage(shown_frame->index);
    if (colour_image.empty())
      std::cerr << "sonopath: note: frame " << shown_frame->index
                << "'s capture has no colour image: no colour_overlay.png\n";
  }
  createOutputDirectory(o.out);
  perception::writeTrajectoryJson((fs::path(o.out) / "trajectory.json").string(), trajectories);
  const int valid = static_cast<int>(
      std::count_if(trajectories.begin(), trajectories.end(), [](auto& t) { return t.valid; }));
  nlohmann::json summary = {{"recording", o.recording},
                            {"frames", n},
                            {"valid_frames", valid},
                            {"median_ms_per_frame", median(total)},
                            {"stage_median_ms",
                             {{"head", median(head)},
                              {"scan_frame", median(frame_ms)},
                              {"cylinder_crop", median(crop)},
                              {"neck_cylinder", median(cylinder)},
                              {"mls", median(mls)},
                              {"surface_and_slice", median(surface)},
                              {"trajectory", median(traj)}}},
                            {"invalid_reasons", reasons},
                            {"smoothing", o.causal ? "causal" : "whole_recording"},
                            {"config", tree.source()},
                            {"overrides", o.config.sets}};
  writeText(fs::path(o.out) / "summary.json", summary.dump(2));

  bool colour_drawn = false;
  if (shown) {
    apps::drawDepthOverlay((fs::path(o.out) / "depth_overlay.png").string(), *shown_frame, *shown,
                           intrinsics);
    apps::drawNeckCloud((fs::path(o.out) / "neck_cloud.png").string(), *shown);
    apps::drawTrajectoriesOverTime((fs::path(o.out) / "trajectories_over_time.png").string(), trajectories,
                                   *shown, intrinsics);
    if (!colour_image.empty()) {
      apps::drawColourOverlay((fs::path(o.out) / "colour_overlay.png").string(), colour_image, *shown_frame,
                              *shown, *recording->colourStream(), perception::RayTable(intrinsics));
      colour_drawn = true;
    }
  }
  std::cout << valid << " of " << n << " frames valid; median " << median(total) << " ms per frame; wrote "
            << o.out
            << "/{trajectory.json,summary.json,depth_overlay.png,neck_cloud.png,trajectories_over_time.png"
            << (colour_drawn ? ",colour_overlay.png" : "") << "}\n";
  return 0;
}

Command processCommand(CLI::App& root) {
  auto* app = root.add_subcommand("process", "Scan frames and probe trajectories from a recording");
  app->footer(
      "Writes DIR/{trajectory.json,summary.json,depth_overlay.png,neck_cloud.png,trajectories_over_time.png} "
      "and colour_overlay.png when the recording has colour.\nRECORDING: a k4arecorder .mkv (--bodies: its "
      "body-tracking JSON, matched by timestamp) or a recording directory (docs/formats.md).");
  auto o = std::make_shared<ProcessOptions>();
  app->add_option("RECORDING", o->recording, "a recording directory or a k4arecorder .mkv")
      ->required()
      ->check(CLI::ExistingPath);
  app->add_option("--out", o->out, "the output directory")->required()->type_name("DIR");
  app->add_option("--bodies", o->bodies, "the .mkv's body-tracking JSON")->check(CLI::ExistingFile);
  o->config.addTo(*app);
  app->add_option("--show-frame", o->show_frame,
                  "the frame pictures (a) and (b) show (default: the first valid)");
  app->add_flag("--causal", o->causal,
                "each frame as a live system saw it (default: smoothed over the recording)");
  return {app, [o] { return process(*o); }};
}

Command evaluateCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("evaluate", "Compare process's trajectories with a synthetic recording's truth");
  app->footer("Prints the figures. Writes DIR/evaluation.json.");
  auto dir = std::make_shared<std::string>(), truth = std::make_shared<std::string>();
  app->add_option("DIR", *dir, "an output directory of process")->required()->check(CLI::ExistingDirectory);
  app->add_option("--truth", *truth, "the recording's ground_truth.json")
      ->required()
      ->check(CLI::ExistingFile);
  return {app, [=] {
            const auto est = perception::readTrajectoryJson((fs::path(*dir) / "trajectory.json").string());
            const auto report = experiment::evaluateTrajectories(est, sim::GroundTruth::fromFile(*truth));
            std::cout << report.toText();
            writeText(fs::path(*dir) / "evaluation.json", report.toJson());
            return 0;
          }};
}

// Its own executable: it interposes malloc to count allocations, which no other command should run on. Its
// options, --help among them, are sonopath-bench's.
Command benchCommand(CLI::App& root) {
  auto* app =
      root.add_subcommand("bench", "Time the 1 kHz controller or perception (`sonopath bench --help`)");
  app->set_help_flag();
  app->prefix_command();
  return {app, [app]() -> int { apps::execSibling("sonopath-bench", app->remaining()); }};
}

// The two kinds of scenario, each listed from its own table with what it does.
std::string scenarioList() {
  std::ostringstream out;
  const auto list = [&](const char* title, const std::vector<std::string>& names, const auto& describe) {
    out << title << '\n';
    for (const auto& name : names) out << "  " << name << ": " << describe(name) << '\n';
  };
  list("recording scenarios (synth):", sim::recordingScenarioNames(),
       [](const std::string& n) { return sim::recordingScenarioByName(n).description; });
  list("closed-loop scenarios (simulate, live --source sim):", sim::closedLoopScenarioNames(),
       [](const std::string& n) { return sim::closedLoopScenarioByName(n).description; });
  return out.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Ultrasound scanning robot: perception, navigation and control (README.md)", "sonopath");
  app.set_version_flag("--version", SONOPATH_VERSION);
  app.require_subcommand(1);
  app.footer(scenarioList());
  const std::vector<Command> commands = {
      synthCommand(app),      processCommand(app),        apps::exportCommand(app),
      evaluateCommand(app),   apps::modelCommand(app),    apps::configCommand(app),
      benchCommand(app),      apps::simulateCommand(app), apps::campaignCommand(app),
      apps::liveCommand(app), apps::perceiveCommand(app), apps::controlCommand(app)};
  return apps::runCommandLine(app, commands, argc, argv);
}
