#pragma once
// The weighting factors of the paper's section "Weighting Factors", all built on the basic function b(s).
// Allocation-free and noexcept: they run inside the 1 kHz control cycle.

#include <Eigen/Core>
#include <cmath>

namespace sonopath::navigation {

// b(s) = 1/(1 + s⁶) for s ≥ 0, 1 for s < 0: a smooth step from 1 to 0 (b(1) = ½).
inline double basis(double s) noexcept {
  if (s < 0.0) return 1.0;
  const double s2 = s * s;
  return 1.0 / (1.0 + s2 * s2 * s2);
}

// Parameters: the paper's table task2_params, read with NavigationParams (section "task").
struct WeightingParams {
  double r_h_m = 0.2;
  double r_p_m = 0.15;
  double x_top_m = 0.10;
  double x_bottom_m = -0.02;
  double f0_N = 12.5;
};

// a_h = b(‖d_h‖ / r_h): 1 when a hand holds the probe.
inline double handFactor(double hand_distance_m, const WeightingParams& p) noexcept {
  return basis(hand_distance_m / p.r_h_m);
}

// a_p = b(√(d_py² + d_pz²) / r_p) · b(|d_px − (x_top + x_bottom)/2| / ((x_top − x_bottom)/2)), with d_p the
// probe position in the scan frame: 1 when the probe is at the neck.
inline double positionFactor(const Eigen::Vector3d& probe_in_scan_m, const WeightingParams& p) noexcept {
  const double radial = std::hypot(probe_in_scan_m.y(), probe_in_scan_m.z()) / p.r_p_m;
  const double centre = 0.5 * (p.x_top_m + p.x_bottom_m), half = 0.5 * (p.x_top_m - p.x_bottom_m);
  return basis(radial) * basis(std::abs(probe_in_scan_m.x() - centre) / half);
}

// a_f = 1 − b(ᴱf_z / f_0), ᴱf_z > 0 when the probe presses on the skin: 1 in firm contact.
inline double forceFactor(double fz_probe_N, const WeightingParams& p) noexcept {
  return 1.0 - basis(fz_probe_N / p.f0_N);
}

}  // namespace sonopath::navigation
