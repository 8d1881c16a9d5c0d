// Replays the paper's section "Experiment" as signal sequences through Navigator (table-driven): the mode
// sequence must match the narrative, and x_d, ẋ_d stay continuous across every switch.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "clinic_world.hpp"
#include "sonopath/navigation/minimum_jerk.hpp"

using namespace sonopath;
using navigation::Mode;
using testsupport::ClinicScript;
using testsupport::ClinicWorld;

namespace {

bool within(double t, double a, double b) {
  return t >= a && t < b;
}

// A hand that takes the probe at t0, carries it `away_m` away from the neck (base −x) in 2 s, lets go at t1.
std::optional<Eigen::Vector3d> carried(double t, double t0, double t1, double away_m) {
  if (!within(t, t0, t1)) return std::nullopt;
  return Eigen::Vector3d(-away_m * navigation::minimumJerkPhase(t - t0, 2.0).phi, 0, 0);
}

struct Case {
  std::string name;
  ClinicScript script;
  std::vector<Mode> expected;
};

std::string names(const std::vector<Mode>& modes) {
  std::string s;
  for (Mode m : modes) s += std::string(s.empty() ? "" : " → ") + navigation::modeName(m);
  return s;
}

std::vector<Case> cases() {
  using M = Mode;
  std::vector<Case> c;

  // The whole experiment (section "Experiment", figure fig_task2_result): camera from 10 s; recovery, then
  // scanning; two pushes at 35–45 s; the probe taken away by hand 51–59 s; a head turn at 68 s; the doctor
  // holds the probe for gel 79–95 s; scanning again.
  ClinicScript full;
  full.duration_s = 125.0;
  full.camera_on = [](double t) { return t >= 10.0; };
  full.push_speed_m_per_s = [](double t) {
    return within(t, 35.0, 36.5) || within(t, 41.0, 42.5) ? 0.05 : 0.0;
  };
  full.hand_carries_probe_by = [](double t) {
    return t < 70.0 ? carried(t, 51.0, 59.0, 0.20) : carried(t, 79.0, 95.0, 0.10);
  };
  full.head_angle_rad = [](double t) {
    return 40.0 * std::numbers::pi / 180.0 * navigation::minimumJerkPhase(t - 68.0, 1.5).phi;
  };
  c.push_back(
      {"experiment_timeline",
       full,
       {M::kWaiting, M::kRecovery, M::kScanning, M::kRecovery, M::kScanning, M::kRecovery, M::kScanning,
        M::kHumanGuided, M::kRecovery, M::kScanning, M::kHumanGuided, M::kRecovery, M::kScanning}});

  // A hand approaches the probe while scanning: guided once it is within 0.159 m (a_h ≥ 0.8), and back when
  // it withdraws without having moved the probe.
  ClinicScript hand;
  hand.duration_s = 30.0;
  hand.free_hand_at = [](double t) -> std::optional<Eigen::Vector3d> {
    if (!within(t, 15.0, 25.0)) return std::nullopt;
    const double d = t < 20.0 ? 0.5 - 0.08 * (t - 15.0) : 0.1 + 0.08 * (t - 20.0);  // 0.5 → 0.1 → 0.5 m
    return ClinicWorld::pathPoint({}, t, 0.0) + Eigen::Vector3d(-d, 0, 0);
  };
  c.push_back(
      {"hand_approaches", hand, {M::kWaiting, M::kRecovery, M::kScanning, M::kHumanGuided, M::kScanning}});

  // The patient dodges: 10 cm back in 0.25 s, faster than the camera (30 Hz, 50 ms latency) lets the
  // reference follow. Contact is lost, recovery toward the moved trajectory, scanning again.
  ClinicScript loss;
  loss.duration_s = 30.0;
  loss.neck_shift_m = [](double t) {
    return Eigen::Vector3d(0.10 * navigation::minimumJerkPhase(t - 18.0, 0.25).phi, 0, 0);
  };
  c.push_back({"contact_lost", loss, {M::kWaiting, M::kRecovery, M::kScanning, M::kRecovery, M::kScanning}});

  // A push: firm contact (a_f > a_ft) keeps scanning while the probe is displaced; recovery after it.
  ClinicScript push;
  push.duration_s = 30.0;
  push.push_speed_m_per_s = [](double t) { return within(t, 18.0, 19.5) ? 0.05 : 0.0; };
  c.push_back({"push", push, {M::kWaiting, M::kRecovery, M::kScanning, M::kRecovery, M::kScanning}});

  // A 40° head turn in 1.5 s: the trajectory turns with the head and the scan goes on.
  ClinicScript turn;
  turn.duration_s = 30.0;
  turn.head_angle_rad = [](double t) {
    return 40.0 * std::numbers::pi / 180.0 * navigation::minimumJerkPhase(t - 18.0, 1.5).phi;
  };
  c.push_back({"head_turn", turn, {M::kWaiting, M::kRecovery, M::kScanning}});

  ClinicScript blind;
  blind.duration_s = 30.0;
  blind.camera_on = [](double t) { return !within(t, 18.0, 20.0); };
  // The camera stops: waiting (holding the probe where it is, on the neck) once the reference is stale;
  // scanning again as soon as it returns, since the probe never left the trajectory.
  c.push_back({"camera_lost", blind, {M::kWaiting, M::kRecovery, M::kScanning, M::kWaiting, M::kScanning}});
  return c;
}

void PrintTo(const Case& c, std::ostream* os) {
  *os << c.name;
}

class Narrative : public ::testing::TestWithParam<Case> {};

TEST_P(Narrative, ModeSequenceAndContinuity) {
  const Case& c = GetParam();
  ClinicWorld world;
  const auto records = world.run(c.script);
  EXPECT_EQ(names(testsupport::modeSequence(records)), names(c.expected));

  // Continuity everywhere, switches included: per 1 ms cycle x_d jumps by less than 1 µm and ẋ_d by less than
  // 1 mm/s beyond what their own derivatives explain (a hard switch would jump by centimetres). Human-guided
  // cycles are left out: there x_d = x by definition, at rest (eq_desired2), so it moves without a velocity.
  const auto cont = testsupport::continuity(records, Mode::kHumanGuided);
  EXPECT_LT(cont.max_jump_m, 1e-6) << "at " << cont.max_jump_t << " s";
  EXPECT_LT(cont.max_velocity_jump_m_per_s, 1e-3) << "at " << cont.max_velocity_jump_t << " s";
  EXPECT_LT(cont.max_speed_m_per_s, 1.5);  // twice the dodge's peak speed and acceleration: no spikes
  EXPECT_LT(cont.max_accel_m_per_s2, 20.0);

  // t_p advances only in scanning (alg_1 line eq_tp): it equals the time spent scanning.
  double scanning_s = 0.0;
  for (std::size_t k = 1; k < records.size(); ++k)
    if (records[k - 1].out.mode == Mode::kScanning) scanning_s += ClinicWorld::kDt;
  EXPECT_NEAR(records.back().out.progress_s, std::min(scanning_s, 30.0), 0.01);
}

INSTANTIATE_TEST_SUITE_P(Experiment, Narrative, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.name; });

