// Acceptance on synthetic recordings rendered here with the real calibration's lens, depth noise and joint
// noise: the reference pipeline against the ground truth of the scene (not against itself).

#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <iostream>

#include <pcl/io/pcd_io.h>

#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/sim/synthetic_recording.hpp"
#include "sonopath/sim/trajectory_evaluation.hpp"
#include "test_paths.hpp"

using namespace sonopath;
namespace fs = std::filesystem;

namespace {

struct Run {
  sim::EvaluationReport report;
  std::vector<core::ScanTrajectory> trajectories;
  sim::GroundTruth truth;
};

fs::path synthesize(const std::string& scenario, std::uint64_t seed, int frames = 0) {
  const fs::path dir =
      fs::temp_directory_path() / ("sonopath-acceptance-" + scenario + "-" + std::to_string(seed));
  fs::remove_all(dir);
  sim::SynthOptions o;
  o.scenario = scenario;
  o.out_dir = dir.string();
  o.calibration_path = test::kCalibrationFile;
  o.seed = seed;
  o.max_frames = frames;
  sim::writeSyntheticRecording(o);
  return dir;
}

std::vector<core::ScanTrajectory> processRecording(const fs::path& dir, bool configured_patient = true) {
  const auto recording = perception::openRecording(dir.string());
  auto rec_config = recording->config();
  if (!configured_patient) rec_config.patient_body_id.reset();
  const auto config = perception::PerceptionConfig::fromConfig(
      core::ConfigTree::fromFile(std::string(test::kDataDir) + "/config/default.yaml"));
  perception::NeckPipeline pipeline(config, recording->depthIntrinsics(), rec_config);
  std::vector<core::ScanTrajectory> out;
  for (int i = 0; i < recording->frameCount(); ++i)
    out.push_back(pipeline.process(recording->frame(i)).trajectory);
  return out;
}

Run runScenario(const std::string& scenario, std::uint64_t seed, bool configured_patient = true) {
  const fs::path dir = synthesize(scenario, seed);
  Run run;
  run.trajectories = processRecording(dir, configured_patient);
  run.truth = sim::GroundTruth::fromFile((dir / "ground_truth.json").string());
  run.report = sim::evaluateTrajectories(run.trajectories, run.truth);
  std::cout << scenario << " (seed " << seed << "): " << run.report.toText();  // the figures, in the test log
  fs::remove_all(dir);
  return run;
}

// The accuracy figures, on every valid frame.
void expectAccurate(const sim::EvaluationReport& r) {
  EXPECT_EQ(r.false_valid_frames, 0) << r.toText();
  EXPECT_LE(r.skin_rms_mm, 1.5) << r.toText();
  EXPECT_LE(r.skin_max_mm, 5.0) << r.toText();
  EXPECT_LE(r.normal_error_deg.median, 5.0) << r.toText();
  EXPECT_LE(r.origin_error_mm.max, 20.0) << r.toText();
  EXPECT_LE(r.x_axis_error_deg.max, 5.0) << r.toText();
}

// Most frames whose trajectory is in view give one (a few settle or sit at the edge of the view).
void expectMostlyValid(const sim::EvaluationReport& r, double share) {
  EXPECT_GE(r.valid_visible_frames, share * r.truth_visible_frames) << r.toText();
}

// Every frame where `hidden` holds for the truth is invalid, with `reason` (or any reason when empty).
// Returns how many such frames there were.
int expectInvalidWhere(const Run& run, const std::function<bool(const sim::TruthFrame&)>& hidden,
                       const std::string& reason) {
  int count = 0;
  for (std::size_t i = 0; i < run.trajectories.size(); ++i) {
    if (!hidden(run.truth.frames[i])) continue;
    ++count;
    const auto& t = run.trajectories[i];
    EXPECT_FALSE(t.valid) << "frame " << i;
    if (reason.empty()) {
      EXPECT_FALSE(t.reason.empty()) << "frame " << i;
    } else {
      EXPECT_EQ(t.reason, reason) << "frame " << i;
    }
  }
  return count;
}

}  // namespace

TEST(SyntheticAccuracy, StillPatient) {
  const auto run = runScenario("static", 11);
  expectAccurate(run.report);
  expectMostlyValid(run.report, 0.8);
}

TEST(SyntheticAccuracy, StillPatientChosenWithoutABodyId) {
  const auto run = runScenario("static", 12, false);
  expectAccurate(run.report);  // the doctor is in view; the default choice must still be the patient
  expectMostlyValid(run.report, 0.8);
}

TEST(SyntheticAccuracy, HeadTurnIsFollowedWithinOneHundredMilliseconds) {
  const auto run = runScenario("head_turn", 13);
  expectAccurate(run.report);
  expectMostlyValid(run.report, 0.8);
  ASSERT_TRUE(run.report.head_angle_lag_ms.has_value());
  EXPECT_LE(std::abs(*run.report.head_angle_lag_ms), 100.0) << run.report.toText();
  EXPECT_LE(run.report.head_angle_rms_deg, 8.0) << run.report.toText();
}

TEST(SyntheticAccuracy, ForwardTilt) {
  const auto run = runScenario("tilt", 14);
  expectAccurate(run.report);
  expectMostlyValid(run.report, 0.8);
}

TEST(SyntheticAccuracy, WholeBodySway) {
  const auto run = runScenario("sway", 15);
  expectAccurate(run.report);
  expectMostlyValid(run.report, 0.8);
}

TEST(SyntheticAccuracy, HandOcclusionIsInvalidWithAReason) {
  const auto run = runScenario("occlusion", 16);
  expectAccurate(run.report);
  const int hidden = expectInvalidWhere(
      run, [](const sim::TruthFrame& t) { return !t.trajectory_visible; }, "");
  EXPECT_GT(hidden, 3);  // the scenario does hide the trajectory
}

TEST(SyntheticAccuracy, MissingPatientIsInvalidWithReasonNoPatient) {
  const auto run = runScenario("patient_leaves", 17);
  expectAccurate(run.report);
  const int absent = expectInvalidWhere(
      run, [](const sim::TruthFrame& t) { return !t.patient_present; }, "no patient");
  EXPECT_GT(absent, 10);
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
