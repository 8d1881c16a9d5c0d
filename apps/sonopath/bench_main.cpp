// sonopath-bench: the timing commands, an executable of its own because it interposes malloc to count the
// heap allocations of the 1 kHz cycle and of a perception frame (instrumentation/); `sonopath bench …`
// runs it. `sonopath bench controller --help` and `sonopath bench perception --help` list the options.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "cli.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/angles.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/quantile.hpp"
#include "sonopath/experiment/closed_loop_report.hpp"
#include "sonopath/experiment/trajectory_evaluation.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"
#include "sonopath/instrumentation/scanning_cycle.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception_io/open_recording.hpp"

namespace sonopath::apps {

namespace {

struct BenchOptions {
  long steps = 200000;
  int frames = 0;  // 0: every frame
  std::string recording, bodies, json;
  ConfigOptions config;
};

namespace fs = std::filesystem;
using nlohmann::json;

int benchController(const BenchOptions& o) {
  const long steps = o.steps;
  const auto config = o.config.system();
  const auto model = control::RobotModel::fromRobotConfig(config.robot, dataDir());
  instrumentation::ScanningCycle cycle(model, config.control, config.navigation);

  // Warm up (caches, the approach into scanning), then time every step on its own.
  for (int k = 0; k < 2000; ++k)
    if (cycle.step() != control::StopReason::kNone)
      throw std::logic_error("bench: the scanning cycle stopped");
  std::vector<double> us(static_cast<std::size_t>(steps));
  long scanning = 0, stopped = 0;
  std::int64_t allocations = 0;
  {
    instrumentation::CountAllocations count;
    for (auto& t : us) {
      const auto start = std::chrono::steady_clock::now();
      const control::StopReason stop = cycle.step();
      const auto end = std::chrono::steady_clock::now();
      t = std::chrono::duration<double, std::micro>(end - start).count();
      scanning += cycle.scanning();
      stopped += stop != control::StopReason::kNone;
    }
    allocations = count.count();
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double q) { return core::quantileOfSorted(us, q); };
  const nlohmann::json j = {
      {"controller_step_us",
       {{"median", at(0.5)}, {"p99", at(0.99)}, {"p999", at(0.999)}, {"max", us.back()}}},
      {"allocations_per_step", static_cast<double>(allocations) / static_cast<double>(steps)},
      {"steps", steps},
      {"scanning_fraction", static_cast<double>(scanning) / static_cast<double>(steps)},
      {"stopped_steps", stopped}};
  std::cout << std::fixed << std::setprecision(2) << "controller step over " << steps
            << " cycles (buffer read, model, navigation, controller): median " << at(0.5) << " µs, p99 "
            << at(0.99) << " µs, p99.9 " << at(0.999) << " µs, max " << us.back() << " µs; " << allocations
            << " heap allocations; " << 100.0 * j["scanning_fraction"].get<double>()
            << " % of cycles scanning\n";
  if (!o.json.empty()) writeText(o.json, j.dump(2));
  return stopped == 0 ? 0 : 1;
}

json spreadMs(const std::vector<double>& ms) {
  return {{"median", core::quantile(ms, 0.5)}, {"p99", core::quantile(ms, 0.99)}};
}

// One method's run over the frames: stage times, trajectories, allocations per frame.
struct MethodRun {
  std::vector<double> total, head, scan_frame, crop, cylinder, mls, surface, trajectory;
  std::vector<core::ScanTrajectory> trajectories;
  std::vector<std::int64_t> allocations;

