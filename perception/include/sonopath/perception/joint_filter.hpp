#pragma once
// Temporal filter for skeleton joints: an alpha-beta filter per coordinate with the steady-state Kalman gains
// of a constant-velocity model (Kalata's tracking index). Unlike a moving average it does not lag a motion of
// constant speed, so a head turn is followed within a few frames while the ~1 cm joint jitter is reduced.

#include <array>
#include <cstdint>
#include <utility>

#include "sonopath/perception/body.hpp"

namespace sonopath::perception {

class JointFilter {
 public:
  // noise_m: joint jitter (per axis, 1σ); accel_mps2: the acceleration the motion may have; reset_s: a gap
  // between updates longer than this restarts the filter. The gains follow the actual frame interval.
  JointFilter(double noise_m, double accel_mps2, double reset_s);

  // Filters all joints of one body; returns the filtered body (same id).
  Body update(const Body& measured, std::int64_t timestamp_usec);
  void reset() {
    initialised_ = false;
    updates_ = 0;
  }

  // Steady-state (α, β) for a frame interval.
  std::pair<double, double> gains(double dt_s) const;
  // Updates since the last (re)start; 0 before the first.
  int updatesSinceReset() const { return updates_; }

 private:
  double noise_m_, accel_mps2_, reset_s_;
  int updates_ = 0;
  bool initialised_ = false;
  int body_id_ = -1;
  std::int64_t last_usec_ = 0;
  std::array<Eigen::Vector3d, kJointCount> pos_{}, vel_{};
};

}  // namespace sonopath::perception
