#pragma once
// An energy tank for the time-varying stiffness of the unified impedance model (the paper's conclusion, after
// Ferraguti et al., IEEE T-RO 2015), kept as a passivity observer (Ryu and Hannaford): seen from the
// environment's port (f_e, ẋ) the controlled robot stores
//   H = ½ x̃̇ᵀ M_d x̃̇ + ½ x̃ᵀ K_d(t) x̃
// — the null-space law does not reach the port (J N = 0), so its spring is no part of H and nothing it does
// is credited. Each cycle the tank takes what H gained over the last step beyond the port's measured work
// f_eᵀΔx (a moving reference, the plant's own deviations from the law) and gets back what it lost (the
// damping), and pays for a stiffer spring while it is stretched; so T + H − ∫ f_eᵀ ẋ is constant in discrete
// time, not only in the continuous model. When the tank cannot pay, the stiffness rises only as far as it
// can; docs/control.md gives the balance, the argument and every clamp. Fixed-size and allocation-free: the
// 1 kHz path.

namespace sonopath::control {

struct EnergyTankParams {
  bool enabled = true;     // off: the same ledger is kept (and its deficit reported) but never limits
  double initial_J = 1.0;  // the tank at the first cycle
  double max_J = 2.0;      // refills stop here: no unbounded storage to spend later
  double min_J = 0.05;     // never spent below this: the tank is never empty
  // The measured wrench's error (1σ per sample): a phantom force moves the arm as a real one would, and its
  // work would reach the tank as if the environment had paid it; the port's work is booked lower by this
  // much per metre and radian moved, so the noise's random walk (σ √Σ|Δx|²) stays below the allowance
  // (σ Σ|Δx|). The simulator's wrist sensor: 0.15 N, 0.01 N·m.
  double force_uncertainty_N = 0.15;
  double torque_uncertainty_Nm = 0.01;
};

// One cycle's state of H and the port, as the law sees it (K_d = s K_g).
struct TankDemand {
  double spring_J = 0.0;     // ½ x̃ᵀ K_g x̃: what the scale s buys
  double kinetic_J = 0.0;    // ½ x̃̇ᵀ M_d x̃̇
  double port_work_J = 0.0;  // f_eᵀ Δx over the step since the last cycle: the environment's work
};

class EnergyTank {
 public:
  explicit EnergyTank(const EnergyTankParams& params) noexcept;

  // The stiffness scale this cycle may apply: `requested` (clamped to [0, 1]) if the tank can pay what that
  // injects and what H gained beyond the port's work, otherwise the largest scale it can pay for (a lower
  // one if the gain must be paid from the spring). Books the energy, up to max_J. What even s = 0 cannot pay
  // (and, when disabled, whatever the tank cannot pay) is added to deficit_J().
  double admit(double requested, const TankDemand& demand, double dt_s) noexcept;
  // The arm stopped (the law is off): the next admit starts from K_d = 0 and a new H.
  void release() noexcept;
  // Whether the next admit observes H's change (false at start and after a release: its port_work_J is
  // then not read).
  bool observing() const noexcept { return have_storage_; }

  double energy_J() const noexcept { return energy_J_; }
  double deficit_J() const noexcept { return deficit_J_; }  // energy injected that the tank did not hold
  // The last admit's stiffness change, (s − s₀) ½ x̃ᵀ K_g x̃ / dt (< 0: returned), and what H lost over the
  // last step beyond the port's work (the damping; < 0: it gained), before the bounds.
  double injected_W() const noexcept { return injected_W_; }
  double lost_W() const noexcept { return lost_W_; }
  bool limited() const noexcept { return limited_; }  // the last admit applied less than requested

 private:
  double cost(double s, const TankDemand& d, double observed_J) const noexcept;
  double affordable(double requested, const TankDemand& d, double budget_J, double observed_J) const noexcept;

  EnergyTankParams p_;
  double energy_J_;
  double deficit_J_ = 0.0;
  double scale_ = 0.0;         // applied last cycle; the first cycle pays for the whole spring it stretches
  double storage_J_ = 0.0;     // H after the last admit
  bool have_storage_ = false;  // false at start and after a release: H as found is taken as given
  double injected_W_ = 0.0, lost_W_ = 0.0;
  bool limited_ = false;
};

}  // namespace sonopath::control
