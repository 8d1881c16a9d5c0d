#pragma once
// `sonopath synth`: renders a scenario into a directory recording exactly as the real tools write one
// (calibration.json, recording.yaml, depth/%06d.png, body_tracking.json) plus ground_truth.json.

#include <cstdint>
#include <functional>
#include <string>

#include "sonopath/perception/recording_config.hpp"
#include "sonopath/sim/camera_placement.hpp"
#include "sonopath/sim/virtual_kinect.hpp"

namespace sonopath::sim {

struct SynthOptions {
  std::string scenario = "static";
  std::string out_dir;
  std::string calibration_path;  // a real calibration.json; its depth intrinsics and distortion are used
  std::uint64_t seed = 1;
  double joint_noise_m = 0.007;  // per axis, 1σ: ≈ 12 mm RMS per joint, the paper's "less than 15 mm"
  DepthNoise depth_noise;
  perception::ArterySide side = perception::ArterySide::kRight;
  perception::DepthMode depth_mode = perception::DepthMode::kNfovUnbinned;
  CameraPlacement camera;
  int max_frames = 0;  // 0: the whole scenario
};

struct SynthSummary {
  int frames = 0;
  int occluded_frames = 0;
  int absent_frames = 0;
};

SynthSummary writeSyntheticRecording(const SynthOptions& options,
                                     const std::function<void(int, int)>& progress = nullptr);

}  // namespace sonopath::sim
