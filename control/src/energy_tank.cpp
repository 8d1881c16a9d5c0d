#include "sonopath/control/energy_tank.hpp"

#include <algorithm>
#include <cmath>

namespace sonopath::control {

EnergyTank::EnergyTank(const EnergyTankParams& params) noexcept : p_(params), energy_J_(params.initial_J) {}

// What applying scale s this cycle adds to H: the stiffness change at the new null-space target, the target's
// move at the old stiffness, and the reference's power. Linear in s; a softer spring returns its energy.
double EnergyTank::cost(double s, const TankDemand& d, double dt_s) const noexcept {
  return (s - scale_) * (d.cartesian_spring_J + d.nullspace_spring_J) +
         scale_ * (d.nullspace_spring_J - d.nullspace_spring_before_J) + d.reference_power_W * dt_s;
}

// The largest s in [0, requested] within the budget (cost() rises with s: both springs' energies are ≥ 0);
// 0 if even that is over; `requested` if s changes nothing (both springs relaxed).
double EnergyTank::affordable(double requested, const TankDemand& d, double budget_J,
                              double dt_s) const noexcept {
  const double per_scale = d.cartesian_spring_J + d.nullspace_spring_J;
  if (!(per_scale > 0.0)) return requested;
  return std::clamp(scale_ + (budget_J - cost(scale_, d, dt_s)) / per_scale, 0.0, requested);
}

double EnergyTank::admit(double requested, const TankDemand& d, double dt_s) noexcept {
  requested = std::clamp(requested, 0.0, 1.0);
  const double budget_J = energy_J_ - p_.min_J;
  double s = requested;
  limited_ = false;
  if (p_.enabled && cost(requested, d, dt_s) > budget_J) {
    s = affordable(requested, d, budget_J, dt_s);
    limited_ = s < requested;
  }
  const double c = cost(s, d, dt_s);
  injected_W_ = dt_s > 0.0 ? c / dt_s : 0.0;
  if (limited_ && s > 0.0) {
    energy_J_ = p_.min_J;  // softened to spend exactly the budget (c differs from it by rounding only)
  } else {
    energy_J_ = std::min(energy_J_ - c, p_.max_J);
    if (energy_J_ < p_.min_J) {
      deficit_J_ += p_.min_J - energy_J_;
      energy_J_ = p_.min_J;
    }
  }
  scale_ = s;
  return s;
}

void EnergyTank::dissipate(double power_W, double dt_s) noexcept {
  const double kept = std::clamp(power_W * dt_s, 0.0, std::max(0.0, p_.max_J - energy_J_));
  energy_J_ += kept;
  dissipated_W_ = dt_s > 0.0 ? kept / dt_s : 0.0;
}

}  // namespace sonopath::control
