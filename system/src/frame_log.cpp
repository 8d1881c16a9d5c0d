#include "sonopath/system/frame_log.hpp"

#include <cmath>

namespace sonopath::system {

FrameLog frameLog(const core::ScanTrajectory& trajectory, double capture_s, double perception_ms) {
  FrameLog fl;
  fl.capture_s = capture_s;
  fl.valid = trajectory.valid;
  fl.reason = trajectory.reason;
  fl.perception_ms = perception_ms;
  if (!std::isnan(trajectory.origin_sigma_m)) fl.origin_sigma_m = trajectory.origin_sigma_m;
  if (!std::isnan(trajectory.azimuth_sigma_rad)) fl.azimuth_sigma_rad = trajectory.azimuth_sigma_rad;
  fl.from_surface = trajectory.surface_fitted;
  return fl;
}

}  // namespace sonopath::system
