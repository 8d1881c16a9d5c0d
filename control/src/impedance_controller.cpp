#include "sonopath/control/impedance_controller.hpp"

#include <algorithm>
#include <cmath>

#include "sonopath/control/pseudo_inverse.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/so3.hpp"

namespace sonopath::control {

namespace {

bool finite(const RobotState& s) noexcept {
  return std::isfinite(s.time_s) && s.q.allFinite() && s.dq.allFinite() && s.wrench_ext_base.allFinite();
}

bool finite(const ImpedanceReference& r) noexcept {
  return r.desired.position_m.allFinite() && r.desired.orientation.coeffs().allFinite() &&
         r.desired.velocity.allFinite() && r.desired.acceleration.allFinite() && r.q_dn.allFinite() &&
         std::isfinite(r.stiffness_scale);
}

}  // namespace

ImpedanceController::ImpedanceController(const ControllerParams& params, const JointLimits& limits)
    : p_(params), limits_(limits), tank_(params.energy_tank) {
  for (int i = 0; i < core::kJoints; ++i)
    if (!(2.0 * p_.joint_limit_guard_rad < limits_.q_max[i] - limits_.q_min[i]))
      throw ConfigError("control.joint_limit_guard_rad = " + std::to_string(p_.joint_limit_guard_rad) +
                        " leaves joint " + std::to_string(i + 1) + " no range: its limits [" +
                        std::to_string(limits_.q_min[i]) + ", " + std::to_string(limits_.q_max[i]) +
                        "] rad must span more than twice the guard");
  out_.tank_J = tank_.energy_J();
}

void ImpedanceController::reset() noexcept {
  stop_ = StopReason::kNone;
}

bool ImpedanceController::checkSafety(const RobotState& s) noexcept {
  const SafetyLimits& l = p_.safety;
  StopReason r = StopReason::kNone;
  if (s.wrench_ext_base.head<3>().norm() > l.max_force_N) {
    r = StopReason::kExternalForce;
  } else if (s.wrench_ext_base.tail<3>().norm() > l.max_torque_Nm) {
    r = StopReason::kExternalTorque;
  } else if (((s.q - limits_.q_min).array() < l.joint_position_margin_rad).any() ||
             ((limits_.q_max - s.q).array() < l.joint_position_margin_rad).any()) {
    r = StopReason::kJointPosition;
  } else if ((s.dq.array().abs() > l.joint_velocity_fraction * limits_.dq_max.array()).any()) {
    r = StopReason::kJointVelocity;
  }
  if (r == StopReason::kNone) return true;
  stop_ = r;
  return false;
}

StopReason ImpedanceController::fail(const RobotState& s, const RobotTerms* terms,
                                     StopReason reason) noexcept {
  if (!stopped()) stop_ = reason;
  out_.flags = 0;
  tank_.release();
  out_.stiffness.setZero();  // the law is off: no spring acts
  out_.damping.setZero();
  out_.stiffness_scale = 0.0;
  out_.tank_injected_W = out_.tank_dissipated_W = 0.0;
  // Stopped: gravity compensation and joint damping bring the arm to rest. Without a usable state, the last
  // known gravity torques hold the arm (libfranka's convention: zero).
  if (terms && s.dq.allFinite())
    finish(s, terms, terms->gravity - p_.safety.stop_damping_Nms_per_rad * s.dq);
  else
    finish(s, nullptr, last_gravity_);
  return stop_;
}

void ImpedanceController::finish(const RobotState& s, const RobotTerms* terms,
                                 const core::JointVector& tau_full) noexcept {
  core::JointVector tau = tau_full;
  for (int i = 0; i < core::kJoints; ++i) {
    if (std::abs(tau[i]) > limits_.tau_max[i]) {
      tau[i] = std::clamp(tau[i], -limits_.tau_max[i], limits_.tau_max[i]);
      out_.flags |= kTorqueLimited;
    }
  }
  if (terms) last_gravity_ = terms->gravity;
  // The Panda limits the rate of the command it receives, τ_d = u − g (it adds gravity itself), from the
  // previous cycle's command; the first command starts from τ_d = 0 (libfranka: a torque controller starts at
  // rest).
  core::JointVector tau_d = tau - last_gravity_;
  const double dt = started_ ? s.time_s - last_time_s_ : 0.0;
  const core::JointVector from = started_ ? last_tau_d_ : core::JointVector::Zero();
  if (std::isfinite(dt) && dt > 0.0) {
    const double max_step = p_.safety.max_torque_rate_Nm_per_s * dt;
    for (int i = 0; i < core::kJoints; ++i) {
      const double step = tau_d[i] - from[i];
      if (std::abs(step) > max_step) {
        tau_d[i] = from[i] + std::copysign(max_step, step);
        out_.flags |= kTorqueRateLimited;
      }
    }
  }
  out_.tau_libfranka_Nm = tau_d;
  out_.tau_full_Nm = tau_d + last_gravity_;
  last_tau_d_ = tau_d;
  if (std::isfinite(s.time_s)) last_time_s_ = s.time_s;
  started_ = true;
}

core::JointVector ImpedanceController::jointLimitAcceleration(const core::JointVector& q) const noexcept {
  const double b = p_.joint_limit_buffer_rad;
  const core::JointVector below = (limits_.q_min.array() + b - q.array()).cwiseMax(0.0);
  const core::JointVector above = (q.array() - (limits_.q_max.array() - b)).cwiseMax(0.0);
  return p_.joint_limit_stiffness_per_s2 * (below - above);
}

std::uint8_t ImpedanceController::boundJoints(const RobotState& s, const Jacobian& j,
                                              const core::Vector6d& task_accel,
                                              const core::JointVector& nullspace_accel,
                                              core::JointVector& qdd) const noexcept {
  // The speed toward a limit from which braking at a stops the joint at the guard, d away: √(2ad) far
  // off, d/T near it (smooth at d = 0, and pushing back inside the guard). The acceleration servoes q̇ to
  // that speed in kServo_s: near the guard q̃ obeys τq̈ + q̇ + q̃/T = 0, ω 71 rad/s, ζ 0.71 — stiff enough
  // that a wrench the sensor misreads (a drifting bias) moves the joint by millimetres past the guard.
  constexpr double kServo_s = 0.01, kT_s = 0.02;
  const double a = p_.joint_limit_braking_rad_per_s2;
  const auto speed = [&](double d) {
    return std::copysign(std::sqrt(2.0 * a * std::abs(d) + a * a * kT_s * kT_s) - a * kT_s, d);
  };
  // The speed bound is the same servo toward ±v_max. Where the two disagree the position bound wins: it is
  // what brings a joint back inside its guard.
  core::JointVector lo, hi;
  for (int i = 0; i < core::kJoints; ++i) {
    const double v_max = p_.joint_speed_fraction * limits_.dq_max[i];
    const double hi_q = (speed(limits_.q_max[i] - p_.joint_limit_guard_rad - s.q[i]) - s.dq[i]) / kServo_s;
    const double lo_q = (-speed(s.q[i] - limits_.q_min[i] - p_.joint_limit_guard_rad) - s.dq[i]) / kServo_s;
    hi[i] = std::max(std::min(hi_q, (v_max - s.dq[i]) / kServo_s), lo_q);
    lo[i] = std::min(std::max(lo_q, (-v_max - s.dq[i]) / kServo_s), hi[i]);
  }
  core::JointVector unbound = core::JointVector::Ones(), fixed = core::JointVector::Zero();
  std::uint8_t flags = 0;
  for (int round = 0; round < core::kJoints; ++round) {
    int worst = -1;
    double most = 0.0;
    for (int i = 0; i < core::kJoints; ++i) {
      const double outside = std::max(qdd[i] - hi[i], lo[i] - qdd[i]);
      if (unbound[i] > 0.0 && outside > most) {
        most = outside;
        worst = i;
      }
    }
    if (worst < 0) break;
    flags |= kJointBounded;
    unbound[worst] = 0.0;
    fixed[worst] = std::clamp(qdd[worst], lo[worst], hi[worst]);
    const Jacobian j_free = j * unbound.asDiagonal();
    const PseudoInverse pinv =
        dampedPseudoInverse(j_free, p_.singular_value_threshold, p_.max_pseudo_inverse_damping);
    if (pinv.damped) flags |= kSingularityDamped;
    qdd = fixed + pinv.matrix * (task_accel - j * fixed) +
          (JointMatrix::Identity() - pinv.matrix * j_free) * unbound.cwiseProduct(nullspace_accel);
  }
  return flags;
}

StopReason ImpedanceController::step(const RobotState& s, const RobotTerms& terms,
                                     const ImpedanceReference& ref) noexcept {
  if (!finite(s) || !finite(ref)) return fail(s, nullptr, StopReason::kNonFiniteInput);
  if (started_ && !(s.time_s > last_time_s_)) return fail(s, &terms, StopReason::kTimeNotIncreasing);
  out_.fz_probe_N = probePushForce(s.wrench_ext_base, terms.tcp_orientation);
  if (stopped() || !checkSafety(s)) return fail(s, &terms, stop_);
  out_.flags = 0;

  const Jacobian& j = terms.jacobian;
  // x̃ = x − x_d; its orientation part is the rotation vector of R R_dᵀ, the SO(3) error used throughout.
  core::Vector6d e, de;
  e.head<3>() = terms.tcp_position_m - ref.desired.position_m;
  e.tail<3>() = core::orientationError(terms.tcp_orientation, ref.desired.orientation);
  de = j * s.dq - ref.desired.velocity;

  // eq_update1, eq_update2, through the energy tank; critical damping at that stiffness, above a floor. The
  // port's work since the last cycle is f_e, measured at the step's end, over the pose's change (against a
  // passive spring that end sample overstates the energy the robot gives and understates what it gets
  // back), less the wrench's uncertainty over that move.
  const double dt = started_ ? s.time_s - last_time_s_ : 0.0;
  TankDemand demand;
  demand.spring_J = 0.5 * e.dot(p_.max_stiffness.cwiseProduct(e));
  demand.kinetic_J = 0.5 * de.dot(p_.desired_inertia.cwiseProduct(de));
  if (tank_.observing()) {  // else the pose of the last cycle the law ran is not this run's
    core::Vector6d dx;
    dx.head<3>() = terms.tcp_position_m - last_position_m_;
    dx.tail<3>() = core::orientationError(terms.tcp_orientation, last_orientation_);
    demand.port_work_J = s.wrench_ext_base.dot(dx) -
                         p_.energy_tank.force_uncertainty_N * dx.head<3>().norm() -
                         p_.energy_tank.torque_uncertainty_Nm * dx.tail<3>().norm();
  }
  const double scale = tank_.admit(ref.stiffness_scale, demand, dt);
  last_position_m_ = terms.tcp_position_m;
  last_orientation_ = terms.tcp_orientation;
  if (tank_.limited()) out_.flags |= kTankLimited;
  const core::Vector6d k = scale * p_.max_stiffness;
  const core::Vector6d c =
      (2.0 * (p_.desired_inertia.cwiseProduct(k)).cwiseSqrt()).cwiseMax(p_.damping_floor);
  const double k_n = scale * p_.max_nullspace_stiffness_per_s2;
  const double c_n = std::max(2.0 * std::sqrt(k_n), p_.nullspace_damping_floor_per_s);

  const PseudoInverse pinv =
      dampedPseudoInverse(j, p_.singular_value_threshold, p_.max_pseudo_inverse_damping);
  const auto& j_pinv = pinv.matrix;
  if (pinv.damped) out_.flags |= kSingularityDamped;
  const JointMatrix n = JointMatrix::Identity() - j_pinv * j;
  const core::Vector6d& f_e = s.wrench_ext_base;
  const core::Vector6d md_inv_fe = f_e.cwiseQuotient(p_.desired_inertia);

  // eq_unified
  const core::Vector6d task_accel =
      ref.desired.acceleration - (c.cwiseProduct(de) + k.cwiseProduct(e)).cwiseQuotient(p_.desired_inertia) -
      terms.jacobian_dot_qdot;
  const core::JointVector nullspace_accel =
      -c_n * s.dq - k_n * (s.q - ref.q_dn) + jointLimitAcceleration(s.q);
  const core::JointVector qdd_c = j_pinv * task_accel + n * nullspace_accel;
  const core::JointVector qdd_f = j_pinv * md_inv_fe;
  // eq_controller. −Jᵀf_e cancels the wrench acting, so the joints accelerate at q̈_c + J⁺M_d⁻¹f_e: that is
  // what the hard bounds hold.
  core::JointVector qdd = qdd_c + qdd_f;
  // A law that overflowed is a stop, not something for the bounds to clamp into a finite command.
  if (!qdd.allFinite()) return fail(s, &terms, StopReason::kNonFiniteOutput);
  core::JointVector u;
  const std::uint8_t bound_flags =
      p_.hard_joint_limits ? boundJoints(s, j, task_accel + md_inv_fe, nullspace_accel, qdd) : 0;
  out_.flags |= bound_flags;
  if (bound_flags & kJointBounded) {
    u = terms.mass * qdd + terms.coriolis + terms.gravity - j.transpose() * f_e;
  } else {
    u = terms.mass * qdd_c + terms.coriolis + terms.gravity - j.transpose() * f_e + terms.mass * qdd_f;
  }

  out_.error = e;
  out_.error_rate = de;
  out_.stiffness = k;
  out_.damping = c;
  out_.stiffness_scale = scale;
  out_.wrench = f_e;
  out_.tank_J = tank_.energy_J();
  out_.tank_injected_W = tank_.injected_W();
  out_.tank_dissipated_W = tank_.lost_W();
  out_.tank_deficit_J = tank_.deficit_J();
  if (!u.allFinite()) return fail(s, &terms, StopReason::kNonFiniteOutput);
  finish(s, &terms, u);
  return StopReason::kNone;
}

}  // namespace sonopath::control