  void add(const perception::FrameResult& r, std::int64_t allocated) {
    total.push_back(r.times.total_ms);
    head.push_back(r.times.head_ms);
    scan_frame.push_back(r.times.frame_ms);
    crop.push_back(r.times.crop_ms);
    cylinder.push_back(r.times.cylinder_ms);
    mls.push_back(r.times.mls_ms);
    surface.push_back(r.times.surface_ms);
    trajectory.push_back(r.times.trajectory_ms);
    trajectories.push_back(r.trajectory);
    allocations.push_back(allocated);
  }
  // Mean and largest count over the frames after the first (which sizes the buffers).
  json allocationFigures() const {
    std::int64_t sum = 0, most = 0;
    for (std::size_t i = 1; i < allocations.size(); ++i)
      sum += allocations[i], most = std::max(most, allocations[i]);
    const auto later = static_cast<double>(allocations.size() > 1 ? allocations.size() - 1 : 1);
    return {{"mean", static_cast<double>(sum) / later},
            {"max", most},
            {"first_frame", allocations.empty() ? 0 : allocations[0]}};
  }
  json toJson(bool reference, const sim::GroundTruth* truth) const {
    json stages = {{"head", spreadMs(head)},
                   {"scan_frame", spreadMs(scan_frame)},
                   {"cylinder_crop", spreadMs(crop)},
                   {"neck_cylinder", spreadMs(cylinder)}};
    if (reference) {
      stages["mls"] = spreadMs(mls);
      stages["surface_and_slice"] = spreadMs(surface);
      stages["trajectory"] = spreadMs(trajectory);
    } else {
      stages["scan_line_fit"] = spreadMs(trajectory);
    }
    const auto valid =
        std::count_if(trajectories.begin(), trajectories.end(), [](auto& t) { return t.valid; });
    json j = {{"total_ms", spreadMs(total)}, {"stages_ms", stages}, {"valid_frames", valid}};
    if (truth) {
      const auto report = experiment::evaluateTrajectories(trajectories, *truth);
      j["rms_mm"] = report.skin_rms_mm;
      j["normal_median_deg"] = report.normal_error_deg.median;
      j["normal_p95_deg"] = report.normal_error_deg.p95;
      j["false_valid_frames"] = report.false_valid_frames;
      // The ends of the line, where the visible neck ends (under the chin, toward the shoulders).
      std::vector<double> ends;
      for (std::size_t i = 0; i < trajectories.size(); ++i) {
        const auto& t = trajectories[i];
        if (!t.valid || t.normals.empty()) continue;
        for (const std::size_t k : {std::size_t{0}, t.normals.size() - 1}) {
          Eigen::Vector3d n;
          truth->frames[i].neck.distance(t.skin_points_m[k], &n);
          ends.push_back(core::angleBetweenDeg(t.normals[k], n));
        }
      }
      j["normal_ends_deg"] = {{"median", core::quantile(ends, 0.5)},
                              {"max", ends.empty() ? 0.0 : *std::max_element(ends.begin(), ends.end())}};
    }
    return j;
  }
};

// The fast path against the reference on the frames both found valid: point by point.
json agreement(const MethodRun& reference, const MethodRun& fast) {
  std::vector<double> skin_mm, normal_deg;
  int frames = 0;
  for (std::size_t i = 0; i < reference.trajectories.size(); ++i) {
    const auto& r = reference.trajectories[i];
    const auto& f = fast.trajectories[i];
    if (!r.valid || !f.valid || r.skin_points_m.size() != f.skin_points_m.size()) continue;
    ++frames;
    for (std::size_t k = 0; k < r.skin_points_m.size(); ++k) {
      skin_mm.push_back(1e3 * (r.skin_points_m[k] - f.skin_points_m[k]).norm());
      normal_deg.push_back(core::angleBetweenDeg(r.normals[k], f.normals[k]));
    }
  }
  const auto spread = [](const std::vector<double>& v) {
    return json{{"median", core::quantile(v, 0.5)},
                {"p95", core::quantile(v, 0.95)},
                {"max", core::quantile(v, 1.0)}};
  };
  return {{"frames", frames}, {"skin_mm", spread(skin_mm)}, {"normal_deg", spread(normal_deg)}};
}

int benchPerception(const BenchOptions& o) {
  const std::string& path = o.recording;
  auto reference_config = o.config.system().perception;
  reference_config.method = perception::PerceptionMethod::kReference;
  // Every stage on every frame: a frame estimate not yet trusted would skip the surface's stages, so the
  // bench lifts the uncertainty limits (its accuracy figures then include frames a live system would not
  // yet have trusted; `process --causal` gives those).
  reference_config.max_origin_sigma_m = std::numeric_limits<double>::infinity();
  reference_config.max_azimuth_sigma_rad = std::numeric_limits<double>::infinity();
  auto fast_config = reference_config;
  fast_config.method = perception::PerceptionMethod::kFast;

  const auto recording =
      perception::openRecording(path, o.bodies.empty() ? std::nullopt : std::optional(o.bodies));
  int frames = recording->frameCount();
  if (o.frames > 0) frames = std::min(o.frames, frames);
  std::optional<sim::GroundTruth> truth;
  if (const auto file = fs::path(path) / "ground_truth.json"; fs::is_regular_file(file)) {
    truth = sim::GroundTruth::fromFile(file.string());
    if (static_cast<int>(truth->frames.size()) < frames)
      throw InputError(file.string() + ": " + std::to_string(truth->frames.size()) +
                       " frames, the recording has " + std::to_string(recording->frameCount()));
    truth->frames.resize(static_cast<std::size_t>(frames));
  }

  const auto intrinsics = recording->depthIntrinsics();
  perception::NeckPipeline reference(reference_config, intrinsics, recording->config());
  perception::NeckPipeline fast(fast_config, intrinsics, recording->config());
  perception::FrameResult reference_result, fast_result;
  MethodRun reference_run, fast_run;
  std::vector<double> decode_ms;
  // Both methods on each frame in turn, so that the machine's load falls on both alike.
  for (int i = 0; i < frames; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const auto frame = recording->frame(i);
    decode_ms.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
    std::int64_t allocated = 0;
    {
      instrumentation::CountAllocations count;
      fast.process(frame, fast_result);
      allocated = count.count();
    }
    fast_run.add(fast_result, allocated);
    {
      instrumentation::CountAllocations count;
      reference.process(frame, reference_result);
      allocated = count.count();
    }
    reference_run.add(reference_result, allocated);
  }

  const double ref_ms = core::quantile(reference_run.total, 0.5),
               fast_ms = core::quantile(fast_run.total, 0.5);
  const sim::GroundTruth* t = truth ? &*truth : nullptr;
  const auto fast_allocations = fast_run.allocationFigures();
  json j = {{"recording", path},
            {"frames", frames},
            {"depth_size", {intrinsics.width(), intrinsics.height()}},
            {"decode_ms", spreadMs(decode_ms)},
            {"reference", reference_run.toJson(true, t)},
            {"fast", fast_run.toJson(false, t)},
            {"speedup_median", fast_ms > 0 ? ref_ms / fast_ms : 0.0},
            {"fast_vs_reference", agreement(reference_run, fast_run)},
            {"allocations_per_frame",
             {{"fast", fast_allocations["mean"]},
              {"fast_max", fast_allocations["max"]},
              {"fast_first_frame", fast_allocations["first_frame"]},
              {"reference", reference_run.allocationFigures()["mean"]}}}};
  std::cout << std::fixed << std::setprecision(3) << "perception over " << frames << " frames of " << path
            << " (" << intrinsics.width() << "x" << intrinsics.height() << "): reference median " << ref_ms
            << " ms, fast median " << fast_ms << " ms (p99 " << core::quantile(fast_run.total, 0.99)
            << "), speedup " << std::setprecision(1) << j["speedup_median"].get<double>()
            << "x; fast allocations per frame after the first " << fast_allocations["mean"].get<double>()
            << std::setprecision(3);
  if (t)
    std::cout << "; skin RMS reference " << j["reference"]["rms_mm"].get<double>() << " / fast "
              << j["fast"]["rms_mm"].get<double>() << " mm, normal median "
              << j["reference"]["normal_median_deg"].get<double>() << " / "
              << j["fast"]["normal_median_deg"].get<double>() << " deg";
  std::cout << "; decoding " << core::quantile(decode_ms, 0.5) << " ms a frame (apart)\n";
  if (!o.json.empty()) writeText(o.json, j.dump(2));
  return 0;
}

}  // namespace

}  // namespace sonopath::apps

