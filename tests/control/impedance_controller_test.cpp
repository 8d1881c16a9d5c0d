#include "sonopath/control/impedance_controller.hpp"

#include "sonopath/control/passivity_monitor.hpp"
#include "sonopath/control/pseudo_inverse.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <tuple>

#include "arm_simulation.hpp"
#include "sonopath/core/so3.hpp"
#include "test_paths.hpp"

using namespace sonopath;
using control::StopReason;
using core::JointVector;

namespace {

constexpr double kDt = 1e-3;

JointVector home() {
  return (JointVector() << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4).finished();
}

// Not home(): there q₂ = 0 lines joint 1 up with joint 3, and without joint 7 the other six lose a direction.
JointVector awayFromHome() {
  return (JointVector() << 0.3, 0.4, -0.3, -2.0, 0.3, 2.2, -M_PI / 4).finished();
}

const control::RobotModel& model() {
  static const auto m =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  return m;
}

// A reference that holds the given pose, at full stiffness.
control::ImpedanceReference holding(const control::RobotTerms& t, const JointVector& q_dn) {
  control::ImpedanceReference r;
  r.desired.position_m = t.tcp_position_m;
  r.desired.orientation = t.tcp_orientation;
  r.stiffness_scale = 1.0;
  r.q_dn = q_dn;
  return r;
}

core::Vector6d criticalDamping(const control::ControllerParams& p, const core::Vector6d& k) {
  return (2.0 * p.desired_inertia.cwiseProduct(k).cwiseSqrt()).cwiseMax(p.damping_floor);
}

// The storage's ingredients as the plant has them: the model arm's TCP against the reference, the law's
// M_d and the K_d(t) and tank it applied; `work_J` is what the environment did, integrated by the test.
control::PassivitySample plantSample(const testsupport::ArmSimulation& arm,
                                     const control::ImpedanceReference& r, const control::ControlOutput& out,
                                     double work_J) {
  control::PassivitySample p;
  p.error.head<3>() = arm.terms().tcp_position_m - r.desired.position_m;
  p.error.tail<3>() = core::orientationError(arm.terms().tcp_orientation, r.desired.orientation);
  p.error_rate = arm.terms().jacobian * arm.state().dq - r.desired.velocity;
  p.inertia = control::ControllerParams{}.desired_inertia;
  p.stiffness = out.stiffness;
  p.tank_J = out.tank_J;
  p.environment_work_J = work_J;
  return p;
}

// The pose change between two TCP poses, as the work f_eᵀΔx needs it.
core::Vector6d moved(const control::RobotTerms& after, const control::RobotTerms& before) {
  core::Vector6d dx;
  dx.head<3>() = after.tcp_position_m - before.tcp_position_m;
  dx.tail<3>() = core::orientationError(after.tcp_orientation, before.tcp_orientation);
  return dx;
}

}  // namespace

// unifiedModel on the model itself: with the controller in the loop of eq_dyn and a known wrench acting,
// M_d x̃̈ + C_d x̃̇ + K_d(t) x̃ = f_e holds at every cycle, while x_d moves and K_d(t) varies.
TEST(ImpedanceController, ClosedLoopIsTheUnifiedImpedanceModel) {
  const control::ControllerParams p;
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  const control::RobotTerms t0 = arm.terms();
  core::Vector6d wrench;
  wrench << 3.0, -2.0, 5.0, 0.1, 0.0, -0.05;
  const Eigen::Vector3d dir(1.0, 0.5, -0.3);
  double worst = 0.0, worst_rot = 0.0, max_error = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    // Everything starts at rest and smoothly (within the torque-rate limit): the wrench fades in over 1 s,
    // x_d swings 2 cm back and forth along `dir`, the stiffness scale sinks from 1 to 0.3 and back.
    const core::Vector6d f_e = 0.5 * (1.0 - std::cos(M_PI * std::min(t, 1.0))) * wrench;
    control::ImpedanceReference r = holding(t0, home());
    const double w = M_PI;
    r.desired.position_m += 0.01 * (1.0 - std::cos(w * t)) * dir;
    r.desired.velocity.head<3>() = 0.01 * w * std::sin(w * t) * dir;
    r.desired.acceleration.head<3>() = 0.01 * w * w * std::cos(w * t) * dir;
    r.stiffness_scale = 0.65 + 0.35 * std::cos(0.5 * w * t);
    control::RobotState s = arm.state();
    s.wrench_ext_base = f_e;
    s.time_s = t;
    const StopReason stop = ctrl.step(s, arm.terms(), r);
    ASSERT_EQ(stop, StopReason::kNone) << control::stopReasonName(stop);
    const auto& out = ctrl.output();
    ASSERT_EQ(out.flags, 0) << t;  // no limit touched: the law acts unaltered
    // ẍ = J q̈ + J̇ q̇ with q̈ from eq_dyn under this torque.
    const JointVector qdd = arm.acceleration(out.tau_full_Nm, f_e);
    const core::Vector6d xdd = arm.terms().jacobian * qdd + arm.terms().jacobian_dot_qdot;
    const core::Vector6d xd = arm.terms().jacobian * s.dq;
    const core::Vector6d k_d = r.stiffness_scale * p.max_stiffness;
    const core::Vector6d residual = p.desired_inertia.cwiseProduct(xdd - r.desired.acceleration) +
                                    criticalDamping(p, k_d).cwiseProduct(xd - r.desired.velocity) +
                                    k_d.cwiseProduct(out.error) - f_e;
    worst = std::max(worst, residual.head<3>().norm());
    worst_rot = std::max(worst_rot, residual.tail<3>().norm());
    max_error = std::max(max_error, out.error.head<3>().norm());
    arm.step(out.tau_full_Nm, f_e, kDt);
  }
  RecordProperty("residual_force_N", ::testing::PrintToString(worst));
  RecordProperty("residual_torque_Nm", ::testing::PrintToString(worst_rot));
  EXPECT_LT(worst, 1e-9);      // N, against f_e of 6 N and spring forces of several N (measured ≈ 4e-14)
  EXPECT_LT(worst_rot, 1e-9);  // N·m
  // The wrench displaces the probe by ≈ |f|/K_d: a real deflection, not a frozen arm.
  EXPECT_GT(max_error, 0.005);
}

