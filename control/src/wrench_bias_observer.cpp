#include "sonopath/control/wrench_bias_observer.hpp"

#include <cmath>

namespace sonopath::control {

namespace {

// A gap longer than this (a paused backend, a restart) breaks the finite difference of q̇.
constexpr double kMaxStep_s = 0.01;
// The difference is low-passed before the loop: the model's noise is q̇'s differenced, white up to the
// control rate, and the loop's proportional path would pass it at 2/T; this cuts it by √(Δt / 2τ) (≈ 14×
// at 0.1 s) for a lag of τ on a ramp (25 mN at 0.25 N/s).
constexpr double kPrefilter_s = 0.1;

void limitNorm(Eigen::Ref<Eigen::Vector3d> v, double max, bool& saturated) noexcept {
  const double n = v.norm();
  if (n <= max) return;
  v *= max / n;
  saturated = true;
}

}  // namespace

WrenchBiasObserver::WrenchBiasObserver(const WrenchBiasParams& params, double singular_value_threshold,
                                       double max_pseudo_inverse_damping) noexcept
    : p_(params), threshold_(singular_value_threshold), max_damping_(max_pseudo_inverse_damping) {}

void WrenchBiasObserver::reset() noexcept {
  have_last_ = saturated_ = false;
  bias_.setZero();
  bias_rate_.setZero();
  difference_.setZero();
}

void WrenchBiasObserver::update(double time_s, const core::Vector6d& sensed, bool sensed_valid,
                                const core::JointVector& dq, const RobotTerms& terms,
                                const core::JointVector& applied) noexcept {
  if (!p_.enabled) return;
  const double dt = time_s - last_time_s_;
  if (have_last_ && sensed_valid && sensed.allFinite() && dt > 0.0 && dt <= kMaxStep_s) {
    // eq_dyn over the last cycle, the state and the torque as they were at its start. The sample read now
    // is the wrench that acted over it (a simulator's sensor, and the Panda's, report the step just taken).
    const core::JointVector tau_ext = last_mass_ * (dq - last_dq_) / dt + last_h_ - applied;
    const core::Vector6d model = last_pinv_t_ * tau_ext;
    difference_ += (dt / kPrefilter_s) * (sensed - model - difference_);
    const core::Vector6d e = difference_ - bias_;
    const double w = 1.0 / p_.time_constant_s;
    bias_rate_ += w * w * e * dt;
    bias_ += (bias_rate_ + 2.0 * w * e) * dt;
    bool force_held = false, torque_held = false;
    limitNorm(bias_.head<3>(), p_.max_force_N, force_held);
    limitNorm(bias_.tail<3>(), p_.max_torque_Nm, torque_held);
    if (force_held) bias_rate_.head<3>().setZero();
    if (torque_held) bias_rate_.tail<3>().setZero();
    saturated_ = force_held || torque_held;
  }
  have_last_ = true;
  last_time_s_ = time_s;
  last_dq_ = dq;
  last_mass_ = terms.mass;
  last_h_ = terms.coriolis + terms.gravity;
  last_pinv_t_ = dampedPseudoInverse(terms.jacobian, threshold_, max_damping_).matrix.transpose();
}

}  // namespace sonopath::control
