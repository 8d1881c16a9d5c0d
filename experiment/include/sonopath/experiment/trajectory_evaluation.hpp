#pragma once
// `sonopath evaluate`: a perception run (trajectory.json) against the synthetic recording's ground truth.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/sim/ground_truth.hpp"

namespace sonopath::experiment {

struct Spread {
  double median = 0, p95 = 0, max = 0;
};

struct EvaluationReport {
  int frames = 0;
  int truth_visible_frames = 0;  // patient present and trajectory in view
  int valid_frames = 0;
  int valid_visible_frames = 0;  // valid where the truth is visible
  // Valid although wrong: the patient absent or the trajectory hidden (hidden_valid_frames of them), or the
  // frame off the truth (origin > kFalseOriginM or azimuth > kFalseAzimuthRad). Must be 0.
  int false_valid_frames = 0;
  int hidden_valid_frames = 0;
  static constexpr double kFalseOriginM = 0.010;
  static constexpr double kFalseAzimuthRad = 5.0 * M_PI / 180.0;
  double skin_rms_mm = 0;  // skin points to the true surface
  double skin_max_mm = 0;
  Spread normal_error_deg;  // estimated normal vs the true surface normal at the closest point
  Spread origin_error_mm;   // scan-frame origin vs the true NECK joint
  Spread x_axis_error_deg;
  Spread y_axis_error_deg;
  // Per valid frame: the median angle about the true axis from the true artery direction to the skin points.
  Spread azimuth_error_deg;
  Spread pose_error_mm;  // desired probe positions vs the true ones, point by point
  // Head angle α_head: RMS error, and the delay (estimate behind truth) that best explains the estimate,
  // searched over ±300 ms; only when the true head angle spans at least 10°.
  double head_angle_rms_deg = 0;
  std::optional<double> head_angle_lag_ms;

  std::string toJson() const;
  std::string toText() const;
};

// The azimuth error: |median| over the trajectory's skin points of their angle about the true axis from the
// true y (the artery direction); 0 without skin points.
double azimuthErrorRad(const core::ScanTrajectory& estimated, const core::ScanFrame& truth);

// Frames are matched by index. Throws InputError when the two do not belong together.
EvaluationReport evaluateTrajectories(const std::vector<core::ScanTrajectory>& estimated,
                                      const sim::GroundTruth& truth);

}  // namespace sonopath::experiment
