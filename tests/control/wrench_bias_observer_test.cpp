#include "sonopath/control/wrench_bias_observer.hpp"

#include <gtest/gtest.h>

#include <random>

#include "arm_simulation.hpp"
#include "sonopath/control/impedance_controller.hpp"
#include "test_paths.hpp"

using namespace sonopath;
using core::JointVector;

namespace {

constexpr double kDt = 1e-3;

const control::RobotModel& model() {
  static const auto m =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  return m;
}

struct Drift {
  double start_s = 0.0, end_s = 0.0;
  Eigen::Vector3d rate_N_per_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d at(double t) const { return rate_N_per_s * std::clamp(t - start_s, 0.0, end_s - start_s); }
};

struct BiasRun {
  double max_error_N = 0.0;  // |b̂ − b| over the run after the first second
  double final_error_N = 0.0;
  double max_estimate_N = 0.0;
  bool saturated = false;
};

// The probe pressed 1 cm into a 1 N/mm wall along the base's x, held at full stiffness by the law; the
// sensor reads the wall's force plus `drift`, the joints' speed with white noise of `dq_noise` (1σ); the
// cycle subtracts the observer's estimate before the law, as ControlCycle does. The wall is touched at
// `contact_s`, before it the probe is free.
BiasRun pressAgainstAWall(const Drift& drift, double dq_noise, double duration_s, double contact_s = 0.0) {
  const control::ControllerParams p;
  control::ImpedanceController ctrl(p, model().limits());
  control::WrenchBiasObserver observer({}, p.singular_value_threshold, p.max_pseudo_inverse_damping);
  const JointVector q0 = (JointVector() << 0.3, 0.4, -0.3, -2.0, 0.3, 2.2, -M_PI / 4).finished();
  testsupport::ArmSimulation arm(model(), q0);
  const control::RobotTerms t0 = arm.terms();
  control::ImpedanceReference ref;
  ref.desired.position_m = t0.tcp_position_m + Eigen::Vector3d(0.01, 0, 0);
  ref.desired.orientation = t0.tcp_orientation;
  ref.stiffness_scale = 1.0;
  ref.q_dn = q0;
  const double wall_x = t0.tcp_position_m.x(), k_wall = 1000.0;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss(0.0, 1.0);
  BiasRun r;
  core::Vector6d f_e = core::Vector6d::Zero();
  JointVector applied = JointVector::Zero();
  for (int k = 0; k * kDt < duration_s; ++k) {
    const double t = k * kDt;
    control::RobotState s = arm.state();
    s.time_s = t;
    for (int i = 0; i < core::kJoints; ++i) s.dq[i] += dq_noise * gauss(rng);
    const control::RobotTerms terms = arm.terms();
    core::Vector6d sensed = f_e;
    sensed.head<3>() += drift.at(t);
    observer.update(t, sensed, true, s.dq, terms, applied);
    s.wrench_ext_base = sensed - observer.bias();
    EXPECT_EQ(ctrl.step(s, terms, ref), control::StopReason::kNone);
    if (t > 1.0) r.max_error_N = std::max(r.max_error_N, (observer.bias().head<3>() - drift.at(t)).norm());
    r.max_estimate_N = std::max(r.max_estimate_N, observer.bias().head<3>().norm());
    r.final_error_N = (observer.bias().head<3>() - drift.at(t)).norm();
    r.saturated = r.saturated || observer.saturated();
    applied = ctrl.output().tau_full_Nm;
    // The wall acts over the step the sensor will report next.
    const double depth = arm.terms().tcp_position_m.x() - wall_x;
    f_e.setZero();
    if (t >= contact_s && depth > 0.0) f_e[0] = -k_wall * depth;
    arm.step(applied, f_e, kDt);
  }
  return r;
}

}  // namespace

// The campaign's drift at its fastest, 0.25 N/s for 20 s (5 N), on a probe pressing 10 N. A type-2 loop
// follows the ramp without the steady lag of a first-order filter (0.25 N/s × T = 0.25 N); what is left is
// its transient where the ramp starts and stops, ≈ rate × T / e (measured 0.116 N), and 8 s after the end
// the 5 N is found to 10 mN.
TEST(WrenchBiasObserver, FollowsADriftingBiasUnderASteadyContact) {
  const BiasRun r = pressAgainstAWall({2.0, 22.0, Eigen::Vector3d(-0.15, 0.2, 0.0)}, 0.0, 30.0);
  RecordProperty("max_error_N", ::testing::PrintToString(r.max_error_N));
  EXPECT_LT(r.max_error_N, 0.15);
  EXPECT_LT(r.final_error_N, 0.01);
  EXPECT_FALSE(r.saturated);
}

// The same under the campaign's worst joint-speed noise (0.02 rad/s 1σ), which the model's wrench carries
// differenced (tens of newtons in a single sample): within 0.25 N still (measured 0.134 N), half the
// issue's 0.5 N.
TEST(WrenchBiasObserver, TheModelsNoiseIsAveragedAway) {
  const BiasRun r = pressAgainstAWall({2.0, 22.0, Eigen::Vector3d(-0.15, 0.2, 0.0)}, 0.02, 30.0);
  RecordProperty("max_error_N", ::testing::PrintToString(r.max_error_N));
  EXPECT_LT(r.max_error_N, 0.25);
  EXPECT_FALSE(r.saturated);
}

// A real contact is seen by both the sensor and the model: touching the wall (10 N within a few cycles) is
// not taken for a bias.
TEST(WrenchBiasObserver, ARealContactIsNoBias) {
  const BiasRun r = pressAgainstAWall({}, 0.0, 6.0, 2.0);
  RecordProperty("max_estimate_N", ::testing::PrintToString(r.max_estimate_N));
  EXPECT_LT(r.max_estimate_N, 0.05);
}

// A bias beyond max_force_N is not a drift: the estimate stops at the bound and says so.
TEST(WrenchBiasObserver, ABiasBeyondTheBoundIsHeldAndFlagged) {
  const BiasRun r = pressAgainstAWall({1.0, 11.0, Eigen::Vector3d(0.0, 1.5, 0.0)}, 0.0, 14.0);
  EXPECT_TRUE(r.saturated);
  EXPECT_NEAR(r.max_estimate_N, control::WrenchBiasParams{}.max_force_N, 1e-9);
}
