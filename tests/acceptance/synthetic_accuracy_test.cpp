// Acceptance on synthetic recordings rendered here with the real calibration's lens, depth noise and joint
// noise: the reference pipeline and the fast path, each on the same recording, against the ground truth of
// the scene (not against themselves).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <iostream>
#include <optional>

#include <pcl/io/pcd_io.h>

#include "sonopath/core/angles.hpp"
#include "sonopath/experiment/trajectory_evaluation.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/sim/synthetic_recording.hpp"
#include "test_paths.hpp"

using namespace sonopath;
namespace fs = std::filesystem;

namespace {

struct PipelineRun {
  experiment::EvaluationReport report;
  std::vector<core::ScanTrajectory> trajectories;
  sim::GroundTruth truth;
};

fs::path synthesize(const std::string& scenario, std::uint64_t seed, int frames = 0,
                    std::optional<double> joint_noise_m = std::nullopt) {
  const fs::path dir =
      fs::temp_directory_path() / ("sonopath-acceptance-" + scenario + "-" + std::to_string(seed));
  fs::remove_all(dir);
  sim::SynthOptions o;
  o.scenario = scenario;
  o.out_dir = dir.string();
  o.calibration_path = test::kCalibrationFile;
  o.seed = seed;
  o.max_frames = frames;
  if (joint_noise_m) o.joint_noise_m = *joint_noise_m;
  sim::writeSyntheticRecording(o);
  return dir;
}

// As `sonopath process` runs it: frame estimates smoothed over the whole recording, unless causal.
std::vector<core::ScanTrajectory> processRecording(
    const fs::path& dir, bool configured_patient = true, const std::string& method = "reference",
    perception::FrameSmoothing smoothing = perception::FrameSmoothing::kWholeRecording) {
  const auto recording = perception::openRecording(dir.string());
  auto rec_config = recording->config();
  if (!configured_patient) rec_config.patient_body_id.reset();
  auto tree = core::ConfigTree::fromFile(std::string(test::kDataDir) + "/config/default.yaml");
  tree.applyOverride("perception.method=" + method);
  const auto config = perception::PerceptionConfig::fromConfig(tree);
  perception::NeckPipeline pipeline(config, recording->depthIntrinsics(), rec_config);
  std::vector<core::ScanTrajectory> out;
  perception::processRecording(
      *recording, pipeline, smoothing,
      [&](const perception::RecordingFrame&, perception::FrameResult& r) { out.push_back(r.trajectory); });
  return out;
}

struct Runs {
  PipelineRun reference, fast;
};

Runs runScenario(const std::string& scenario, std::uint64_t seed, bool configured_patient = true) {
  const fs::path dir = synthesize(scenario, seed);
  Runs runs;
  for (auto [run, method] : {std::pair{&runs.reference, "reference"}, std::pair{&runs.fast, "fast"}}) {
    run->trajectories = processRecording(dir, configured_patient, method);
    run->truth = sim::GroundTruth::fromFile((dir / "ground_truth.json").string());
    run->report = experiment::evaluateTrajectories(run->trajectories, run->truth);
    std::cout << scenario << " (seed " << seed << ", " << method << "): " << run->report.toText();
  }
  fs::remove_all(dir);
  return runs;
}

// The accuracy figures, on every valid frame. The fast path bridges the strip a hand or the probe
// hides, so a frame the truth calls hidden may be valid there (and is then held to the same figures).
void expectAccurate(const experiment::EvaluationReport& r, bool bridges = false) {
  // The fast path may be valid where the truth calls the line hidden; never off the truth.
  EXPECT_EQ(r.false_valid_frames - (bridges ? r.hidden_valid_frames : 0), 0) << r.toText();
  EXPECT_LE(r.skin_rms_mm, 1.5) << r.toText();
  EXPECT_LE(r.skin_max_mm, 5.0) << r.toText();
  EXPECT_LE(r.normal_error_deg.median, 5.0) << r.toText();
  EXPECT_LE(r.origin_error_mm.max, 20.0) << r.toText();
  EXPECT_LE(r.x_axis_error_deg.max, 5.0) << r.toText();
}

// Most frames whose trajectory is in view give one (a few settle or sit at the edge of the view).
void expectMostlyValid(const experiment::EvaluationReport& r, double share = 0.8) {
  EXPECT_GE(r.valid_visible_frames, share * r.truth_visible_frames) << r.toText();
}

// Every frame where `hidden` holds for the truth is invalid, with `reason` (or any reason without one).
// Returns how many such frames there were.
int expectInvalidWhere(const PipelineRun& run, const std::function<bool(const sim::TruthFrame&)>& hidden,
                       std::optional<core::InvalidReason> reason) {
  int count = 0;
  for (std::size_t i = 0; i < run.trajectories.size(); ++i) {
    if (!hidden(run.truth.frames[i])) continue;
    ++count;
    const auto& t = run.trajectories[i];
    EXPECT_FALSE(t.valid) << "frame " << i;
    if (!reason) {
      EXPECT_NE(t.reason, core::InvalidReason::kNone) << "frame " << i;
    } else {
      EXPECT_EQ(t.reason, *reason) << "frame " << i;
    }
  }
  return count;
}

}  // namespace