TEST(ImpedanceController, NullSpaceMotionDoesNotMoveTheProbe) {
  const control::ControllerParams p;
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  const control::RobotTerms t0 = arm.terms();
  JointVector q_dn = home();
  q_dn[0] += 0.4;  // a different elbow position for the same probe pose
  q_dn[2] -= 0.4;
  for (int k = 0; k < 3000; ++k) {
    control::RobotState s = arm.state();
    s.time_s = k * kDt;
    const StopReason stop = ctrl.step(s, arm.terms(), holding(t0, q_dn));
    ASSERT_EQ(stop, StopReason::kNone);
    const auto& out = ctrl.output();
    arm.step(out.tau_full_Nm, core::Vector6d::Zero(), kDt);
  }
  RecordProperty("null_space_joint_motion_rad", ::testing::PrintToString((arm.state().q - home()).norm()));
  RecordProperty("null_space_tip_drift_m",
                 ::testing::PrintToString((arm.terms().tcp_position_m - t0.tcp_position_m).norm()));
  EXPECT_GT((arm.state().q - home()).norm(), 0.2);                           // the joints moved …
  EXPECT_LT((arm.terms().tcp_position_m - t0.tcp_position_m).norm(), 1e-9);  // … the probe did not
  EXPECT_LT(core::orientationError(arm.terms().tcp_orientation, t0.tcp_orientation).norm(), 1e-9);
  // The null-space spring and its damping K_vn work on no part of the port's storage (energy_tank.hpp): the
  // tank neither paid for the self-motion nor was refilled by its damping.
  EXPECT_NEAR(ctrl.output().tank_J, p.energy_tank.initial_J, 1e-9);
}

// A joint 0.05 rad from its limit, 0.10 rad into the buffer, the null-space target following q (as in
// recovery and guidance, where nothing else resists self-motion): the buffer's spring moves it out through N
// and the probe stays put. Without the spring it stays where it is.
TEST(ImpedanceController, SelfMotionIsPushedOutOfTheJointLimitBuffer) {
  const auto run = [](double stiffness_per_s2) {
    control::ControllerParams p;
    p.joint_limit_stiffness_per_s2 = stiffness_per_s2;
    control::ImpedanceController ctrl(p, model().limits());
    JointVector q0 = home();
    q0[0] = model().limits().q_max[0] - 0.05;
    testsupport::ArmSimulation arm(model(), q0);
    const control::RobotTerms t0 = arm.terms();
    for (int k = 0; k < 3000; ++k) {
      control::RobotState s = arm.state();
      s.time_s = k * kDt;
      control::ImpedanceReference r = holding(t0, s.q);
      r.stiffness_scale = 0.5;
      const StopReason stop = ctrl.step(s, arm.terms(), r);
      EXPECT_EQ(stop, StopReason::kNone) << control::stopReasonName(stop);
      const auto& out = ctrl.output();
      if (stop != StopReason::kNone) break;
      arm.step(out.tau_full_Nm, core::Vector6d::Zero(), kDt);
    }
    const double tip_m = (arm.terms().tcp_position_m - t0.tcp_position_m).norm();
    const double rot_rad = core::orientationError(arm.terms().tcp_orientation, t0.tcp_orientation).norm();
    return std::make_tuple(model().limits().q_max[0] - arm.state().q[0], tip_m, rot_rad);
  };
  const double buffer = control::ControllerParams{}.joint_limit_buffer_rad;
  const auto [clear_rad, tip_m, rot_rad] = run(control::ControllerParams{}.joint_limit_stiffness_per_s2);
  RecordProperty("clearance_after_3s_rad", ::testing::PrintToString(clear_rad));
  EXPECT_GT(clear_rad, buffer - 0.01);  // out of the buffer (from 0.05 rad) …
  EXPECT_LT(tip_m, 1e-6);               // … by self-motion alone
  EXPECT_LT(rot_rad, 1e-6);
  EXPECT_NEAR(std::get<0>(run(0.0)), 0.05, 1e-3);
}

