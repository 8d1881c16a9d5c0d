#include "sonopath/control/energy_tank.hpp"

#include <algorithm>
#include <cmath>

namespace sonopath::control {

EnergyTank::EnergyTank(const EnergyTankParams& params) noexcept : p_(params), energy_J_(params.initial_J) {}

// What applying scale s this cycle takes from the tank: the stiffness change on the stretched spring, and
// what the loop's storage gained over the last step beyond the port's work (observed; < 0, a loss, refills
// it). Linear in s; a softer spring returns its energy.
double EnergyTank::cost(double s, const TankDemand& d, double observed_J) const noexcept {
  return (s - scale_) * d.spring_J + observed_J;
}

// The largest s in [0, requested] within the budget (cost() rises with s: the spring's energy is ≥ 0); 0 if
// even that is over; `requested` if s changes nothing (the spring relaxed).
double EnergyTank::affordable(double requested, const TankDemand& d, double budget_J,
                              double observed_J) const noexcept {
  if (!(d.spring_J > 0.0)) return requested;
  return std::clamp(scale_ + (budget_J - cost(scale_, d, observed_J)) / d.spring_J, 0.0, requested);
}

double EnergyTank::admit(double requested, const TankDemand& d, double dt_s) noexcept {
  requested = std::clamp(requested, 0.0, 1.0);
  // H at this state with last cycle's stiffness, against H after last cycle and the port's work since.
  const double observed =
      have_storage_ ? d.kinetic_J + scale_ * d.spring_J - storage_J_ - d.port_work_J : 0.0;
  const double budget_J = energy_J_ - p_.min_J;
  double s = requested;
  limited_ = false;
  if (p_.enabled && cost(requested, d, observed) > budget_J) {
    s = affordable(requested, d, budget_J, observed);
    limited_ = s < requested;
  }
  const double c = cost(s, d, observed);
  injected_W_ = dt_s > 0.0 ? (s - scale_) * d.spring_J / dt_s : 0.0;
  lost_W_ = dt_s > 0.0 ? -observed / dt_s : 0.0;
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
  storage_J_ = d.kinetic_J + s * d.spring_J;
  have_storage_ = true;
  return s;
}

void EnergyTank::release() noexcept {
  scale_ = 0.0;
  have_storage_ = false;
}

}  // namespace sonopath::control
