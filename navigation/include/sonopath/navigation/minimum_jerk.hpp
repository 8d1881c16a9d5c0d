#pragma once
// The phase of the paper's minimum-jerk recovery (section "Recovery Planning"):
//   φ(t) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t_i)/T_rec ∈ [0, 1],
// used by eqs. position_profile (x_d = x_i + φ(x_f − x_i)) and velocity_profile (ẋ_d = φ̇(x_f − x_i)).
// φ̇ and φ̈ vanish at both ends, so the recovery starts and ends at rest. noexcept, allocation-free.

namespace sonopath::navigation {

struct MinimumJerkPhase {
  double phi = 0;    // φ
  double dphi = 0;   // dφ/dt, 1/s
  double ddphi = 0;  // d²φ/dt², 1/s²
};

// The quintic itself, for any elapsed time. duration_s must be positive.
inline MinimumJerkPhase minimumJerkPolynomial(double elapsed_s, double duration_s) noexcept {
  const double tau = elapsed_s / duration_s, tau2 = tau * tau, tau3 = tau2 * tau;
  return {tau3 * (10.0 - 15.0 * tau + 6.0 * tau2), 30.0 * tau2 * (1.0 - 2.0 * tau + tau2) / duration_s,
          60.0 * tau * (1.0 - 3.0 * tau + 2.0 * tau2) / (duration_s * duration_s)};
}

// Clamped: before the start φ = 0, after T_rec φ = 1, both at rest. duration_s must be positive.
inline MinimumJerkPhase minimumJerkPhase(double elapsed_s, double duration_s) noexcept {
  if (elapsed_s <= 0.0) return {0.0, 0.0, 0.0};
  if (elapsed_s >= duration_s) return {1.0, 0.0, 0.0};
  return minimumJerkPolynomial(elapsed_s, duration_s);
}

}  // namespace sonopath::navigation