namespace {

struct BoundedRun {
  bool stopped = false;
  StopReason reason = StopReason::kNone;
  double min_clearance_rad = std::numeric_limits<double>::infinity();  // of any joint, to its limit
  double max_rot_error_rad = 0.0, max_tip_error_m = 0.0;
  int bounded_cycles = 0, damped_cycles = 0;
  double max_speed_fraction = 0.0;      // of any joint, |q̇| / dq_max
  control::PassivityMonitor passivity;  // nothing pushes: S never above its start
};

// The probe held in place while its reference turns about the beam at `rate_rad_per_s`, up to `angle_rad`
// (joint 7 alone would turn it), then holds for 2 s.
BoundedRun turnAboutTheBeam(bool hard_limits, double angle_rad, double rate_rad_per_s,
                            const JointVector& q0 = awayFromHome()) {
  control::ControllerParams p;
  p.hard_joint_limits = hard_limits;
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), q0);
  const control::RobotTerms t0 = arm.terms();
  const control::JointLimits& l = model().limits();
  BoundedRun r;
  const int cycles = static_cast<int>((std::abs(angle_rad) / rate_rad_per_s + 2.0) / kDt);
  for (int k = 0; k < cycles; ++k) {
    const double t = k * kDt, sign = angle_rad < 0.0 ? -1.0 : 1.0;
    const double turned = sign * std::min(std::abs(angle_rad), rate_rad_per_s * t);
    const bool turning = rate_rad_per_s * t < std::abs(angle_rad);
    control::ImpedanceReference ref = holding(t0, q0);
    ref.desired.orientation = t0.tcp_orientation * Eigen::AngleAxisd(turned, Eigen::Vector3d::UnitZ());
    ref.desired.velocity.tail<3>() =
        turning ? (sign * rate_rad_per_s * (t0.tcp_orientation * Eigen::Vector3d::UnitZ())).eval()
                : Eigen::Vector3d::Zero();
    control::RobotState s = arm.state();
    s.time_s = t;
    const control::RobotTerms terms = arm.terms();
    const StopReason stop = ctrl.step(s, terms, ref);
    const auto& out = ctrl.output();
    if (stop != StopReason::kNone) {
      r.stopped = true;
      r.reason = stop;
      break;
    }
    r.bounded_cycles += (out.flags & control::kJointBounded) != 0;
    r.damped_cycles += (out.flags & control::kJointBounded) && (out.flags & control::kSingularityDamped);
    r.max_speed_fraction = std::max(r.max_speed_fraction, s.dq.cwiseAbs().cwiseQuotient(l.dq_max).maxCoeff());
    r.passivity.observe(t, plantSample(arm, ref, out, 0.0));
    r.min_clearance_rad =
        std::min({r.min_clearance_rad, (s.q - l.q_min).minCoeff(), (l.q_max - s.q).minCoeff()});
    r.max_tip_error_m = std::max(r.max_tip_error_m, (terms.tcp_position_m - t0.tcp_position_m).norm());
    r.max_rot_error_rad = std::max(
        r.max_rot_error_rad, core::orientationError(terms.tcp_orientation, ref.desired.orientation).norm());
    arm.step(out.tau_full_Nm, core::Vector6d::Zero(), kDt);
  }
  return r;
}

}  // namespace

// A turn about the beam that joint 7 alone cannot give (its limit is 2.1 rad from home; the turn is 2.4):
// without the bounds the arm stops at the margin; with them joint 7 is held before its limit and the other
// joints turn the probe the rest of the way, the probe kept where it was.
TEST(ImpedanceController, ATaskThatRunsAJointToItsLimitIsRedoneByTheOthers) {
  const double turn_rad = -2.3, rate_rad_per_s = 0.3;
  const BoundedRun off = turnAboutTheBeam(false, turn_rad, rate_rad_per_s);
  EXPECT_TRUE(off.stopped);
  EXPECT_EQ(off.reason, StopReason::kJointPosition);
  const BoundedRun on = turnAboutTheBeam(true, turn_rad, rate_rad_per_s);
  RecordProperty("min_clearance_rad", ::testing::PrintToString(on.min_clearance_rad));
  RecordProperty("max_rot_error_rad", ::testing::PrintToString(on.max_rot_error_rad));
  RecordProperty("max_tip_error_m", ::testing::PrintToString(on.max_tip_error_m));
  RecordProperty("bounded_cycles", on.bounded_cycles);
  EXPECT_FALSE(on.stopped) << control::stopReasonName(on.reason);
  EXPECT_GT(on.bounded_cycles, 100);
  EXPECT_GT(on.min_clearance_rad, control::ControllerParams{}.joint_limit_guard_rad - 0.01);
  EXPECT_LT(on.max_rot_error_rad, 0.05);
  EXPECT_LT(on.max_tip_error_m, 0.01);
  // The bounds bend the task's dynamics away from the impedance model; the tank observes and pays for it.
  RecordProperty("bounded_margin_J", ::testing::PrintToString(on.passivity.marginJ()));
  EXPECT_GE(on.passivity.marginJ(), -1e-9);
}

