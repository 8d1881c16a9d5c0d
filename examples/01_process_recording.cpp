// Example 1: process a recording from C++, as `sonopath process` does.
//
//   01_process_recording RECORDING SHARE_DIR OUT.json
//
// RECORDING is a recording directory or a k4arecorder .mkv (its skeletons then come from the body-tracking
// JSON: openRecording's second argument); SHARE_DIR is the installed data (<prefix>/share/sonopath). Every
// frame goes through the neck pipeline with its scan frame smoothed over the whole recording, and the
// trajectories are written as trajectory.json (docs/formats.md).
#include <cstdio>
#include <string>
#include <vector>

#include "sonopath/core/config_tree.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/invalid_reason.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"

using namespace sonopath;

int main(int argc, char** argv) try {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s RECORDING SHARE_DIR OUT.json\n", argv[0]);
    return 2;
  }
  const auto recording = perception::openRecording(argv[1]);

  // The system config: the defaults sonopath ships, then overrides, as `--set` gives them on the command
  // line. The fast path fits the skin on the scan line only (≈ 1 ms a frame instead of ≈ 0.6 s).
  auto config = core::ConfigTree::fromFile(std::string(argv[2]) + "/config/default.yaml");
  config.applyOverride("perception.method=fast");
  // The camera's lens and the recording's settings (depth mode, artery side) come with the recording.
  perception::NeckPipeline pipeline(perception::PerceptionConfig::fromConfig(config),
                                    recording->depthIntrinsics(), recording->config());

  std::vector<core::ScanTrajectory> trajectories;
  int valid = 0;
  perception::processRecording(
      *recording, pipeline, perception::FrameSmoothing::kWholeRecording,
      [&](const perception::RecordingFrame&, perception::FrameResult& result) {
        const core::ScanTrajectory& t = result.trajectory;
        if (t.valid) {
          ++valid;
          const Eigen::Vector3d& p = t.poses.front().position_m;  // camera frame, 3 cm under the skin
          std::printf("frame %3d: %zu poses, first at (%+.3f, %+.3f, %+.3f) m\n", t.index, t.poses.size(),
                      p.x(), p.y(), p.z());
        } else {
          std::printf("frame %3d: invalid, %s\n", t.index, core::invalidReasonName(t.reason));
        }
        trajectories.push_back(t);
      });
  perception::writeTrajectoryJson(argv[3], trajectories);
  std::printf("%d of %d frames valid; wrote %s\n", valid, recording->frameCount(), argv[3]);
  return valid > 0 ? 0 : 1;
} catch (const sonopath::Error& e) {  // a bad file or setting: the message names it
  std::fprintf(stderr, "%s: %s\n", e.kind(), e.what());
  return 2;
}
