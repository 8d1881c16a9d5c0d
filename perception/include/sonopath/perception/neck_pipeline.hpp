#pragma once
// The reference perception pipeline, one frame at a time (paper "3D Vision"): patient → the head's rotation
// registered on its surface (head_tracker.hpp) → the skeleton's scan frame, predicted → cylinder crop → the
// neck's cylinder fitted (neck_cylinder.hpp) into the frame's estimate → PCL MLS → CGAL surface ∩ XY plane →
// trajectory (or the fast path's scan-line fit) → the frame's origin anchored to that skin. A frame that
// cannot give a trustworthy trajectory is marked invalid with a reason, never given a wrong one. Live, each
// frame is estimated from the frames before it (process()); offline the frame estimates of the whole
// recording are smoothed first (estimate(), smoothedEstimates(), then process() with the smoothed estimate:
// recording_processor.hpp runs the two passes).

#include <memory>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/cylinder_crop.hpp"
#include "sonopath/perception/head_tracker.hpp"
#include "sonopath/perception/mls_smoother.hpp"
#include "sonopath/perception/neck_cylinder.hpp"
#include "sonopath/perception/patient_selector.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception/scan_frame_anchor.hpp"
#include "sonopath/perception/scan_frame_estimator.hpp"
#include "sonopath/perception/scan_line_fit.hpp"
#include "sonopath/perception/surface_slicer.hpp"
#include "sonopath/perception/trajectory_builder.hpp"

namespace sonopath::perception {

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
  SurfaceSlice slice;
  double fit_rms_m = 0;
  StageTimes times;
};

class NeckPipeline {
 public:
  NeckPipeline(const PerceptionConfig& config, const CameraIntrinsics& intrinsics,
               const RecordingConfig& recording);
  // One frame into `out`, reusing its storage. With the fast method a frame allocates nothing once `out` has
  // been through one process() (the allocation-counting tests); the crop of a point-cloud recording may
  // outgrow the room reserved for a depth image's worth of points.
  void process(const RecordingFrame& frame, FrameResult& out);
  FrameResult process(const RecordingFrame& frame) {
    FrameResult r;
    process(frame, r);
    return r;
  }
  // Offline, first pass: the frame's estimate alone (patient, skeleton, crop, cylinder), kept for
  // smoothedEstimates(); `out` holds the crop and the causal frame, no trajectory.
  void estimate(const RecordingFrame& frame, FrameResult& out);
  // One per estimate() call, smoothed over all of them; nullopt where that frame had no estimate (no
  // patient, degenerate skeleton).
  std::vector<std::optional<FrameEstimate>> smoothedEstimates() const;
  // Second pass: the frame with its smoothed estimate (nullopt: none) instead of the filter's.
  void process(const RecordingFrame& frame, const std::optional<FrameEstimate>& estimate, FrameResult& out);
  const PerceptionConfig& config() const { return config_; }

 private:
  enum class Pass { kLive, kEstimate, kGiven };
  void run(const RecordingFrame& frame, Pass pass, const std::optional<FrameEstimate>& given,
           FrameResult& out);
  void prepare(FrameResult& out) const;  // room for the largest frame, so that process() allocates nothing
  void crop(const RecordingFrame& frame, const core::ScanFrame& scan_frame, FrameResult& out) const;

  PerceptionConfig config_;
  CameraIntrinsics intrinsics_;
  RayTable rays_;
  RecordingConfig recording_;
  ScanFrameEstimator estimator_;
  ScanFrameAnchor anchor_;
  MlsSmoother mls_;
  ScanLineFit fast_;
  CylinderFit cylinder_;
  HeadTracker head_;
  CylinderCrop head_crop_;
  Cloud head_points_;
  std::vector<bool> estimated_;  // offline: per estimate() call, whether it gave an estimate
  BuiltTrajectory built_;        // this frame's trajectory, either method
  std::size_t max_points_;       // a depth image's worth
};

}  // namespace sonopath::perception