// The same turn from home, where q₂ = 0 lines joint 1 up with joint 3: with joint 7 at its bound the six
// left are singular, and the damped re-solve drives joints 1 and 3 against each other (they reached the
// safety's speed before the speed bounds: a joint_velocity stop). Now they are held under
// joint_speed_fraction, the re-solve is flagged as damped, and the probe still turns; the direction the six
// have lost is where the tip gives way (measured 9.0 cm, the rotation held to 0.04 rad).
TEST(ImpedanceController, ABoundedJointAtASingularityDoesNotSwingTheOthers) {
  const BoundedRun on = turnAboutTheBeam(true, -2.3, 0.3, home());
  RecordProperty("max_speed_fraction", ::testing::PrintToString(on.max_speed_fraction));
  RecordProperty("damped_cycles", on.damped_cycles);
  RecordProperty("max_rot_error_rad", ::testing::PrintToString(on.max_rot_error_rad));
  EXPECT_FALSE(on.stopped) << control::stopReasonName(on.reason);
  EXPECT_GT(on.damped_cycles, 0);
  EXPECT_LT(on.max_speed_fraction, control::ControllerParams{}.joint_speed_fraction + 0.02);
  EXPECT_LT(on.max_rot_error_rad, 0.05);
  EXPECT_LT(on.max_tip_error_m, 0.12);
  EXPECT_GE(on.passivity.marginJ(), -1e-9);
}

TEST(ImpedanceController, ReleasedArmComesToRestAtZeroStiffness) {
  // Human-guided: K_d = 0, x_d = x at rest, so M_d ẍ + C_d ẋ = f_e with the damping floor.
  const control::ControllerParams p;
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  double peak_speed = 0.0;
  for (int k = 0; k < 4000; ++k) {
    control::ImpedanceReference r = holding(arm.terms(), arm.state().q);
    r.stiffness_scale = 0.0;
    const core::Vector6d f_e =
        k < 300 ? (core::Vector6d() << 4.0, 0, 0, 0, 0, 0).finished() : core::Vector6d::Zero();  // a shove
    control::RobotState s = arm.state();
    s.time_s = k * kDt;
    s.wrench_ext_base = f_e;
    const StopReason stop = ctrl.step(s, arm.terms(), r);
    ASSERT_EQ(stop, StopReason::kNone) << control::stopReasonName(stop) << " at " << s.time_s;
    const auto& out = ctrl.output();
    EXPECT_TRUE(out.stiffness.isZero());
    peak_speed = std::max(peak_speed, (arm.terms().jacobian * s.dq).head<3>().norm());
    arm.step(out.tau_full_Nm, f_e, kDt);
  }
  EXPECT_GT(peak_speed, 0.1);  // the shove moved it (terminal speed |f|/C_d = 0.2 m/s) …
  const core::Vector6d v = arm.terms().jacobian * arm.state().dq;
  EXPECT_LT(v.head<3>().norm(),
            1e-3);  // … and it stopped on its own  // at rest again (time constant M_d/C_d = 0.15 s)
  EXPECT_LT(arm.state().dq.norm(), 0.02);
}

namespace {

struct PushRun {
  StopReason stop = StopReason::kNone;
  double max_speed_fraction = 0.0;  // of any joint, |q̇| / dq_max
  double max_tcp_speed_m_per_s = 0.0;
  control::PassivityMonitor passivity;
};

// The released arm (K_d = 0, x_d = x) pushed across its reach at home, where the TCP's motion along y is
// joint 1's: 28 N against the damping floor's 20 N·s/m would carry it at 1.4 m/s, 2.8 rad/s of joint 1
// (dq_max 2.175).
PushRun pushTheReleasedArm(bool hard_limits) {
  control::ControllerParams p;
  p.hard_joint_limits = hard_limits;
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  const control::JointLimits& l = model().limits();
  PushRun r;
  double work_J = 0.0;
  for (int k = 0; k < 1500; ++k) {
    control::ImpedanceReference ref = holding(arm.terms(), arm.state().q);
    ref.stiffness_scale = 0.0;
    const core::Vector6d f_e =
        k < 1000 ? (core::Vector6d() << 0, 28.0, 0, 0, 0, 0).finished() : core::Vector6d::Zero();
    control::RobotState s = arm.state();
    s.time_s = k * kDt;
    s.wrench_ext_base = f_e;
    r.stop = ctrl.step(s, arm.terms(), ref);
    if (r.stop != StopReason::kNone) break;
    r.passivity.observe(s.time_s, plantSample(arm, ref, ctrl.output(), work_J));
    r.max_speed_fraction = std::max(r.max_speed_fraction, s.dq.cwiseAbs().cwiseQuotient(l.dq_max).maxCoeff());
    r.max_tcp_speed_m_per_s =
        std::max(r.max_tcp_speed_m_per_s, (arm.terms().jacobian * s.dq).head<3>().norm());
    const control::RobotTerms before = arm.terms();
    arm.step(ctrl.output().tau_full_Nm, f_e, kDt);
    work_J += f_e.dot(moved(arm.terms(), before));
  }
  return r;
}

}  // namespace

