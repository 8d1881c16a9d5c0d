// sonopath: the command-line tool. Exit codes: 0 success, 2 bad input or usage, 1 internal error.

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <string>
#include <vector>

#include "campaign_command.hpp"
#include "cli.hpp"
#include "config_command.hpp"
#include "export_command.hpp"
#include "figures.hpp"
#include "live_command.hpp"
#include "model_command.hpp"
#include "progress_bar.hpp"
#include "simulate_command.hpp"
#include "sonopath/control/robot_description.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception/trajectory_json.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/recording_scenario.hpp"
#include "sonopath/sim/synthetic_recording.hpp"
#include "sonopath/sim/trajectory_evaluation.hpp"

namespace fs = std::filesystem;
using namespace sonopath;
using apps::Args;
using apps::checkOutputDirectory;
using apps::createOutputDirectory;
using apps::dataDir;
using apps::toInteger;
using apps::writeText;

namespace {

constexpr const char* kUsage = R"(usage:
  sonopath synth --scenario NAME --out DIR [--seed S] [--frames N] [--side left|right] [--calibration FILE]
                 [--joint-noise-mm SIGMA]   (per axis, 1σ; default 7)
                 [--depth-mode NFOV_UNBINNED|NFOV_2X2BINNED|WFOV_2X2BINNED|WFOV_UNBINNED]
  sonopath process RECORDING --out DIR [--bodies FILE] [--config FILE] [--set key=value]... [--show-frame I]
                   [--causal]   (default: scan frames smoothed over the whole recording)
  sonopath export RECORDING --frame I --out CLOUD.ply|CLOUD.pcd [--colour]
  sonopath evaluate DIR --truth RECORDING/ground_truth.json
  sonopath model --q q1,...,q7 [--dq dq1,...,dq7] [--config FILE] [--set key=value]... [--json]
  sonopath config --dump [--config FILE] [--set key=value]...   (the effective config: every value, checked,
                  with the file or --set it came from)
  sonopath bench controller [--steps N] [--json FILE] [--config FILE] [--set key=value]...
  sonopath bench perception RECORDING [--bodies FILE] [--frames N] [--json FILE] [--config FILE]
                 [--set key=value]...   (reference and fast side by side: stages, speedup, accuracy)
  sonopath simulate --scenario NAME --out DIR [--seed S] [--duration S] [--config FILE] [--set key=value]...
  sonopath simulate --episode-seed S --out DIR [--duration S] ...   (replays one campaign episode)
           either form: [--snapshots T[,T...]]   (pictures of the scene at these times; default: the
                        scenario's, none for an episode)
  sonopath campaign --episodes N --out DIR [--seed S] [--duration S] [--jobs J] [--config FILE]
                    [--set key=value]...   (randomized fault episodes; under mpirun/srun the ranks split them)
  sonopath live --source sim --scenario NAME --out DIR [--duration S] [--seed S] [--no-realtime]
  sonopath live --source RECORDING [--bodies FILE] --out DIR [--duration S] [--no-realtime]
                [--camera-blackout S:D[,S:D]] [--perception-stall S:D] [--skeleton-loss S:D]
                [--config FILE] [--set key=value]...   (camera, perception, 1 kHz control in wall time)
RECORDING: a k4arecorder .mkv (--bodies: its body-tracking JSON, matched by timestamp) or a recording
directory (docs/formats.md).
)";

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

int synth(int argc, char** argv) {
  const Args args(
      argc, argv, 2,
      {"scenario", "out", "seed", "frames", "side", "calibration", "depth-mode", "joint-noise-mm"});
  sim::SynthOptions o;
  o.scenario = args.need("scenario");
  o.out_dir = args.need("out");
  checkOutputDirectory(o.out_dir);
  o.calibration_path =
      args.get("calibration").value_or(dataDir() + "/calibration/azure-kinect-calibration-001514394512.json");
  if (auto s = args.get("seed")) o.seed = apps::toSeed(*s, "--seed");
  if (auto f = args.get("frames")) o.max_frames = static_cast<int>(toInteger(*f, "--frames"));
  if (auto j = args.get("joint-noise-mm")) {
    o.joint_noise_m = 1e-3 * apps::toNumber(*j, "--joint-noise-mm");
    if (!(o.joint_noise_m >= 0)) throw UsageError("--joint-noise-mm must be a number ≥ 0");
  }
  if (auto side = args.get("side")) {
    if (*side != "left" && *side != "right") throw UsageError("--side must be left or right");
    o.side = *side == "left" ? perception::ArterySide::kLeft : perception::ArterySide::kRight;
  }
  if (auto mode = args.get("depth-mode")) o.depth_mode = perception::depthModeFromString(*mode);
  sim::recordingScenarioByName(o.scenario);  // an unknown name is a usage error before any file is written
  apps::ProgressBar bar("synth " + o.scenario);
  const auto summary = sim::writeSyntheticRecording(o, [&](int done, int total) { bar.update(done, total); });
  std::cout << "wrote " << summary.frames << " frames to " << o.out_dir << " (" << summary.occluded_frames
            << " with the trajectory occluded, " << summary.absent_frames << " without the patient)\n";
  return 0;
}

int process(int argc, char** argv) {
  const Args args(argc, argv, 2, {"out", "bodies", "config", "set", "show-frame"}, {"causal"});
  if (args.positional.size() != 1) throw UsageError("process takes one RECORDING");
  const std::string out = args.need("out");
  checkOutputDirectory(out);
  const auto tree = loadConfig(args);
  const auto config = perception::PerceptionConfig::fromConfig(tree);

  const auto recording = perception::openRecording(args.positional[0], args.get("bodies"));
  if (!fs::is_directory(args.positional[0]) && !args.has("bodies"))
    std::cerr << "sonopath: note: no --bodies given: " << args.positional[0]
              << " is processed without skeletons (every frame: no patient)\n";
  const auto intrinsics = recording->depthIntrinsics();
  perception::NeckPipeline pipeline(config, intrinsics, recording->config());

  std::vector<core::ScanTrajectory> trajectories;
  std::vector<double> total, frame_ms, crop, cylinder, mls, surface, traj;
  std::map<std::string, int> reasons;
  // Pictures (a) and (b) show --show-frame, else the first valid frame, else the first frame.
  std::optional<perception::FrameResult> shown;
  std::optional<perception::RecordingFrame> shown_frame;
  const int n = recording->frameCount();
  std::optional<long> show_frame;
  if (auto f = args.get("show-frame")) {
    show_frame = toInteger(*f, "--show-frame");
    if (*show_frame < 0 || *show_frame >= n)
      throw UsageError("--show-frame must be in 0.." + std::to_string(n - 1));
  }
  const bool causal = args.has("causal");
  {
    apps::ProgressBar bar("process");
    perception::processRecording(
        *recording, pipeline,
        causal ? perception::FrameSmoothing::kCausal : perception::FrameSmoothing::kWholeRecording,
        [&](const perception::RecordingFrame& frame, perception::FrameResult& r) {
          trajectories.push_back(r.trajectory);
          total.push_back(r.times.total_ms);
          frame_ms.push_back(r.times.frame_ms), crop.push_back(r.times.crop_ms);
          cylinder.push_back(r.times.cylinder_ms), mls.push_back(r.times.mls_ms);
          surface.push_back(r.times.surface_ms), traj.push_back(r.times.trajectory_ms);
          if (!r.trajectory.valid) ++reasons[core::invalidReasonName(r.trajectory.reason)];
          const bool better = !shown || (!shown->trajectory.valid && r.trajectory.valid);
          if (show_frame ? frame.index == *show_frame : better) shown = r, shown_frame = frame;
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
  createOutputDirectory(out);
  perception::writeTrajectoryJson((fs::path(out) / "trajectory.json").string(), trajectories);
  const int valid = static_cast<int>(
      std::count_if(trajectories.begin(), trajectories.end(), [](auto& t) { return t.valid; }));
  nlohmann::json summary = {{"recording", args.positional[0]},
                            {"frames", n},
                            {"valid_frames", valid},
                            {"median_ms_per_frame", median(total)},
                            {"stage_median_ms",
                             {{"scan_frame", median(frame_ms)},
                              {"cylinder_crop", median(crop)},
                              {"neck_cylinder", median(cylinder)},
                              {"mls", median(mls)},
                              {"surface_and_slice", median(surface)},
                              {"trajectory", median(traj)}}},
                            {"invalid_reasons", reasons},
                            {"smoothing", causal ? "causal" : "whole_recording"},
                            {"config", tree.source()},
                            {"overrides", args.sets}};
  writeText(fs::path(out) / "summary.json", summary.dump(2));

  bool colour_drawn = false;
  if (shown) {
    apps::drawDepthOverlay((fs::path(out) / "depth_overlay.png").string(), *shown_frame, *shown, intrinsics);
    apps::drawNeckCloud((fs::path(out) / "neck_cloud.png").string(), *shown);
    apps::drawTrajectoriesOverTime((fs::path(out) / "trajectories_over_time.png").string(), trajectories,
                                   *shown, intrinsics);
    if (!colour_image.empty()) {
      apps::drawColourOverlay((fs::path(out) / "colour_overlay.png").string(), colour_image, *shown_frame,
                              *shown, *recording->colourStream(), perception::RayTable(intrinsics));
      colour_drawn = true;
    }
  }
  std::cout << valid << " of " << n << " frames valid; median " << median(total) << " ms per frame; wrote "
            << out
            << "/{trajectory.json,summary.json,depth_overlay.png,neck_cloud.png,trajectories_over_time.png"
            << (colour_drawn ? ",colour_overlay.png" : "") << "}\n";
  return 0;
}

int evaluate(int argc, char** argv) {
  const Args args(argc, argv, 2, {"truth"});
  if (args.positional.size() != 1) throw UsageError("evaluate takes one output DIR");
  const auto dir = fs::path(args.positional[0]);
  const auto est = perception::readTrajectoryJson((dir / "trajectory.json").string());
  const auto truth = sim::GroundTruth::fromFile(args.need("truth"));
  const auto report = sim::evaluateTrajectories(est, truth);
  std::cout << report.toText();
  writeText(dir / "evaluation.json", report.toJson());
  return 0;
}

// The two kinds of scenario, listed from their own tables: names only, or with what each does.
void printScenarios(std::ostream& out, bool described) {
  const auto list = [&](const char* title, const std::vector<std::string>& names, const auto& describe) {
    out << title << (described ? "\n" : " ");
    for (const auto& name : names)
      if (described)
        out << "  " << name << ": " << describe(name) << '\n';
      else
        out << name << ' ';
    if (!described) out << '\n';
  };
  list("recording scenarios (synth):", sim::recordingScenarioNames(),
       [](const std::string& n) { return sim::recordingScenarioByName(n).description; });
  list("closed-loop scenarios (simulate, live --source sim):", sim::closedLoopScenarioNames(),
       [](const std::string& n) { return sim::closedLoopScenarioByName(n).description; });
}

void printUsage(std::ostream& out) {
  out << kUsage;
  printScenarios(out, false);
}

int run(int argc, char** argv) {
  const std::string cmd = argc > 1 ? argv[1] : "";
  if (cmd == "synth") return synth(argc, argv);
  if (cmd == "process") return process(argc, argv);
  if (cmd == "export") return apps::exportCommand(argc, argv);
  if (cmd == "evaluate") return evaluate(argc, argv);
  if (cmd == "model") return apps::modelCommand(argc, argv);
  if (cmd == "config") return apps::configCommand(argc, argv);
  // Its own executable: it interposes malloc to count allocations, which no other command should run on.
  if (cmd == "bench") apps::execSibling("sonopath-bench", argc, argv, 2);
  if (cmd == "simulate") return apps::simulateCommand(argc, argv);
  if (cmd == "campaign") return apps::campaignCommand(argc, argv);
  if (cmd == "live") return apps::liveCommand(argc, argv);
  if (cmd == "--help" || cmd == "-h" || cmd == "help") {
    std::cout << kUsage;
    printScenarios(std::cout, true);
    return 0;
  }
  throw UsageError(cmd.empty() ? "no command" : "unknown command '" + cmd + "'");
}

}  // namespace

int main(int argc, char** argv) {
  return apps::guarded([&] { return run(argc, argv); }, printUsage);
}
