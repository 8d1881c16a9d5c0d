#pragma once
// The scan reference frame (paper "3D Vision", eq. tranMatrix), estimated with its uncertainty from the
// skeleton and the neck's surface (docs/conventions.md, "Scan frame estimate"):
//   x along the neck's axis, toward HEAD: the fitted cylinder's axis, fused with NECK→HEAD;
//   origin: the skeleton's NECK, moved onto the cylinder's axis across it; in depth the skeleton's mean
//           and the cylinder's motion (the fit's depth offset is a state learned against NECK); along the
//           axis only the skeleton knows where it is;
//   f: the head's facing direction ⊥ x, from NOSE/EYEs against the EARs and from the ear line, and from the
//      head's rotation that the tracker registers on its surface (head_tracker.hpp): the facing in the
//      tracker's reference frame is a state of its own, learned against the skeleton;
//   t: the torso's forward direction ⊥ x, from the clavicle line; α_head = signed angle t → f about x;
//   y = R_x(±α_artery)·f toward the artery side, z = x × y.
// Each of origin, axis, face and torso direction is Kalman-filtered with its rate (motion_filter.hpp), each
// measurement weighted by its own standard deviation (the joints' noise over the joints' lever arm; the
// cylinder's from its fit), so that a frame whose surface is hidden falls back to the skeleton smoothly and
// its uncertainty grows. A frame is trusted when the standard deviations of its origin and of the
// trajectory's azimuth about the axis are below the config's limits, however many frames that took. Offline
// the recorded steps are smoothed over the whole recording (smoothed()).

#include <memory>
#include <optional>
#include <vector>

#include "head_tracker.hpp"
#include "neck_cylinder.hpp"
#include "rigid_segment.hpp"
#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/body.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording_config.hpp"

namespace sonopath::perception {

// One frame's skeleton, as measurements with their standard deviations (a joint's noise per axis over the
// distance between the joints that give a direction).
struct SkeletonFrame {
  Eigen::Vector3d neck_m;
  Eigen::Vector3d axis;                  // unit NECK→HEAD
  Eigen::Vector3d face;                  // unit, ⊥ axis
  std::optional<Eigen::Vector3d> torso;  // unit, ⊥ axis; none when the clavicles lie along the axis
  double neck_sigma_m = 0, axis_sigma_rad = 0, face_sigma_rad = 0, torso_sigma_rad = 0;
};
// nullopt when the joints are degenerate (HEAD on NECK, facing along the spine). NECK's and HEAD's σ are
// joint_noise_m times their factors: below 1 once a rigid segment has fitted them
// (RigidSegment::noiseFactor).
std::optional<SkeletonFrame> skeletonFrame(const Body& body, double joint_noise_m, double neck_factor = 1.0,
                                           double head_factor = 1.0);

// The frame from its parts: x and f need not be exactly perpendicular (f is projected).
core::ScanFrame scanFrameFrom(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& axis,
                              const Eigen::Vector3d& face, const std::optional<Eigen::Vector3d>& torso,
                              ArterySide side, double artery_angle_rad);

// One skeleton's frame alone, unfiltered (tests, benchmarks).
std::optional<core::ScanFrame> scanFrameFromJoints(const Body& body, ArterySide side,
                                                   double artery_angle_rad);

struct FrameEstimate {
  core::ScanFrame frame;
  double origin_sigma_m = 0;     // √trace of the origin's covariance
  double azimuth_sigma_rad = 0;  // of the trajectory about the axis: facing, and the origin across the plane
  bool surface = false;          // the neck's cylinder was fitted in this frame
};

class ScanFrameEstimator {
 public:
  ScanFrameEstimator(const PerceptionConfig& config, ArterySide side);
  ~ScanFrameEstimator();
  ScanFrameEstimator(ScanFrameEstimator&&) noexcept;

  // This frame's skeleton (rigid segments fitted first) and the head's rotation, when the tracker measured
  // one, fused with the prediction: the frame to crop by. nullopt when the joints are degenerate.
  std::optional<FrameEstimate> predict(const Body& patient, std::int64_t timestamp_usec,
                                       const std::optional<HeadRotation>& head = std::nullopt);
  // The neck's cylinder, when one was fitted, into the frame predict() gave; the frame's estimate.
  FrameEstimate correct(const std::optional<NeckCylinder>& cylinder);
  void reset();

  // Offline: every predict()/correct() pair is kept, and smoothed() returns them smoothed over the whole
  // recording, oldest first (a reset starts a new run, smoothed on its own).
  void keepHistory(bool keep) { keep_history_ = keep; }
  std::vector<FrameEstimate> smoothed() const;

 private:
  struct State;  // the filters (motion_filter.hpp is private to the module)

  PerceptionConfig config_;
  ArterySide side_;
  std::optional<RigidSegment> torso_segment_, head_segment_;  // none when the config turns them off
  std::unique_ptr<State> state_;
  bool keep_history_ = false;
};

}  // namespace sonopath::perception