// Without the bounds the push drives joint 1 past the safety's speed and the arm stops; with them every joint
// stays under joint_speed_fraction (plus what one 10-ms servo lag lets through) and the arm yields slower
// instead: the bounds do work against the push, which leaves the loop passive.
TEST(ImpedanceController, AHardPushCarriesTheArmNoFasterThanTheJointSpeedBounds) {
  const PushRun off = pushTheReleasedArm(false);
  EXPECT_EQ(off.stop, StopReason::kJointVelocity);
  const PushRun on = pushTheReleasedArm(true);
  RecordProperty("max_speed_fraction", ::testing::PrintToString(on.max_speed_fraction));
  RecordProperty("max_tcp_speed_m_per_s", ::testing::PrintToString(on.max_tcp_speed_m_per_s));
  ASSERT_EQ(on.stop, StopReason::kNone) << control::stopReasonName(on.stop);
  const control::ControllerParams p;
  EXPECT_LT(on.max_speed_fraction, p.joint_speed_fraction + 0.02);
  EXPECT_GT(on.max_speed_fraction, p.joint_speed_fraction - 0.05);  // the push did reach the bound
  EXPECT_GE(on.passivity.marginJ(), -1e-9);
}

// The energy tank between navigation's stiffness scale and the law (energy_tank.hpp): a jump to full
// stiffness 8 cm from x_d would create ½ K_g x̃² ≈ 2 J; the tank (1 J) pays for part of it and the rest
// follows as damping refills it. Disabled, the jump is taken whole and the unpaid energy is reported.
TEST(ImpedanceController, AStiffnessJumpOnAStretchedSpringIsWhatTheTankCanPay) {
  for (const bool enabled : {true, false}) {
    control::ControllerParams p;
    p.energy_tank.enabled = enabled;
    control::ImpedanceController ctrl(p, model().limits());
    testsupport::ArmSimulation arm(model(), home());
    control::ImpedanceReference r = holding(arm.terms(), home());
    r.desired.position_m += Eigen::Vector3d(0.0, 0.08, 0.0);
    double first_k = -1.0;
    for (int k = 0; k < 2000; ++k) {
      r.stiffness_scale = k < 10 ? 0.0 : 1.0;
      control::RobotState s = arm.state();
      s.time_s = k * kDt;
      const StopReason stop = ctrl.step(s, arm.terms(), r);
      ASSERT_EQ(stop, StopReason::kNone) << control::stopReasonName(stop);
      const auto& out = ctrl.output();
      if (k == 10) {
        first_k = out.stiffness[0];
        EXPECT_EQ((out.flags & control::kTankLimited) != 0, enabled);
      }
      EXPECT_GE(out.tank_J, p.energy_tank.min_J - 1e-12);
      EXPECT_LE(out.tank_J, p.energy_tank.max_J + 1e-12);
      arm.step(out.tau_full_Nm, core::Vector6d::Zero(), kDt);
    }
    const auto& out = ctrl.output();
    if (enabled) {
      // ½ s K_g x̃² = initial − min: s = 0.95 J / 2.02 J.
      EXPECT_NEAR(first_k, 630.0 * 0.95 / (0.5 * 630.0 * 0.08 * 0.08), 5.0);
      EXPECT_DOUBLE_EQ(out.tank_deficit_J, 0.0);
      EXPECT_DOUBLE_EQ(out.stiffness[0], 630.0);  // refilled by damping as the arm moved to x_d
    } else {
      EXPECT_DOUBLE_EQ(first_k, 630.0);
      EXPECT_GT(out.tank_deficit_J, 0.9);  // ≈ 2.0 J created, 0.95 J of it within the ledger's tank
    }
    EXPECT_LT(out.error.head<3>().norm(), 0.01);
  }
}

