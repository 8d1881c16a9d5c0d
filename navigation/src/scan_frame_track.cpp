#include "sonopath/navigation/scan_frame_track.hpp"

#include <cmath>

#include "sonopath/core/so3.hpp"

namespace sonopath::navigation {

bool ScanFrameTrack::accept(double time_s, const FramePose& frame) noexcept {
  if (have_ && !(time_s > time_s_)) return false;
  const FramePose f{frame.origin_m, frame.orientation.normalized()};
  const double dt = time_s - time_s_;
  if (have_ && dt <= p_.stale_after_s) {
    const Eigen::Vector3d v = (f.origin_m - last_.origin_m) / dt;
    const Eigen::Vector3d w = core::orientationError(f.orientation, last_.orientation) / dt;
    const double k = 1.0 - std::exp(-dt / p_.velocity_time_constant_s);
    v_ += k * (v - v_);
    w_ += k * (w - w_);
  } else {  // first frame, or after a gap: the motion before it says nothing
    v_.setZero();
    w_.setZero();
  }
  have_ = true;
  time_s_ = time_s;
  last_ = f;
  return true;
}

FramePose ScanFrameTrack::predict(double time_s) const noexcept {
  // Displacement time g(δ): δ up to the horizon H (constant velocity, covering a camera period plus latency),
  // then decelerating to a stop at 2H and holding 1.5H — C¹, so x_d stays smooth when updates are late, and
  // the prediction cannot run away from the newest measurement.
  const double d = time_s - time_s_, h = p_.horizon_s;
  const double g = d <= h ? d : (d < 2.0 * h ? d - (d - h) * (d - h) / (2.0 * h) : 1.5 * h);
  return {last_.origin_m + g * v_,
          (core::quaternionFromRotationVector(g * w_) * last_.orientation).normalized()};
}

}  // namespace sonopath::navigation
