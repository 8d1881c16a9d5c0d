#pragma once
// The scan reference frame from skeleton joint positions (paper "3D Vision", eq. tranMatrix):
//   x = unit(HEAD − NECK), the cervical spine;
//   f = the head's facing direction ⊥ x, from NOSE/EYEs against the EARs and from the ear line;
//   t = the torso's forward direction ⊥ x, from the clavicle line; α_head = signed angle t → f about x;
//   y = R_x(±α_artery)·f, i.e. R_x(α_head ± α_artery)·t: rotated from the face toward the patient's
//       right (artery_side right) or left side, so y turns with the head;
//   z = x × y; origin at NECK.
// Joint orientations are not used: the offline processor's are optional and the SDK's are noisier.

#include <optional>

#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/body.hpp"
#include "sonopath/perception/joint_filter.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/perception/recording_config.hpp"
#include "sonopath/perception/rigid_segment.hpp"

namespace sonopath::perception {

// nullopt when the joints are degenerate (HEAD on NECK, facing along the spine).
std::optional<core::ScanFrame> scanFrameFromJoints(const Body& body, ArterySide side,
                                                   double artery_angle_rad);

// Fits the upper torso and the head as rigid segments (rigid_segment.hpp), filters the joints over time (axis
// and face joints with their own dynamics, see PerceptionConfig), then builds the frame.
class ScanFrameEstimator {
 public:
  ScanFrameEstimator(const PerceptionConfig& config, ArterySide side);
  std::optional<core::ScanFrame> update(const Body& patient, std::int64_t timestamp_usec);
  void reset() {
    for (auto* s : {&torso_, &head_})
      if (*s) (*s)->reset();
    axis_filter_.reset();
    face_filter_.reset();
  }
  // False until settle_frames updates since a (re)start: the filtered frame is still converging.
  bool settled() const { return axis_filter_.updatesSinceReset() >= settle_frames_; }

 private:
  std::optional<RigidSegment> torso_, head_;  // none when the config turns the segments off
  JointFilter axis_filter_;
  JointFilter face_filter_;
  ArterySide side_;
  double artery_angle_rad_;
  int settle_frames_;
};

}  // namespace sonopath::perception
