#pragma once
// An energy tank for the time-varying stiffness of the unified impedance model (the paper's conclusion, after
// Ferraguti et al., IEEE T-RO 2015). The controlled robot stores
//   H = ½ x̃̇ᵀ M_d x̃̇ + ½ x̃ᵀ K_d(t) x̃ + ½ K_dn(t) q̃ᵀ M(q) q̃,   q̃ = q − q_dn,
// and everything the controller does to H that no port pays for — a stiffer spring while it is stretched
// (½ x̃ᵀ K̇_d x̃), a moving reference (−f_eᵀ ẋ_d), a new null-space target — is paid from the tank, which the
// Cartesian damping x̃̇ᵀ C_d x̃̇ refills. When the tank cannot pay, the stiffness rises only as far as it can;
// docs/control.md gives the balance and every clamp. Fixed-size and allocation-free: the 1 kHz path.

namespace sonopath::control {

struct EnergyTankParams {
  bool enabled = true;     // off: the same ledger is kept (and its deficit reported) but never limits
  double initial_J = 1.0;  // the tank at the first cycle
  double max_J = 2.0;      // refills stop here: no unbounded storage to spend later
  double min_J = 0.05;     // never spent below this: the tank is never empty
};

// What one cycle would do to H, given as the parts that scale with the stiffness scale s ∈ [0, 1]
// (K_d = s K_g, K_dn = s K_gn).
struct TankDemand {
  double cartesian_spring_J = 0.0;         // ½ x̃ᵀ K_g x̃
  double nullspace_spring_J = 0.0;         // ½ K_gn q̃ᵀ M q̃ with this cycle's q_dn
  double nullspace_spring_before_J = 0.0;  // the same with the previous cycle's q_dn
  double reference_power_W = 0.0;          // −f_eᵀ ẋ_d: the moving reference's power into H
};

class EnergyTank {
 public:
  explicit EnergyTank(const EnergyTankParams& params) noexcept;

  // The stiffness scale this cycle may apply: `requested` (clamped to [0, 1]) if the tank can pay what that
  // injects, otherwise the largest scale it can pay for (a lower one if the reference's power must be paid
  // from the spring). Books the energy. What even s = 0 cannot pay (and, when disabled, whatever the tank
  // cannot pay) is added to deficit_J().
  double admit(double requested, const TankDemand& demand, double dt_s) noexcept;
  // The damping's power this cycle refills the tank, up to max_J.
  void dissipate(double power_W, double dt_s) noexcept;
  // The arm stopped (the law is off): the next admit starts from K_d = 0.
  void release() noexcept { scale_ = 0.0; }

  double energy_J() const noexcept { return energy_J_; }
  double deficit_J() const noexcept { return deficit_J_; }    // energy injected that the tank did not hold
  double injected_W() const noexcept { return injected_W_; }  // the last admit's, net (< 0: returned)
  double dissipated_W() const noexcept { return dissipated_W_; }  // the last dissipate's, what it kept
  bool limited() const noexcept { return limited_; }  // the last admit applied less than requested

 private:
  double cost(double s, const TankDemand& d, double dt_s) const noexcept;
  double affordable(double requested, const TankDemand& d, double budget_J, double dt_s) const noexcept;

  EnergyTankParams p_;
  double energy_J_;
  double deficit_J_ = 0.0;
  double scale_ = 0.0;  // applied last cycle; the first cycle pays for the whole spring it stretches
  double injected_W_ = 0.0, dissipated_W_ = 0.0;
  bool limited_ = false;
};

}  // namespace sonopath::control