// The experiment's figures while scanning: a_p ≈ 1, contact force ≈ 10 N with a_f ≤ 0.3, error ≤ 0.04 m, and
// the stiffness collapses within a camera frame (+ latency) of the doctor's grab.
TEST(Narrative, ScanningFiguresAndGuidedLatency) {
  const Case c = cases().front();
  ClinicWorld world;
  const auto records = world.run(c.script);
  double max_af = 0, max_err = 0, min_ap = 1, scanning_since = 0, worst_t = 0;
  for (const auto& r : records) {
    // Settled scanning: a second after the switch (which happens at ‖x̃‖ ≈ ε) or after a push.
    if (r.out.mode != Mode::kScanning || r.fz_N > 15.0) scanning_since = r.t;
    if (r.t - scanning_since < 1.0) continue;
    max_af = std::max(max_af, r.out.a_f);
    if (r.out.tracking_error_m > max_err) max_err = r.out.tracking_error_m, worst_t = r.t;  // ‖x − x_d‖
    min_ap = std::min(min_ap, r.out.a_p);
  }
  EXPECT_LE(max_af, 0.3);
  EXPECT_LE(max_err, 0.04) << "at " << worst_t << " s";
  EXPECT_GT(min_ap, 0.9);
  double grab_latency = -1;
  for (const auto& r : records)
    if (r.t >= 51.0 && r.out.stiffness_scale < 0.05) {
      grab_latency = r.t - 51.0;
      break;
    }
  EXPECT_GE(grab_latency, 0.0);
  EXPECT_LE(grab_latency, 0.1);
  EXPECT_TRUE(records.back().out.progress_complete);
}

}  // namespace
