#pragma once
// The wrist F/T sensor's bias, estimated from the arm's own dynamics. A strain-gauge sensor drifts (heat,
// creep) by newtons over minutes, and the law cannot tell a bias from a real force: it reads as contact, a_f
// softens, and the static error K_d⁻¹(I − M_dΛ⁻¹)b pulls the probe off its path. The arm's model gives a
// second, unbiased but noisier measure of the same wrench: the joint torque no commanded torque explains,
//   τ_ext = M(q)(q̇_k − q̇_{k−1})/Δt + C(q, q̇)q̇ + g(q) − τ_applied   (eq_dyn over the last cycle)
//   f̂ = J⁺ᵀ τ_ext,
// the discrete form of the generalized-momentum observer (De Luca & Mattone 2005), which is what libfranka's
// O_F_ext_hat_K is on a Panda. The two are blended as a complementary filter: the sensor for everything fast,
// the model for the slow part. The bias b̂ follows f_sensor − f̂ through a critically damped type-2 loop of
// time constant T (s² + 2s/T + 1/T²), which follows a ramp without lag and averages the model's noise
// (the q̇ noise differentiated) away; the sensor's wrench less b̂ is what the cycle uses.
//
// Limits (docs/control.md): the estimate is as good as the model at low frequency — on a real arm its
// friction and payload errors (a few newtons in O_F_ext_hat_K) set the floor; a force on the arm's links
// (not through the sensor) reads as a bias after ≈ T; a real contact looks the same to both, so it is never
// mistaken for one. A bias beyond max_force_N / max_torque_Nm is not a drift but a broken sensor or a wrong
// model: the estimate stops there and saturated() says so. noexcept, fixed-size, allocation-free.

#include "sonopath/control/pseudo_inverse.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/vector6d.hpp"

namespace sonopath::control {

struct WrenchBiasParams {
  bool enabled = true;
  double time_constant_s = 1.0;  // T of the bias loop
  double max_force_N = 8.0;      // |b̂| is held within these
  double max_torque_Nm = 0.8;
};

class WrenchBiasObserver {
 public:
  WrenchBiasObserver(const WrenchBiasParams& params, double singular_value_threshold,
                     double max_pseudo_inverse_damping) noexcept;

  // One cycle at state (q, q̇) with its model terms: `sensed` is the sensor's wrench (base frame, at the
  // TCP) and `applied` the joint torque of the last cycle's command, which acted since the last call;
  // `sensed` is what acted over that cycle. `sensed_valid` false (a held or missing sample) skips the
  // comparison, not the model's bookkeeping.
  void update(double time_s, const core::Vector6d& sensed, bool sensed_valid, const core::JointVector& dq,
              const RobotTerms& terms, const core::JointVector& applied) noexcept;
  const core::Vector6d& bias() const noexcept { return bias_; }
  bool saturated() const noexcept { return saturated_; }
  void reset() noexcept;

 private:
  WrenchBiasParams p_;
  double threshold_, max_damping_;
  bool have_last_ = false, saturated_ = false;
  double last_time_s_ = 0.0;
  core::JointVector last_dq_ = core::JointVector::Zero(), last_h_ = core::JointVector::Zero();
  JointMatrix last_mass_ = JointMatrix::Identity();  // with last_h_ = C q̇ + g: eq_dyn at the last state
  Eigen::Matrix<double, 6, core::kJoints> last_pinv_t_ = Eigen::Matrix<double, 6, core::kJoints>::Zero();
  core::Vector6d difference_ = core::Vector6d::Zero();  // f_sensor − f̂, low-passed
  core::Vector6d bias_ = core::Vector6d::Zero(), bias_rate_ = core::Vector6d::Zero();
};

}  // namespace sonopath::control