namespace {

struct GrabRun {
  control::PassivityMonitor check, broken;  // the tank's level; the old ledger's (the null space credited)
  double deficit_J = 0.0, nullspace_credit_J = 0.0, max_joint_motion_rad = 0.0;
  int bounded_cycles = 0;
};

// The 7-joint law through what the old null-space booking got wrong: the reference carries the probe 10 cm
// in 1 s with q_dn held (the task's motion stretches the null-space spring), then a doctor's grab fades the
// stiffness to 0 in 0.1 s while x_d and q_dn follow the held probe (guided mode: q_dn reset every cycle) and
// the hand pulls it 3 cm further; at 2 s the hand lets go, q_dn is reset to where the arm is and the
// stiffness returns in 0.1 s. The wrench the controller measures is the one the plant felt over the last
// step, as a wrist sensor reports it.
GrabRun grabWithANullSpaceReset() {
  const control::ControllerParams p;
  control::ImpedanceController ctrl(p, model().limits());
  const JointVector q0 = awayFromHome();
  testsupport::ArmSimulation arm(model(), q0);
  const control::RobotTerms t0 = arm.terms();
  GrabRun run;
  control::ImpedanceReference r = holding(t0, q0);
  core::Vector6d felt = core::Vector6d::Zero();
  double work_J = 0.0, old_scale = 0.0;
  JointVector last_q_dn = q0;
  Eigen::Vector3d grab_at = Eigen::Vector3d::Zero();
  const Eigen::Vector3d carry(0.0, 0.1, 0.05), pull(0.0, 0.0, 0.03);
  for (int k = 0; k < 3500; ++k) {
    const double t = k * kDt;
    const control::RobotTerms terms = arm.terms();
    core::Vector6d f_e = core::Vector6d::Zero();
    double scale = 1.0;
    if (t < 1.0) {  // minimum-jerk carry
      const double u = t, sh = u * u * u * (10 - 15 * u + 6 * u * u), dsh = 30 * u * u * (1 - u) * (1 - u),
                   ddsh = 60 * u * (1 - u) * (1 - 2 * u);
      r.desired.position_m = t0.tcp_position_m + sh * carry;
      r.desired.velocity.head<3>() = dsh * carry;
      r.desired.acceleration.head<3>() = ddsh * carry;
    } else if (t < 2.0) {  // held
      if (grab_at.isZero()) grab_at = terms.tcp_position_m;
      const double u = std::min(1.0, (t - 1.0) / 0.5);
      const Eigen::Vector3d hand = grab_at + u * u * (3 - 2 * u) * pull;
      const Eigen::Vector3d v = (terms.jacobian * arm.state().dq).head<3>();
      f_e.head<3>() = 2000.0 * (hand - terms.tcp_position_m) - 60.0 * v;
      scale = std::max(0.0, 1.0 - (t - 1.0) / 0.1);
      r.desired.position_m = terms.tcp_position_m;  // guided: x_d = x at rest, q_dn = q
      r.desired.orientation = terms.tcp_orientation;
      r.desired.velocity.setZero();
      r.desired.acceleration.setZero();
      r.q_dn = arm.state().q;
    } else {
      if (t < 2.0 + kDt / 2) r.q_dn = arm.state().q;  // the new mode's q_dn, then held
      scale = std::min(1.0, (t - 2.0) / 0.1);
    }
    const double fade = scale;
    r.stiffness_scale = fade;
    control::RobotState s = arm.state();
    s.time_s = t;
    s.wrench_ext_base = felt;
    const StopReason stop = ctrl.step(s, terms, r);
    EXPECT_EQ(stop, StopReason::kNone) << control::stopReasonName(stop) << " at " << t;
    if (stop != StopReason::kNone) break;
    const auto& out = ctrl.output();
    run.bounded_cycles += (out.flags & control::kJointBounded) != 0;
    const control::PassivitySample sample = plantSample(arm, r, out, work_J);
    run.check.observe(t, sample);
    // The old ledger's null-space term: ½ K_gn q̃ᵀ M q̃ paid as the scale rose and as q_dn moved away from q,
    // credited as they went the other way, never debited when the task's motion stretched it.
    const auto nullspace = [&](const JointVector& q_dn) {
      const JointVector q_err = s.q - q_dn;
      return 0.5 * p.max_nullspace_stiffness_per_s2 * q_err.dot(terms.mass * q_err);
    };
    const double n_now = nullspace(r.q_dn), n_before = nullspace(k == 0 ? r.q_dn : last_q_dn);
    run.nullspace_credit_J -= (out.stiffness_scale - old_scale) * n_now + old_scale * (n_now - n_before);
    old_scale = out.stiffness_scale;
    last_q_dn = r.q_dn;
    control::PassivitySample old = sample;
    old.tank_J += run.nullspace_credit_J;
    run.broken.observe(t, old);
    run.max_joint_motion_rad = std::max(run.max_joint_motion_rad, (s.q - q0).cwiseAbs().maxCoeff());
    arm.step(out.tau_full_Nm, f_e, kDt);
    work_J += f_e.dot(moved(arm.terms(), terms));
    felt = f_e;
  }
  run.deficit_J = ctrl.output().tank_deficit_J;
  return run;
}

}  // namespace

