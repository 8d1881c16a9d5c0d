#pragma once
// A decaying 6-D offset (translation, rotation vector) that makes every switch of the reference seamless:
// when the raw reference changes (mode switch, new perception update, end of the task), the offset starts at
// (old output − new raw reference) with its first and second time derivatives, and a quintic brings all three
// to zero after `duration_s`. The output raw ⊕ offset is therefore C² across the switch: x_d, ẋ_d and ẍ_d
// keep their values. noexcept and allocation-free.

#include <Eigen/Core>
#include <algorithm>
#include <array>

#include "sonopath/core/vector6d.hpp"

namespace sonopath::navigation {

class OffsetBlend {
 public:
  // Offset value e, rate de and second derivative dde at start_s, gone at start_s + duration_s (> 0).
  void start(double start_s, const core::Vector6d& e, const core::Vector6d& de, const core::Vector6d& dde,
             double duration_s) noexcept;
  core::Vector6d at(double time_s) const noexcept;
  // Time until the offset is gone (0 once it is).
  double remaining(double time_s) const noexcept { return std::max(0.0, start_s_ + duration_s_ - time_s); }

 private:
  static std::array<core::Vector6d, 6> zero() noexcept {
    std::array<core::Vector6d, 6> c;
    c.fill(core::Vector6d::Zero());
    return c;
  }

  double start_s_ = 0.0, duration_s_ = 0.0;
  // Polynomial coefficients in (t − start). Eigen leaves its types unset, and at() evaluates the polynomial
  // before the start too: a blend never started must be zero there.
  std::array<core::Vector6d, 6> c_ = zero();
};

}  // namespace sonopath::navigation
