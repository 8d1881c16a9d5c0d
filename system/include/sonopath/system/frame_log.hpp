#pragma once
// One camera frame as both runs log it to frames.csv: what perception made of it, and (in the simulator)
// how far that was from the truth.

#include <optional>

#include "sonopath/core/invalid_reason.hpp"
#include "sonopath/core/scan_trajectory.hpp"

namespace sonopath::system {

struct FrameLog {
  double capture_s = 0;
  bool valid = false;
  core::InvalidReason reason = core::InvalidReason::kNone;
  double perception_ms = 0;
  std::optional<double> surface_err_m;  // while scanning: probe contact point to the true scan line
  std::optional<double> origin_sigma_m, azimuth_sigma_rad;  // the frame estimate's, when one was made
  bool from_surface = false;                                // the neck's cylinder was fitted
  // The estimate against the scene at capture: the origin's distance from the true NECK, and (valid
  // trajectories) the azimuth error (trajectory_evaluation.hpp).
  std::optional<double> origin_err_m, azimuth_err_rad;
};

// What perception made of the frame captured at `capture_s` (the controller's clock); the truth is the
// simulator's to add.
FrameLog frameLog(const core::ScanTrajectory& trajectory, double capture_s, double perception_ms);

}  // namespace sonopath::system
