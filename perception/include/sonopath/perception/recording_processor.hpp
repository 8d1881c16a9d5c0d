#pragma once
// A whole recording through the pipeline. Causal: each frame as a live system would have seen it, from the
// frames before it. Smoothed (what `process` runs): a first pass estimates every frame's scan frame, a
// fixed-interval smoother gives each the best estimate the whole recording allows (early frames and frames
// inside an occlusion gain most), and a second pass builds the trajectories in those frames.

#include <functional>

#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

enum class FrameSmoothing { kCausal, kWholeRecording };

// `each` sees every frame's result in order (the frame read for it, its result); `progress` (optional) the
// frames done of the passes' total.
void processRecording(const Recording& recording, NeckPipeline& pipeline, FrameSmoothing smoothing,
                      const std::function<void(const RecordingFrame&, FrameResult&)>& each,
                      const std::function<void(int done, int total)>& progress = nullptr);

}  // namespace sonopath::perception