int main(int argc, char** argv) {
  using namespace sonopath::apps;
  CLI::App app("Time the 1 kHz controller or perception; counts the heap allocations of both",
               "sonopath bench");
  app.require_subcommand(1);
  auto o = std::make_shared<BenchOptions>();
  const auto json = [&](CLI::App& sub) {
    sub.add_option("--json", o->json, "also write the figures to this file")->type_name("FILE");
  };

  auto* controller =
      app.add_subcommand("controller", "The scanning cycle's time per step and its allocations");
  controller->footer("Prints the figures; writes --json FILE if given.");
  controller->add_option("--steps", o->steps, "steps to time")
      ->check(CLI::Range(1000L, 100000000L))
      ->capture_default_str();
  json(*controller);
  o->config.addTo(*controller);

  auto* perception = app.add_subcommand(
      "perception", "Reference and fast perception side by side: stages, speedup, accuracy");
  perception->footer("Prints the figures; writes --json FILE if given.");
  perception->add_option("RECORDING", o->recording, "a recording directory or a k4arecorder .mkv")
      ->required()
      ->check(CLI::ExistingPath);
  perception->add_option("--bodies", o->bodies, "the .mkv's body-tracking JSON")->check(CLI::ExistingFile);
  perception->add_option("--frames", o->frames, "frames to process (default: all)")
      ->check(CLI::Range(1, 1000000));
  json(*perception);
  o->config.addTo(*perception);

  return runCommandLine(
      app,
      {{controller, [o] { return benchController(*o); }}, {perception, [o] { return benchPerception(*o); }}},
      argc, argv);
}
