#pragma once
// The unified multi-modal impedance controller of the paper, exactly its law:
//   u = M q̈_c + C q̇ + g − Jᵀ f_e + M J⁺ M_d⁻¹ f_e                                          (eq_controller)
//   q̈_c = J⁺[ẍ_d − M_d⁻¹(C_d ẋ̃ + K_d(t) x̃) − J̇ q̇] + N(−K_vn q̇ − K_dn(t) q̃),  N = I − J⁺J   (eq_unified)
//   K_d(t) = (1 − a_h)(1 − a_f) K_g,  K_dn(t) = (1 − a_h)(1 − a_f) K_gn                      (eq_update1/2)
// so that the closed loop is M_d x̃̈ + C_d x̃̇ + K_d(t) x̃ = f_e (unifiedModel). C_d = 2√(M_d K_d(t)) and
// K_vn = 2√K_dn(t) are recomputed every cycle — critical damping as K_d(t) varies — above a floor, so that
// the released arm of the human-guided mode (K_d → 0) comes to rest. The stiffness scale (1 − a_h)(1 − a_f)
// passes through an energy tank (energy_tank.hpp) that keeps the loop passive. Joint accelerations that
// would run a joint into its limit are bounded and the task redone by the other joints (boundJoints). With a
// safety layer; see docs/control.md. step() is noexcept, lock-free and allocation-free.

#include "sonopath/control/control_output.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/energy_tank.hpp"
#include "sonopath/control/impedance_reference.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

class ImpedanceController {
 public:
  // Throws ConfigError when joint_limit_guard_rad leaves a joint no range (twice the guard must not exceed
  // its limits' span: the joint bounds' lower acceleration bound would pass the upper).
  ImpedanceController(const ControllerParams& params, const JointLimits& limits);

  // One cycle: the robot's state, its model terms at that state, and the reference for this cycle. Returns
  // the cycle's status, the one place it is reported: kNone while the law runs, else the stop latched (the
  // output's torques then bring the arm to rest) until reset().
  [[nodiscard]] StopReason step(const RobotState& state, const RobotTerms& terms,
                                const ImpedanceReference& reference) noexcept;
  // A cycle that cannot compute the law (bad input, model failure): stop with `reason` (an earlier stop
  // stays the one reported). `terms` may be null.
  StopReason fail(const RobotState& state, const RobotTerms* terms, StopReason reason) noexcept;
  // Leave a latched stop (an operator's decision, never automatic).
  void reset() noexcept;

  const ControlOutput& output() const noexcept { return out_; }
  StopReason stopReason() const noexcept { return stop_; }
  bool stopped() const noexcept { return stop_ != StopReason::kNone; }
  const ControllerParams& params() const noexcept { return p_; }

 private:
  [[nodiscard]] bool checkSafety(const RobotState& state) noexcept;
  // The null-space acceleration that pushes joints out of the buffer before their limits.
  core::JointVector jointLimitAcceleration(const core::JointVector& q) const noexcept;
  // The hard joint bounds (position and speed): if `qdd` leaves them, the worst joint is fixed at its bound
  // and the task acceleration redone by the free joints (their null-space part kept), until none is
  // outside. Returns the flags it raised: kJointBounded, and kSingularityDamped if a re-solve was damped.
  std::uint8_t boundJoints(const RobotState& state, const Jacobian& j, const core::Vector6d& task_accel,
                           const core::JointVector& nullspace_accel, core::JointVector& qdd) const noexcept;
  void finish(const RobotState& state, const RobotTerms* terms, const core::JointVector& tau_full) noexcept;

  ControllerParams p_;
  JointLimits limits_;
  ControlOutput out_;
  StopReason stop_ = StopReason::kNone;
  EnergyTank tank_;
  Eigen::Vector3d last_position_m_ = Eigen::Vector3d::Zero();  // the TCP at the last cycle the law ran
  Eigen::Quaterniond last_orientation_ = Eigen::Quaterniond::Identity();
  core::JointVector last_tau_d_ = core::JointVector::Zero();    // the last command, libfranka's convention
  core::JointVector last_gravity_ = core::JointVector::Zero();  // of the last cycle with a usable model
  double last_time_s_ = 0.0;
  bool started_ = false;
};

}  // namespace sonopath::control