// The fast path against the reference on the frames both found valid, point by point: most points agree
// outright (skin within 0.3 mm, normal within 1°), and where they do not, the fast path is on average no
// farther from the truth than the reference (skin to within 0.01 mm: in the still scenarios both are within
// 0.05 mm of it where they differ, and which is the nearer turns on the last digit). The reference is an
// estimate too: in the head turn its normals reach 6° off the truth (p95 3.5°) where the fast path's stay
// under 4° (p95 1.1°), and 85 % of the points agree; in the still scenarios nearly all.
void expectFastAgreesWithReference(const Runs& runs) {
  using core::angleBetweenDeg;
  int points = 0, agreeing = 0;
  double skin_r = 0, skin_f = 0, normal_r = 0, normal_f = 0;  // summed errors where the two differ
  for (std::size_t i = 0; i < runs.reference.trajectories.size(); ++i) {
    const auto& r = runs.reference.trajectories[i];
    const auto& f = runs.fast.trajectories[i];
    if (!r.valid || !f.valid) continue;
    const auto& neck = runs.reference.truth.frames[i].neck;
    ASSERT_EQ(r.skin_points_m.size(), f.skin_points_m.size());
    for (std::size_t k = 0; k < r.skin_points_m.size(); ++k) {
      ++points;
      Eigen::Vector3d n_r, n_f;
      const double d_r = std::abs(neck.distance(r.skin_points_m[k], &n_r));
      const double d_f = std::abs(neck.distance(f.skin_points_m[k], &n_f));
      if ((r.skin_points_m[k] - f.skin_points_m[k]).norm() <= 0.0003 &&
          angleBetweenDeg(r.normals[k], f.normals[k]) <= 1.0) {
        ++agreeing;
        continue;
      }
      skin_r += d_r, skin_f += d_f;
      normal_r += angleBetweenDeg(r.normals[k], n_r), normal_f += angleBetweenDeg(f.normals[k], n_f);
    }
  }
  ASSERT_GT(points, 1000);
  const int differing = points - agreeing;
  EXPECT_GE(agreeing, 0.8 * points) << differing << " of " << points << " points differ";
  if (differing == 0) return;
  EXPECT_LE(skin_f, skin_r + 1e-5 * differing)
      << "mean skin error where they differ: fast " << 1e3 * skin_f / differing << " mm, reference "
      << 1e3 * skin_r / differing << " mm";
  EXPECT_LE(normal_f, normal_r) << "mean normal error where they differ: fast " << normal_f / differing
                                << "°, reference " << normal_r / differing << "°";
}

// Both pipelines: the figures, and most frames valid; and the fast one agrees with the reference.
void expectAccurateAndMostlyValid(const Runs& runs) {
  for (const PipelineRun* run : {&runs.reference, &runs.fast}) {
    expectAccurate(run->report, run == &runs.fast);
    expectMostlyValid(run->report);
  }
  expectFastAgreesWithReference(runs);
}

TEST(SyntheticAccuracy, StillPatient) {
  expectAccurateAndMostlyValid(runScenario("static", 11));
}

TEST(SyntheticAccuracy, StillPatientChosenWithoutABodyId) {
  // The doctor is in view; the default choice must still be the patient.
  expectAccurateAndMostlyValid(runScenario("static", 12, false));
}

TEST(SyntheticAccuracy, HeadTurnIsFollowedWithinOneHundredMilliseconds) {
  const auto runs = runScenario("head_turn", 13);
  expectAccurateAndMostlyValid(runs);
  for (const PipelineRun* run : {&runs.reference, &runs.fast}) {
    ASSERT_TRUE(run->report.head_angle_lag_ms.has_value());
    EXPECT_LE(std::abs(*run->report.head_angle_lag_ms), 100.0) << run->report.toText();
    EXPECT_LE(run->report.head_angle_rms_deg, 8.0) << run->report.toText();
  }
}

