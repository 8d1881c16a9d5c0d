#include "sonopath/perception/recording_processor.hpp"

namespace sonopath::perception {

void processRecording(const Recording& recording, NeckPipeline& pipeline, FrameSmoothing smoothing,
                      const std::function<void(const RecordingFrame&, FrameResult&)>& each,
                      const std::function<void(int, int)>& progress) {
  const int n = recording.frameCount();
  const bool smooth = smoothing == FrameSmoothing::kWholeRecording;
  const int total = smooth ? 2 * n : n;
  FrameResult r;
  // Offline, each frame's times are both passes' (the head, the skeleton's frame and the neck's cylinder
  // run in the first only).
  std::vector<StageTimes> estimate_times;
  if (smooth) {
    for (int i = 0; i < n; ++i) {
      pipeline.estimate(recording.frame(i), r);
      estimate_times.push_back(r.times);
      if (progress) progress(i + 1, total);
    }
    pipeline.smoothEstimates();
  }
  for (int i = 0; i < n; ++i) {
    const RecordingFrame frame = recording.frame(i);
    if (smooth) {
      pipeline.processSmoothed(frame, static_cast<std::size_t>(i), r);
      const StageTimes& first = estimate_times[static_cast<std::size_t>(i)];
      r.times.head_ms += first.head_ms;
      r.times.frame_ms += first.frame_ms;
      r.times.crop_ms += first.crop_ms;
      r.times.cylinder_ms += first.cylinder_ms;
      r.times.total_ms += first.total_ms;
    } else
      pipeline.process(frame, r);
    each(frame, r);
    if (progress) progress((smooth ? n : 0) + i + 1, total);
  }
}

}  // namespace sonopath::perception
