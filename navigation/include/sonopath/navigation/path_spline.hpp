#pragma once
// The trajectory as a smooth curve: a natural cubic spline through its N probe poses, parameter u ∈ [0, N−1]
// (u = i at the i-th pose). Positions are splined directly, orientations as rotation vectors relative to the
// middle pose (the poses of one neck trajectory span a few tens of degrees, far from the log map's π limit).
// The paper steps through the points (eq_calc_desired); a C² curve instead keeps x_d, ẋ_d and ẍ_d continuous.
// Fixed capacity; set() and at() are noexcept and allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "sonopath/core/pose.hpp"
#include "sonopath/core/vector6d.hpp"
#include "sonopath/navigation/trajectory_update.hpp"

namespace sonopath::navigation {

// eq_calc_desired, interpolated: progress t_p ∈ [0, T] → u = t_p (N − 1) / T, the first pose at t_p = 0 and
// the last at T (the paper's i = [t_p N / T] with 1-based points, without the rounding).
inline double pathParameter(double progress_s, double duration_s, int points) noexcept {
  return progress_s / duration_s * (points - 1);
}

class PathSpline {
 public:
  static constexpr int kMaxPoints = TrajectoryUpdate::kMaxPoints;

  // false (and unchanged) when n is outside [1, kMaxPoints].
  [[nodiscard]] bool set(const Eigen::Vector3d* positions, const Eigen::Quaterniond* orientations,
                         int n) noexcept;
  int points() const noexcept { return n_; }
  // u is clamped to [0, N−1]. Requires points() ≥ 1.
  core::Pose at(double u) const noexcept;

 private:
  int n_ = 0;
  Eigen::Quaterniond reference_ = Eigen::Quaterniond::Identity();
  std::array<core::Vector6d, kMaxPoints> value_{};   // position, rotation vector about reference_
  std::array<core::Vector6d, kMaxPoints> second_{};  // d²/du² at the knots
  std::array<double, kMaxPoints> scratch_{};
};

}  // namespace sonopath::navigation