// Issue 16's recording: 12 frames at 30 Hz, the head turned 30° in 0.4 s, 10 mm of joint noise. Offline
// nearly every frame is valid and none is wrong; what a live system would have seen (causal) is never wrong
// either. Seed 4 is one the skeleton's face alone made three false-valid frames of (azimuth 5–6°).
TEST(SyntheticAccuracy, AQuickHeadTurnGivesNoWrongFrame) {
  for (const std::uint64_t seed : {4, 7}) {
    const fs::path dir = synthesize("look_away", seed, 12, 0.010);
    const auto truth = sim::GroundTruth::fromFile((dir / "ground_truth.json").string());
    const auto offline = experiment::evaluateTrajectories(processRecording(dir), truth);
    std::cout << "look_away (seed " << seed << ", offline): " << offline.toText();
    EXPECT_GE(offline.valid_frames, 11) << offline.toText();
    EXPECT_EQ(offline.false_valid_frames, 0) << offline.toText();
    EXPECT_LE(offline.origin_error_mm.median, 5.0) << offline.toText();
    EXPECT_LE(offline.x_axis_error_deg.median, 1.5) << offline.toText();
    EXPECT_LE(offline.azimuth_error_deg.max, 5.0) << offline.toText();
    EXPECT_LE(offline.skin_rms_mm, 1.5) << offline.toText();
    const auto causal = experiment::evaluateTrajectories(
        processRecording(dir, true, "reference", perception::FrameSmoothing::kCausal), truth);
    std::cout << "look_away (seed " << seed << ", causal): " << causal.toText();
    EXPECT_EQ(causal.false_valid_frames, 0) << causal.toText();
    fs::remove_all(dir);
  }
}

TEST(SyntheticAccuracy, ForwardTilt) {
  expectAccurateAndMostlyValid(runScenario("tilt", 14));
}

TEST(SyntheticAccuracy, WholeBodySway) {
  expectAccurateAndMostlyValid(runScenario("sway", 15));
}

TEST(SyntheticAccuracy, HandOcclusionIsInvalidWithAReason) {
  const auto runs = runScenario("occlusion", 16);
  expectAccurate(runs.reference.report);
  const int hidden = expectInvalidWhere(
      runs.reference, [](const sim::TruthFrame& t) { return !t.trajectory_visible; }, std::nullopt);
  EXPECT_GT(hidden, 3);  // the scenario does hide the trajectory
  // The fast path bridges what it can under the hand (measured: 2 of the hidden frames) and stays on the
  // skin.
  expectAccurate(runs.fast.report, true);
}

TEST(SyntheticAccuracy, MissingPatientIsInvalidWithReasonNoPatient) {
  const auto runs = runScenario("patient_leaves", 17);
  for (const PipelineRun* run : {&runs.reference, &runs.fast}) {
    expectAccurate(run->report, run == &runs.fast);
    const int absent = expectInvalidWhere(
        *run, [](const sim::TruthFrame& t) { return !t.patient_present; }, core::InvalidReason::kNoPatient);
    EXPECT_GT(absent, 10);
  }
}

TEST(SyntheticAccuracy, PointCloudRecordingGivesTheSameTrajectoryAsDepth) {
  // Recorded point clouds (clouds/*.pcd, metres) are the other input: the same frames as clouds must give the
  // same result as the depth images they were unprojected from.
  const fs::path depth_dir = synthesize("static", 18, 10);
  const fs::path cloud_dir = depth_dir.string() + "-clouds";
  fs::remove_all(cloud_dir);
  fs::copy(depth_dir, cloud_dir, fs::copy_options::recursive);
  fs::remove_all(cloud_dir / "depth");
  fs::create_directories(cloud_dir / "clouds");
  const auto rec = perception::openRecording(depth_dir.string());
  const perception::RayTable rays(rec->depthIntrinsics());
  for (int i = 0; i < rec->frameCount(); ++i) {
    const auto f = rec->frame(i);
    perception::Cloud cloud;
    for (int v = 0; v < f.depth_mm.rows; ++v)
      for (int u = 0; u < f.depth_mm.cols; ++u)
        if (const auto z = f.depth_mm.at<std::uint16_t>(v, u); z && rays.valid(u, v)) {
          const auto p = rays.point(u, v, 1e-3f * z);
          cloud.emplace_back(p.x(), p.y(), p.z());
        }
    char name[32];
    std::snprintf(name, sizeof name, "%06d.pcd", i);
    ASSERT_EQ(pcl::io::savePCDFileBinary((cloud_dir / "clouds" / name).string(), cloud), 0);
  }
  const auto from_depth = processRecording(depth_dir), from_clouds = processRecording(cloud_dir);
  ASSERT_EQ(from_depth.size(), from_clouds.size());
  int valid = 0;
  for (std::size_t i = 0; i < from_depth.size(); ++i) {
    ASSERT_EQ(from_depth[i].valid, from_clouds[i].valid) << "frame " << i << ": " << from_clouds[i].reason;
    if (!from_depth[i].valid) continue;
    ++valid;
    for (std::size_t k = 0; k < from_depth[i].skin_points_m.size(); ++k)
      EXPECT_LT((from_depth[i].skin_points_m[k] - from_clouds[i].skin_points_m[k]).norm(), 1e-4);
  }
  EXPECT_GT(valid, 3);
  fs::remove_all(depth_dir);
  fs::remove_all(cloud_dir);
}
