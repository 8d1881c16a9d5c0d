#include "sonopath/navigation/scan_frame_track.hpp"

#include <cmath>

#include "sonopath/core/so3.hpp"

namespace sonopath::navigation {

// An α-β tracker (fading memory, critically damped: α = 1 − θ², β = (1 − θ)², θ = e^(−Δt/τ)): the newest
// frame corrects the constant-velocity prediction instead of replacing it, so perception's frame-to-frame
// jitter is attenuated while a steady motion is followed without lag.
bool ScanFrameTrack::accept(double time_s, const core::Pose& frame) noexcept {
  if (have_ && !(time_s > time_s_)) return false;
  const core::Pose f{frame.position_m, frame.orientation.normalized()};
  const double dt = time_s - time_s_;
  if (have_ && dt <= p_.stale_after_s) {
    const Eigen::Vector3d p = last_.position_m + dt * v_;
    const Eigen::Quaterniond r =
        (core::quaternionFromRotationVector(dt * w_) * last_.orientation).normalized();
    const Eigen::Vector3d e_p = f.position_m - p;
    const Eigen::Vector3d e_r = core::orientationError(f.orientation, r);
    const double theta = std::exp(-dt / p_.velocity_time_constant_s);
    const double alpha = 1.0 - theta * theta, beta = (1.0 - theta) * (1.0 - theta);
    last_.position_m = p + alpha * e_p;
    last_.orientation = (core::quaternionFromRotationVector(alpha * e_r) * r).normalized();
    v_ += (beta / dt) * e_p;
    w_ += (beta / dt) * e_r;
  } else {  // first frame, or after a gap: the motion before it says nothing
    last_ = f;
    v_.setZero();
    w_.setZero();
  }
  have_ = true;
  time_s_ = time_s;
  return true;
}

core::Pose ScanFrameTrack::predict(double time_s) const noexcept {
  // Displacement time g(δ): δ up to the horizon H (constant velocity, covering a camera period plus latency),
  // then decelerating to a stop at 2H and holding 1.5H — C¹, so x_d stays smooth when updates are late, and
  // the prediction cannot run away from the newest measurement.
  const double d = time_s - time_s_, h = p_.horizon_s;
  const double g = d <= h ? d : (d < 2.0 * h ? d - (d - h) * (d - h) / (2.0 * h) : 1.5 * h);
  return {last_.position_m + g * v_,
          (core::quaternionFromRotationVector(g * w_) * last_.orientation).normalized()};
}

}  // namespace sonopath::navigation
