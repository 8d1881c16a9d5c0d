#pragma once
// The energy balance of the impedance law checked from outside the tank's ledger. Each cycle the caller
// gives the storage's ingredients — x̃ and x̃̇, the law's M_d, the K_d(t) it applied, the tank's level — and
// the work the environment has really done on the robot since the start (the simulator's wrench over the
// TCP's true motion, not the wrist sensor's over the model's). Passive means
//   S(t) ≤ S(t₀) + W(t₀, t),   S = ½ x̃̇ᵀ M_d x̃̇ + ½ x̃ᵀ K_d(t) x̃ + T,
// over the run: the margin S(t₀) + W − S never falls below zero. A ledger that books energy it did not
// observe, or a port measure that books more work than the world did, shows here. A stop hands the arm to
// a passive law (gravity compensation and joint damping): the balance restarts when the impedance law
// resumes. docs/control.md.

#include <optional>

#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

struct PassivitySample {
  core::Vector6d error = core::Vector6d::Zero();       // x̃: position, rotation vector
  core::Vector6d error_rate = core::Vector6d::Zero();  // x̃̇: twist − ẋ_d
  core::Vector6d inertia = core::Vector6d::Zero();     // M_d, diagonal
  core::Vector6d stiffness = core::Vector6d::Zero();   // K_d(t) applied, diagonal
  double tank_J = 0.0;
  double environment_work_J = 0.0;  // since the run's start
};

// S = ½ x̃̇ᵀ M_d x̃̇ + ½ x̃ᵀ K_d x̃ + T.
double passivityStorageJ(const PassivitySample& sample) noexcept;

class PassivityMonitor {
 public:
  // Cycles whose margin is below −tolerance_J are counted as negative.
  explicit PassivityMonitor(double tolerance_J = 1e-6) noexcept : tolerance_J_(tolerance_J) {}

  // A cycle the impedance law ran.
  void observe(double time_s, const PassivitySample& sample) noexcept;
  // A cycle it did not (stopped): the next observe starts a new balance.
  void pause() noexcept { running_ = false; }

  double marginJ() const noexcept { return margin_J_; }  // min over the run of S(t₀) + W − S; ≤ 0
  // The most S rose above S(t₁) + W(t₁, t) over any interval [t₁, t]: energy the robot returned later
  // beyond what it took in between; ≥ 0.
  double maxRiseJ() const noexcept { return max_rise_J_; }
  long negativeCycles() const noexcept { return negative_cycles_; }
  std::optional<double> firstNegativeS() const noexcept { return first_negative_s_; }
  double toleranceJ() const noexcept { return tolerance_J_; }

 private:
  double tolerance_J_;
  bool running_ = false;
  double start_J_ = 0.0;   // S(t₀) − W(t₀) of the balance running
  double lowest_J_ = 0.0;  // min of S − W so far in it (for the rise)
  double margin_J_ = 0.0, max_rise_J_ = 0.0;
  long negative_cycles_ = 0;
  std::optional<double> first_negative_s_;
};

}  // namespace sonopath::control
