#pragma once
// The reference perception pipeline, one frame at a time (paper "3D Vision"): patient → the head's rotation
// registered on its surface (head_tracker.hpp) → the skeleton's scan frame, predicted → cylinder crop → the
// neck's cylinder fitted (neck_cylinder.hpp) into the frame's estimate → PCL MLS → CGAL surface ∩ XY plane →
// trajectory (or the fast path's scan-line fit) → the frame's origin anchored to that skin. A frame that
// cannot give a trustworthy trajectory is marked invalid with a reason, never given a wrong one. Live, each
// frame is estimated from the frames before it (process()); offline the frame estimates of the whole
// recording are smoothed first (estimate(), smoothedEstimates(), then process() with the smoothed estimate:
// recording_processor.hpp runs the two passes).

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/perception/body.hpp"
#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/cylinder_crop.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

class Recording;
enum class FrameSmoothing;

// Wall time per stage, milliseconds.
struct StageTimes {
  double head_ms = 0, frame_ms = 0, crop_ms = 0, cylinder_ms = 0, mls_ms = 0, surface_ms = 0,
         trajectory_ms = 0;
  double total_ms = 0;
};

struct FrameResult {
  core::ScanTrajectory trajectory;
  BodyRoles roles;
  CylinderCrop crop;     // what was segmented, for pictures
  bool cropped = false;  // crop holds this frame's segmentation
  Cloud::Ptr neck_raw;
  NormalCloud::Ptr neck_smoothed;  // reference method only
  double fit_rms_m = 0;
  StageTimes times;
};

// The perception module's facade: its stages (patient choice, head tracker, frame estimate, crop, cylinder,
// MLS, slicer, scan-line fit, trajectory) are private to it.
class NeckPipeline {
 public:
  NeckPipeline(const PerceptionConfig& config, const CameraIntrinsics& intrinsics,
               const RecordingConfig& recording);
  ~NeckPipeline();
  NeckPipeline(NeckPipeline&&) noexcept;
  NeckPipeline& operator=(NeckPipeline&&) noexcept;

  // One frame into `out`, reusing its storage. With the fast method a frame allocates nothing once `out` has
  // been through one process() (the allocation-counting tests); the crop of a point-cloud recording may
  // outgrow the room reserved for a depth image's worth of points.
  void process(const RecordingFrame& frame, FrameResult& out);
  FrameResult process(const RecordingFrame& frame) {
    FrameResult r;
    process(frame, r);
    return r;
  }
  const PerceptionConfig& config() const;

 private:
  // The offline passes (recording_processor.hpp runs them). First: the frame's estimate alone (patient,
  // skeleton, crop, cylinder), kept; `out` holds the crop and the causal frame, no trajectory.
  void estimate(const RecordingFrame& frame, FrameResult& out);
  // The kept estimates smoothed over all of them (a frame without one — no patient, a degenerate skeleton
  // — stays without).
  void smoothEstimates();
  // Second pass: the frame of the `index`-th estimate() call with its smoothed estimate instead of the
  // filter's.
  void processSmoothed(const RecordingFrame& frame, std::size_t index, FrameResult& out);
  friend void processRecording(const Recording& recording, NeckPipeline& pipeline, FrameSmoothing smoothing,
                               const std::function<void(const RecordingFrame&, FrameResult&)>& each,
                               const std::function<void(int done, int total)>& progress);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::perception
