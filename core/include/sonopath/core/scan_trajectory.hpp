#pragma once
// One perception result: the scan frame and the probe trajectory of one camera frame. The schema of
// trajectory.json (docs/formats.md) is this struct.

#include <cstdint>
#include <limits>
#include <vector>

#include "sonopath/core/invalid_reason.hpp"
#include "sonopath/core/pose.hpp"
#include "sonopath/core/scan_frame.hpp"

namespace sonopath::core {

struct ScanTrajectory {
  int index = 0;
  std::int64_t timestamp_usec = 0;
  bool valid = false;                           // the trajectory (poses) is usable
  InvalidReason reason = InvalidReason::kNone;  // why the frame is invalid; kNone when valid
  ReasonDetail reason_detail;
  bool frame_valid = false;  // the scan frame is trusted, even when the neck itself is not seen
  ScanFrame frame;
  // The frame's estimated standard deviations: of its origin (√trace of the covariance) and of the
  // trajectory's azimuth about the axis; NaN where no estimate was made. surface_fitted: the neck's
  // cylinder was fitted in this frame (else the frame is the skeleton's and the filter's alone).
  double origin_sigma_m = std::numeric_limits<double>::quiet_NaN();
  double azimuth_sigma_rad = std::numeric_limits<double>::quiet_NaN();
  bool surface_fitted = false;
  std::vector<Eigen::Vector3d> skin_points_m;  // on the skin, ordered from the neck base upward
  std::vector<Eigen::Vector3d> normals;        // unit, pointing into the neck
  std::vector<core::Pose> poses;               // desired probe poses, under the skin
  std::vector<Eigen::Vector3d> hands_m;  // hand, hand-tip and thumb joints of the other people (for a_h)

  std::string reasonText() const { return describe(reason, reason_detail); }
};

}  // namespace sonopath::core