// The tank on the 7-joint law, checked from outside its ledger (passivity_monitor.hpp): through a grab that
// stretches the null-space spring, a reset of q_dn and the stiffness fading out and back, S = ½ x̃̇ᵀ M_d x̃̇ +
// ½ x̃ᵀ K_d x̃ + T never rises above its start plus the hand's work. The old ledger, which credited the
// null-space spring's energy when it softened, shows a negative margin on the same run: the check sees it.
TEST(ImpedanceController, TheTankKeepsTheSevenJointLawPassiveThroughAGrabAndANullSpaceReset) {
  const GrabRun run = grabWithANullSpaceReset();
  RecordProperty("margin_J", ::testing::PrintToString(run.check.marginJ()));
  RecordProperty("old_ledger_margin_J", ::testing::PrintToString(run.broken.marginJ()));
  EXPECT_GT(run.max_joint_motion_rad, 0.2);  // the carry moved the joints: the null-space spring stretched
  EXPECT_GE(run.check.marginJ(), -1e-9);     // rounding only: the tank observes the plant it drives
  EXPECT_EQ(run.check.negativeCycles(), 0);
  EXPECT_DOUBLE_EQ(run.deficit_J, 0.0);
  EXPECT_GT(run.nullspace_credit_J, 0.05);  // net: the energy the old ledger would have let the law spend
  EXPECT_LT(run.broken.marginJ(), -0.05);   // what the old ledger credited appears as energy from nowhere
  EXPECT_GT(run.broken.negativeCycles(), 100);
}

TEST(ImpedanceController, WrenchSignConventions) {
  // The skin pushes the probe back with 10 N along −z of the probe: the probe presses with ᴱf_z = +10 N.
  const Eigen::Quaterniond probe(Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, 1, 0).normalized()));
  core::Vector6d f_e = core::Vector6d::Zero();
  f_e.head<3>() = -10.0 * (probe * Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(control::probePushForce(f_e, probe), 10.0, 1e-12);
  // libfranka reports what the robot exerts on the environment: the opposite.
  std::array<double, 6> libfranka{};
  for (int i = 0; i < 6; ++i) libfranka[static_cast<std::size_t>(i)] = -f_e[i];
  EXPECT_LT((control::externalWrenchFromLibfranka(libfranka) - f_e).norm(), 1e-15);
  // And the controller reports ᴱf_z from the state it is given.
  control::ImpedanceController ctrl({}, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  control::RobotState s = arm.state();
  s.wrench_ext_base.head<3>() = -10.0 * (arm.terms().tcp_orientation * Eigen::Vector3d::UnitZ());
  ASSERT_EQ(ctrl.step(s, arm.terms(), holding(arm.terms(), home())), StopReason::kNone);
  EXPECT_NEAR(ctrl.output().fz_probe_N, 10.0, 1e-9);
  // A known wrench yields the matching torques: Jᵀ f_e enters the law with the sign of eq_controller.
  const control::RobotTerms t = arm.terms();
  control::ImpedanceReference r = holding(t, home());
  control::ImpedanceController a({}, model().limits()), b({}, model().limits());
  control::RobotState s0 = arm.state(), s1 = arm.state();
  s1.wrench_ext_base << 0, 0, -5.0, 0, 0, 0;
  ASSERT_EQ(a.step(s0, t, r), StopReason::kNone);
  ASSERT_EQ(b.step(s1, t, r), StopReason::kNone);
  const JointVector u0 = a.output().tau_full_Nm, u1 = b.output().tau_full_Nm;
  const control::ControllerParams p;
  // J⁺ from Eigen's complete orthogonal decomposition, not the controller's own: home is far from a
  // singularity (σ_min above the damping threshold), where the law's J⁺ is the Moore–Penrose inverse.
  ASSERT_GT(Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(t.jacobian)).singularValues().minCoeff(),
            p.singular_value_threshold);
  const Eigen::Matrix<double, 7, 6> j_pinv =
      Eigen::CompleteOrthogonalDecomposition<control::Jacobian>(t.jacobian).pseudoInverse();
  const JointVector expected = -t.jacobian.transpose() * s1.wrench_ext_base +
                               t.mass * (j_pinv * s1.wrench_ext_base.cwiseQuotient(p.desired_inertia));
  EXPECT_LT(((u1 - u0) - expected).norm(), 1e-9);
}

namespace {

struct SafetyCase {
  const char* name;
  StopReason expected;
  void (*craft)(control::RobotState&, control::ImpedanceReference&);
};

void PrintTo(const SafetyCase& c, std::ostream* os) {
  *os << c.name;
}

class Safety : public ::testing::TestWithParam<SafetyCase> {};

}  // namespace

