#pragma once
// The moving scan frame between perception updates (≤ 30 Hz) as a smooth function of time for the 1 kHz loop:
// constant-velocity extrapolation from an α-β tracker of the frames (pose and velocity, time constant
// `velocity_time_constant_s`), which attenuates perception's jitter and follows steady motion without lag.
// Past `horizon_s` the extrapolation slows smoothly (C¹) to a stop, so a late update cannot fling the
// reference away; after `stale_after_s` without a frame the track is unavailable. noexcept and
// allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sonopath/core/pose.hpp"

namespace sonopath::navigation {

class ScanFrameTrack {
 public:
  struct Params {
    double stale_after_s = 0.5;
    double horizon_s = 0.15;  // constant-velocity extrapolation up to here; stops at twice this
    double velocity_time_constant_s = 0.25;  // memory of the α-β tracker (pose and velocity)
  };

  explicit ScanFrameTrack(const Params& p) noexcept : p_(p) {}

  // A frame captured at time_s. Rejected (false) unless it is newer than the last one.
  bool accept(double time_s, const core::Pose& frame) noexcept;
  void reset() noexcept { have_ = false; }

  bool available(double now_s) const noexcept { return have_ && now_s - time_s_ <= p_.stale_after_s; }
  // The predicted frame at time_s. Requires a frame (have one: available() or since the last reset()).
  core::Pose predict(double time_s) const noexcept;
  Eigen::Vector3d linearVelocity() const noexcept { return v_; }
  Eigen::Vector3d angularVelocity() const noexcept { return w_; }

 private:
  Params p_;
  bool have_ = false;
  double time_s_ = 0.0;
  core::Pose last_;
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero(), w_ = Eigen::Vector3d::Zero();
};

}  // namespace sonopath::navigation
