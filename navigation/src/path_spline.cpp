#include "sonopath/navigation/path_spline.hpp"

#include <algorithm>
#include <cmath>

#include "sonopath/core/so3.hpp"

namespace sonopath::navigation {

bool PathSpline::set(const Eigen::Vector3d* positions, const Eigen::Quaterniond* orientations,
                     int n) noexcept {
  if (n < 1 || n > kMaxPoints) return false;
  n_ = n;
  reference_ = orientations[n / 2].normalized();
  for (int i = 0; i < n; ++i) {
    value_[i].head<3>() = positions[i];
    value_[i].tail<3>() = core::rotationVector(reference_.conjugate() * orientations[i].normalized());
  }
  second_[0].setZero();
  second_[n - 1].setZero();
  // Natural spline, unit knot spacing: M[i−1] + 4 M[i] + M[i+1] = 6 (y[i+1] − 2 y[i] + y[i−1]) for the
  // interior knots; Thomas algorithm, the modified super-diagonal kept in scratch_.
  for (int i = 1; i < n - 1; ++i) {
    const core::Vector6d rhs = 6.0 * (value_[i + 1] - 2.0 * value_[i] + value_[i - 1]);
    const double pivot = 4.0 - (i > 1 ? scratch_[i - 1] : 0.0);
    scratch_[i] = 1.0 / pivot;
    second_[i] = (rhs - (i > 1 ? second_[i - 1] : core::Vector6d::Zero())) / pivot;
  }
  for (int i = n - 3; i >= 1; --i) second_[i] -= scratch_[i] * second_[i + 1];
  return true;
}

core::Pose PathSpline::at(double u) const noexcept {
  core::Vector6d y;
  if (n_ == 1) {
    y = value_[0];
  } else {
    u = std::clamp(u, 0.0, static_cast<double>(n_ - 1));
    const int i = std::min(static_cast<int>(u), n_ - 2);
    const double t = u - i, s = 1.0 - t;
    y = s * value_[i] + t * value_[i + 1] +
        ((s * s * s - s) * second_[i] + (t * t * t - t) * second_[i + 1]) * (1.0 / 6.0);
  }
  return {y.head<3>(), (reference_ * core::quaternionFromRotationVector(y.tail<3>())).normalized()};
}

}  // namespace sonopath::navigation
