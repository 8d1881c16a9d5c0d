// The fast path's real-time rule: once a frame has sized the buffers, NeckPipeline::process allocates
// nothing — whatever the frame turns out to be (settling, valid, occluded by the passing hand). malloc is
// interposed (allocation counter), so this is a binary of its own.

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/sim/synthetic_recording.hpp"
#include "test_paths.hpp"

using namespace sonopath;
namespace fs = std::filesystem;

TEST(NeckPipelineRealtime, TheFastPathAllocatesNothingAfterTheFirstFrame) {
  const fs::path dir = fs::temp_directory_path() / "sonopath-pipeline-realtime";
  fs::remove_all(dir);
  sim::SynthOptions o;
  o.scenario = "occlusion";
  o.out_dir = dir.string();
  o.calibration_path = test::kCalibrationFile;
  o.seed = 5;
  o.max_frames = 34;  // the hand hides the scan line from frame 28 on
  sim::writeSyntheticRecording(o);

  const auto recording = perception::openRecording(dir.string());
  auto tree = core::ConfigTree::fromFile(std::string(test::kDataDir) + "/config/default.yaml");
  tree.applyOverride("perception.method=fast");
  // Wide limits: the surface's stages run from the first frames on (at the defaults the estimate is trusted
  // only once the rigid segments have learned their shapes, 25 frames in).
  tree.applyOverride("perception.scan_frame.max_origin_sigma_m=0.03");
  tree.applyOverride("perception.scan_frame.max_azimuth_sigma_rad=0.3");
  const auto config = perception::PerceptionConfig::fromConfig(tree);
  perception::NeckPipeline reused(config, recording->depthIntrinsics(), recording->config());
  perception::NeckPipeline fresh(config, recording->depthIntrinsics(), recording->config());
  perception::FrameResult result;
  std::set<core::InvalidReason> seen;
  int valid = 0;
  for (int i = 0; i < recording->frameCount(); ++i) {
    const auto frame = recording->frame(i);
    std::int64_t allocations = 0;
    {
      instrumentation::CountAllocations count;
      reused.process(frame, result);
      allocations = count.count();
    }
    if (i > 0) {
      EXPECT_EQ(allocations, 0) << "frame " << i << ": " << result.trajectory.reasonText();
    }
    valid += result.trajectory.valid;
    seen.insert(result.trajectory.reason);
    // Reused storage carries nothing over: the same result as a fresh FrameResult each frame.
    const auto expected = fresh.process(frame).trajectory;
    ASSERT_EQ(result.trajectory.valid, expected.valid) << "frame " << i;
    EXPECT_EQ(result.trajectory.reason, expected.reason) << "frame " << i;
    ASSERT_EQ(result.trajectory.poses.size(), expected.poses.size()) << "frame " << i;
    for (std::size_t k = 0; k < expected.poses.size(); ++k)
      EXPECT_EQ(result.trajectory.poses[k].position_m, expected.poses[k].position_m) << "frame " << i;
    EXPECT_EQ(result.trajectory.frame.origin_m, expected.frame.origin_m) << "frame " << i;
  }
  // The recording took the pipeline down more than one path.
  EXPECT_GT(valid, 10);
  EXPECT_GE(seen.size(), 3u) << "uncertain, valid and at least one occluded kind";
  fs::remove_all(dir);
}