TEST_P(Safety, EachStopReasonFromACraftedInput) {
  const SafetyCase& c = GetParam();
  control::ImpedanceController ctrl({}, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  control::RobotState s = arm.state();
  control::ImpedanceReference r = holding(arm.terms(), home());
  ASSERT_EQ(ctrl.step(s, arm.terms(), r), StopReason::kNone);
  s.time_s += kDt;
  c.craft(s, r);
  const StopReason stop = ctrl.step(s, arm.terms(), r);
  EXPECT_EQ(stop, c.expected) << control::stopReasonName(stop);
  EXPECT_TRUE(ctrl.output().tau_full_Nm.allFinite());
  // Latched: a good input does not restart the robot, only reset() does.
  control::RobotState good = arm.state();
  good.time_s = s.time_s + kDt;
  if (!std::isfinite(good.time_s)) good.time_s = 1.0;
  EXPECT_EQ(ctrl.step(good, arm.terms(), holding(arm.terms(), home())), c.expected);  // latched
  EXPECT_EQ(ctrl.stopReason(), c.expected);
  ctrl.reset();
  good.time_s += kDt;
  EXPECT_EQ(ctrl.step(good, arm.terms(), holding(arm.terms(), home())), StopReason::kNone);
}

INSTANTIATE_TEST_SUITE_P(
    Control, Safety,
    ::testing::Values(
        SafetyCase{"force", StopReason::kExternalForce,
                   [](control::RobotState& s, control::ImpedanceReference&) { s.wrench_ext_base[1] = 31.0; }},
        SafetyCase{"torque", StopReason::kExternalTorque,
                   [](control::RobotState& s, control::ImpedanceReference&) { s.wrench_ext_base[5] = 4.5; }},
        SafetyCase{"joint_position", StopReason::kJointPosition,
                   [](control::RobotState& s, control::ImpedanceReference&) { s.q[5] = 3.74; }},
        SafetyCase{"joint_velocity", StopReason::kJointVelocity,
                   [](control::RobotState& s, control::ImpedanceReference&) { s.dq[4] = -2.5; }},
        SafetyCase{"nan_state", StopReason::kNonFiniteInput,
                   [](control::RobotState& s, control::ImpedanceReference&) {
                     s.dq[2] = std::numeric_limits<double>::quiet_NaN();
                   }},
        SafetyCase{"inf_reference", StopReason::kNonFiniteInput,
                   [](control::RobotState&, control::ImpedanceReference& r) {
                     r.desired.acceleration[0] = std::numeric_limits<double>::infinity();
                   }},
        SafetyCase{
            "overflowing_law", StopReason::kNonFiniteOutput,
            [](control::RobotState&, control::ImpedanceReference& r) { r.desired.acceleration[0] = 1e308; }},
        SafetyCase{"time_stands_still", StopReason::kTimeNotIncreasing,
                   [](control::RobotState& s, control::ImpedanceReference&) { s.time_s -= kDt; }}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(ImpedanceController, LimitsAreFlaggedNeverSilent) {
  control::ControllerParams p;
  p.energy_tank.enabled = false;  // with it, the jump below would be softened to what the tank holds
  control::ImpedanceController ctrl(p, model().limits());
  testsupport::ArmSimulation arm(model(), home());
  control::RobotState s = arm.state();
  control::ImpedanceReference r = holding(arm.terms(), home());
  ASSERT_EQ(ctrl.step(s, arm.terms(), r), StopReason::kNone);
  ASSERT_EQ(ctrl.output().flags, 0);
  // x_d 50 cm away: the spring asks for more than the rate limit allows in 1 ms, then more than tau_max.
  r.desired.position_m.z() -= 0.5;
  JointVector last = ctrl.output().tau_full_Nm;
  bool saw_torque_limit = false;
  for (int k = 1; k < 200; ++k) {
    s.time_s = k * kDt;
    ASSERT_EQ(ctrl.step(s, arm.terms(), r), StopReason::kNone) << k;
    const auto& out = ctrl.output();
    if (k < 10) {
      EXPECT_NE(out.flags & control::kTorqueRateLimited, 0) << k;
    }
    EXPECT_LE((out.tau_full_Nm - last).cwiseAbs().maxCoeff(), 1000.0 * kDt + 1e-9);
    EXPECT_LE((out.tau_full_Nm.cwiseAbs() - model().limits().tau_max).maxCoeff(), 1e-9);
    saw_torque_limit |= (out.flags & control::kTorqueLimited) != 0;
    last = out.tau_full_Nm;
    // libfranka's command is the same torque without gravity.
    EXPECT_LT((out.tau_libfranka_Nm - (out.tau_full_Nm - arm.terms().gravity)).norm(), 1e-12);
  }
  EXPECT_TRUE(saw_torque_limit);
}

// The joint bounds clamp each joint's acceleration between a lower and an upper bound that meet where the
// guards on either side meet: a guard of half a joint's span or more would hand std::clamp lo > hi.
TEST(ImpedanceController, AGuardThatLeavesAJointNoRangeIsRefused) {
  const control::JointLimits& l = model().limits();
  const JointVector span = l.q_max - l.q_min;
  Eigen::Index narrowest = 0;
  span.minCoeff(&narrowest);
  control::ControllerParams p;
  p.joint_limit_guard_rad = 0.5 * span[narrowest];
  try {
    control::ImpedanceController ctrl(p, l);
    FAIL() << "a guard of " << p.joint_limit_guard_rad << " rad was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("control.joint_limit_guard_rad"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("joint " + std::to_string(narrowest + 1) + " no range"),
              std::string::npos)
        << e.what();
  }
  p.joint_limit_guard_rad = 0.49 * span[narrowest];  // just inside: accepted
  EXPECT_NO_THROW(control::ImpedanceController(p, l));
}
