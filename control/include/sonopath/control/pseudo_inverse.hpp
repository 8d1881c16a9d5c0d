#pragma once
// J⁺ of eq_unified: J ᵀ(JJᵀ + λ²I)⁻¹ — the Moore–Penrose inverse away from singularities (λ = 0, so JJ⁺ = I,
// JN = 0 and N² = N exactly), damped near them: below σ_min(J) = threshold, λ² rises smoothly from 0 to
// λ_max² (Nakamura–Hanafusa), so the torque does not jump when damping sets in. noexcept, fixed-size.

#include "sonopath/control/robot_model.hpp"

namespace sonopath::control {

struct PseudoInverse {
  Eigen::Matrix<double, core::kJoints, 6> matrix;
  double sigma_min = 0.0;  // smallest singular value of J
  bool damped = false;
};

PseudoInverse dampedPseudoInverse(const Jacobian& j, double threshold, double max_damping) noexcept;

}  // namespace sonopath::control
