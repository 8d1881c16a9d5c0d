#include "sonopath/navigation/navigator.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <vector>

#include "sonopath/core/so3.hpp"
#include "sonopath/navigation/minimum_jerk.hpp"

using namespace sonopath;
using navigation::Mode;
using navigation::NavigationInput;
using navigation::Navigator;
using navigation::TrajectoryUpdate;

namespace {

constexpr double kDt = 1e-3;

// One cycle that navigation must accept; its output.
const navigation::NavigationOutput& advance(Navigator& nav, const NavigationInput& in,
                                            const TrajectoryUpdate* u) {
  EXPECT_EQ(nav.step(in, u), navigation::NavigationStatus::kOk) << "at " << in.time_s;
  return nav.output();
}

// A neck at rest: scan frame 0.6 m in front of the robot, a straight trajectory along its x-axis.
std::unique_ptr<TrajectoryUpdate> neckUpdate(double capture_s) {
  auto u = std::make_unique<TrajectoryUpdate>();
  u->capture_time_s = capture_s;
  u->frame_valid = u->path_valid = true;
  u->frame_origin_m = {0.6, 0.0, 0.3};
  u->frame_orientation = Eigen::AngleAxisd(-0.5 * M_PI, Eigen::Vector3d::UnitY());  // scan x up
  u->path_points = 100;
  for (int i = 0; i < 100; ++i) {
    u->path_position_m[i] = {0.01 + 0.06 * i / 99.0, 0.025, 0.0};
    u->path_orientation[i] = Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitX());
  }
  return u;
}

// The camera keeps seeing the same neck: the update is republished at 30 Hz, as perception would.
const TrajectoryUpdate* republish(TrajectoryUpdate& u, double t) {
  if (t < u.capture_time_s + 1.0 / 30.0) return nullptr;
  u.capture_time_s = t;
  return &u;
}

Eigen::Vector3d pathPoint(const TrajectoryUpdate& u, int i) {
  return u.frame_origin_m + u.frame_orientation * u.path_position_m[i];
}

// The straight test path's point at progress t_p (T = 30 s).
Eigen::Vector3d pathAtProgress(const TrajectoryUpdate& u, double progress_s) {
  return u.frame_origin_m +
         u.frame_orientation *
             (u.path_position_m[0] + (u.path_position_m[99] - u.path_position_m[0]) * (progress_s / 30.0));
}

NavigationInput at(double t, const Eigen::Vector3d& x,
                   const Eigen::Quaterniond& q = Eigen::Quaterniond::Identity(), double fz = 0.0) {
  NavigationInput in;
  in.time_s = t;
  in.probe_position_m = x;
  in.probe_orientation = q;
  for (int j = 0; j < core::kJoints; ++j) in.q[j] = 0.1 * j + t;
  in.fz_probe_N = fz;
  return in;
}

}  // namespace

TEST(Navigator, StartsWaitingWhereTheProbeIs) {
  Navigator nav({});
  const Eigen::Vector3d x(0.3, 0.1, 0.5);
  const auto& out = advance(nav, at(1.0, x, Eigen::Quaterniond::Identity(), 5.0), nullptr);
  EXPECT_EQ(out.mode, Mode::kWaiting);
  EXPECT_FALSE(out.trajectory_available);
  EXPECT_LT((out.desired.position_m - x).norm(), 1e-12);
  EXPECT_TRUE(out.desired.velocity.isZero(1e-9));
  EXPECT_EQ(out.q_dn, at(1.0, x).q);
  EXPECT_DOUBLE_EQ(out.a_h, 0.0);  // nobody in view
  EXPECT_DOUBLE_EQ(out.a_p, 0.0);  // no neck known
  EXPECT_DOUBLE_EQ(out.a_f, 1.0 - navigation::basis(5.0 / 12.5));
  EXPECT_DOUBLE_EQ(out.stiffness_scale, 1.0 - out.a_f);
}

// eqs. position_profile and velocity_profile toward a static trajectory, orientation by SLERP.
TEST(Navigator, RecoveryIsAMinimumJerkMoveWithSlerp) {
  Navigator nav({});
  const auto u = neckUpdate(0.0);
  const Eigen::Vector3d xi(0.25, 0.05, 0.4), xf = pathPoint(*u, 0);
  const Eigen::Quaterniond qi(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond qf = u->frame_orientation * u->path_orientation[0];
  const double angle = core::orientationError(qf, qi).norm();
  advance(nav, at(0.0, xi, qi), nullptr);
  double t = kDt;
  const auto& first =
      advance(nav, at(t, xi, qi), u.get());  // the probe stays where it is: recovery throughout
  ASSERT_EQ(first.mode, Mode::kRecovery);
  const double ti = t;
  EXPECT_LT((first.desired.position_m - xi).norm(), 1e-9);  // starts at x_i …
  EXPECT_LT(core::orientationError(first.desired.orientation, qi).norm(), 1e-9);
  for (t += kDt; t < ti + 9.0; t += kDt) {
    const auto& out = advance(nav, at(t, xi, qi), republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kRecovery) << t;
    const auto phase = navigation::minimumJerkPhase(t - ti, 8.0);
    // To 0.1 µm: the switch's blend picks up the O(h) error of differencing across the profile's jerk step.
    EXPECT_LT((out.desired.position_m - (xi + phase.phi * (xf - xi))).norm(), 1e-7) << t;
    EXPECT_LT((out.desired.velocity.head<3>() - phase.dphi * (xf - xi)).norm(), 1e-6) << t;
    EXPECT_LT((out.desired.acceleration.head<3>() - phase.ddphi * (xf - xi)).norm(), 1e-5) << t;
    EXPECT_NEAR(out.desired.orientation.norm(), 1.0, 1e-12);
    EXPECT_NEAR(core::orientationError(out.desired.orientation, qi).norm(), phase.phi * angle, 1e-7) << t;
  }
  const auto& end = nav.output();  // … and ends at x_f, at rest
  EXPECT_LT((end.desired.position_m - xf).norm(), 1e-8);
  EXPECT_LT(core::orientationError(end.desired.orientation, qf).norm(), 1e-8);
  EXPECT_TRUE(end.desired.velocity.isZero(1e-9));
  EXPECT_DOUBLE_EQ(end.progress_s, 0.0);  // no progress outside scanning
}

// table_mode's waiting mode fixes x_d on entering: when the camera stops mid-approach, the reference stops
// where it was (the approach's speed fades within the switch's blend) instead of jumping to the probe, which
// lags it.
TEST(Navigator, WaitingHoldsTheReferenceWhereItWas) {
  Navigator nav({});
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d x0(0.25, 0.05, 0.4);
  const Eigen::Vector3d lag(0.01, 0.0, -0.02);  // the probe behind its reference
  advance(nav, at(0.0, x0), u.get());
  double t = kDt;
  for (; t < 3.0; t += kDt)
    ASSERT_EQ(advance(nav, at(t, nav.output().desired.position_m + lag), republish(*u, t)).mode,
              Mode::kRecovery);
  // The camera stops: stale 0.5 s after the last capture.
  Eigen::Vector3d before = nav.output().desired.position_m;
  for (; nav.output().mode != Mode::kWaiting && t < 4.0; t += kDt) {
    before = nav.output().desired.position_m;
    advance(nav, at(t, before + lag), nullptr);
  }
  ASSERT_EQ(nav.output().mode, Mode::kWaiting);
  const Eigen::Vector3d entered = nav.output().desired.position_m;
  EXPECT_LT((entered - before).norm(), 1e-4);  // continuous
  for (const double end = t + 2.0; t < end; t += kDt) advance(nav, at(t, entered + lag), nullptr);
  const auto& held = nav.output().desired;
  EXPECT_LT((held.position_m - entered).norm(), 2e-3);          // the approach's speed faded …
  EXPECT_GT((held.position_m - (entered + lag)).norm(), 0.02);  // … not the lag taken
  EXPECT_TRUE(held.velocity.isZero(1e-9));
}

// Waiting long, beyond the paper: the pressing probe withdraws 5 cm along its beam after 3 s, and after 10 s
// goes back to where it started, each a minimum-jerk move from rest (x_d stays smooth); a probe that does not
// press is not withdrawn.
TEST(Navigator, WaitingLongWithdrawsThenParksWhereItStarted) {
  const navigation::NavigationParams p;
  const auto run = [&](double fz_N) {
    Navigator nav(p);
    auto u = neckUpdate(0.0);
    const Eigen::Vector3d start(0.25, 0.05, 0.4);
    const Eigen::Quaterniond q_start(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    advance(nav, at(0.0, start, q_start), u.get());
    double t = kDt;
    // Recovery to the path with an ideal arm (x = x_d), then the camera stops: waiting, pressing with fz_N.
    for (; t < 9.0; t += kDt) {
      const auto& d = nav.output().desired;
      advance(nav, at(t, d.position_m, d.orientation), republish(*u, t));
    }
    for (; nav.output().mode != Mode::kWaiting; t += kDt) {
      const auto& d = nav.output().desired;
      advance(nav, at(t, d.position_m, d.orientation, fz_N), nullptr);
    }
    const double entered_s = t;
    const core::Pose held{nav.output().desired.position_m, nav.output().desired.orientation};
    std::vector<std::pair<double, core::Pose>> samples;
    double max_acc = 0.0;
    for (; t < entered_s + 20.0; t += kDt) {
      const auto& out = advance(nav, at(t, held.position_m, held.orientation, fz_N), nullptr);
      EXPECT_EQ(out.mode, Mode::kWaiting);
      max_acc = std::max(max_acc, out.desired.acceleration.head<3>().norm());
      if (std::abs(t - entered_s - 2.9) < 0.5 * kDt || std::abs(t - entered_s - 9.9) < 0.5 * kDt ||
          std::abs(t - entered_s - 19.9) < 0.5 * kDt)
        samples.push_back({t - entered_s, {out.desired.position_m, out.desired.orientation}});
    }
    return std::make_tuple(held, samples, max_acc, start, q_start);
  };
  {
    const auto [held, samples, max_acc, start, q_start] = run(6.0);
    ASSERT_EQ(samples.size(), 3u);
    const Eigen::Vector3d beam = held.orientation * Eigen::Vector3d::UnitZ();
    EXPECT_LT((samples[0].second.position_m - held.position_m).norm(),
              2e-3);  // held for 3 s (the blend's end)
    EXPECT_LT((samples[1].second.position_m - (held.position_m - p.withdraw.distance_m * beam)).norm(), 2e-3);
    EXPECT_LT((samples[2].second.position_m - start).norm(), 1e-9);  // parked
    EXPECT_LT(core::orientationError(samples[2].second.orientation, q_start).norm(), 1e-9);
    // Minimum jerk: peak 5.77 d/T² for each move (0.072 and ≈ 0.03 m/s²), far below a step's 1/h.
    EXPECT_LT(max_acc, 0.2);
  }
  {
    const auto [held, samples, max_acc, start, q_start] = run(0.0);
    ASSERT_EQ(samples.size(), 3u);
    EXPECT_LT((samples[1].second.position_m - held.position_m).norm(), 1e-6);  // not pressing: held
    EXPECT_LT((samples[2].second.position_m - start).norm(), 1e-9);            // and parked all the same
  }
}

// An interrupted recovery starts afresh from where the probe is when it is triggered again.
TEST(Navigator, RecoveryRestartsFromTheProbeWhenRetriggered) {
  Navigator nav({});
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d x0(0.25, 0.05, 0.4), x1(0.3, -0.1, 0.45);
  advance(nav, at(0.0, x0), u.get());
  double t = kDt;
  for (; t < 3.0; t += kDt) ASSERT_EQ(advance(nav, at(t, x0), republish(*u, t)).mode, Mode::kRecovery);
  // The doctor takes the probe for 1 s and leaves it at x1.
  u->capture_time_s = t;
  u->hands = 1;
  u->hands_m[0] = x0;
  ASSERT_EQ(advance(nav, at(t, x0), u.get()).mode, Mode::kHumanGuided);
  for (t += kDt; t < 4.0; t += kDt) {
    const Eigen::Vector3d x = x0 + std::min(1.0, (t - 3.0) / 0.8) * (x1 - x0);  // carried by the hand
    u->hands_m[0] = x;
    ASSERT_EQ(advance(nav, at(t, x), republish(*u, t)).mode, Mode::kHumanGuided) << t;
  }
  u->capture_time_s = t;
  u->hands = 0;
  ASSERT_EQ(advance(nav, at(t, x1), u.get()).mode, Mode::kRecovery);
  const double t_retrigger = t;
  for (t += kDt; t < t_retrigger + 8.0 - 1e-9; t += kDt) {
    const auto& out = advance(nav, at(t, x1), republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kRecovery) << t;
    if (t > t_retrigger + 0.5) {  // after the switch's blend: the profile from x1
      const double phi = navigation::minimumJerkPhase(t - t_retrigger, 8.0).phi;
      ASSERT_LT((out.desired.position_m - (x1 + phi * (pathPoint(*u, 0) - x1))).norm(), 1e-8) << t;
    }
  }
}

TEST(Navigator, StiffnessFollowsEqUpdate) {
  Navigator nav({});
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d x = pathPoint(*u, 0);
  u->hands = 2;
  u->hands_m[0] = x + Eigen::Vector3d(0.0, 0.3, 0.0);
  u->hands_m[1] = x + Eigen::Vector3d(0.17, 0.0, 0.0);  // the nearer one counts
  const auto& out = advance(nav, at(0.0, x, Eigen::Quaterniond::Identity(), 10.0), u.get());
  EXPECT_NEAR(out.a_h, navigation::basis(0.17 / 0.2), 1e-12);
  EXPECT_NEAR(out.a_f, 1.0 - navigation::basis(10.0 / 12.5), 1e-12);
  EXPECT_NEAR(out.stiffness_scale, (1.0 - out.a_h) * (1.0 - out.a_f), 1e-15);
  EXPECT_GT(out.a_p, 0.9);  // on the trajectory's first point
}

// table_mode: q_dn follows q every cycle when guided, every 100 cycles in recovery, held otherwise.
TEST(Navigator, NullSpaceTargetPerMode) {
  Navigator nav({});
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d far(0.25, 0.05, 0.4);
  advance(nav, at(0.0, far), nullptr);  // waiting: held from entry
  EXPECT_EQ(advance(nav, at(0.5, far), nullptr).q_dn, at(0.0, far).q);
  u->capture_time_s = 1.0;
  const auto& entry = advance(nav, at(1.0, far), u.get());  // recovery
  ASSERT_EQ(entry.mode, Mode::kRecovery);
  EXPECT_EQ(entry.q_dn, at(1.0, far).q);
  double t = 1.0;
  for (int cycle = 1; cycle <= 250; ++cycle) {
    t += kDt;
    const auto& out = advance(nav, at(t, far), republish(*u, t));
    const double updated_at = 1.0 + kDt * (cycle / 100 * 100);
    EXPECT_LT((out.q_dn - at(updated_at, far).q).norm(), 1e-9) << cycle;
  }
  u->capture_time_s = t;
  u->hands = 1;
  u->hands_m[0] = far;
  for (int cycle = 0; cycle < 600; ++cycle) {
    t += kDt;
    const auto& out = advance(nav, at(t, far), cycle == 0 ? u.get() : republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kHumanGuided);
    EXPECT_EQ(out.q_dn, at(t, far).q);
    if (cycle > 500) {
      EXPECT_LT((out.desired.position_m - far).norm(), 1e-12);  // x_d = x once blended in
    }
  }
}

TEST(Navigator, BadInputChangesNothing) {
  Navigator nav({});
  const Eigen::Vector3d x(0.3, 0.1, 0.5);
  const auto before = advance(nav, at(1.0, x), nullptr);
  auto nan_input = at(1.001, x);
  nan_input.fz_probe_N = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nav.step(nan_input, nullptr), navigation::NavigationStatus::kNotFinite);
  EXPECT_EQ(nav.step(at(1.0, x), nullptr), navigation::NavigationStatus::kTimeNotIncreasing);
  EXPECT_LT((nav.output().desired.position_m - before.desired.position_m).norm(), 1e-15);

  auto u = neckUpdate(1.002);
  u->path_position_m[7].x() = std::numeric_limits<double>::infinity();
  ASSERT_EQ(nav.step(at(1.002, x), u.get()), navigation::NavigationStatus::kOk);
  const auto& out = nav.output();
  EXPECT_TRUE(out.update_rejected);
  EXPECT_FALSE(out.trajectory_available);

  auto good = neckUpdate(2.0), older = neckUpdate(1.5);
  EXPECT_TRUE(advance(nav, at(2.0, x), good.get()).trajectory_available);
  EXPECT_TRUE(advance(nav, at(2.001, x), older.get()).update_rejected);
}

// While scanning, the scan frame's motion and the progress along the path are fed forward in ẋ_d.
TEST(Navigator, FeedForwardOfAMovingNeck) {
  Navigator nav({});
  const Eigen::Vector3d v(0.02, -0.01, 0.0);  // the patient drifts at 2.2 cm/s
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d origin0 = u->frame_origin_m;
  double next_capture = 0.0;
  for (double t = 0.0; t < 6.0; t += kDt) {
    const TrajectoryUpdate* fresh = nullptr;
    if (t >= next_capture + 0.05) {  // 30 Hz, 50 ms latency
      u->capture_time_s = next_capture;
      u->frame_origin_m = origin0 + v * next_capture;
      fresh = u.get();
      next_capture += 1.0 / 30.0;
    }
    // The probe sits 2 cm above x_d(t_p), turned as the path is, in contact with 10 N: scanning.
    const Eigen::Vector3d on_path = origin0 + v * t + u->frame_orientation * u->path_position_m[0];
    const Eigen::Quaterniond turned = u->frame_orientation * u->path_orientation[0];
    const auto& out = advance(nav, at(t, on_path + Eigen::Vector3d(-0.02, 0, 0), turned, 10.0), fresh);
    if (t > 5.0) {
      ASSERT_EQ(out.mode, Mode::kScanning);
      const Eigen::Vector3d along = u->frame_orientation * Eigen::Vector3d(0.06 / 30.0, 0, 0);
      EXPECT_LT((out.desired.velocity.head<3>() - (v + along)).norm(), 2e-4) << t;
      EXPECT_LT(out.desired.acceleration.head<3>().norm(), 0.05) << t;
      EXPECT_LT(out.desired.velocity.tail<3>().norm(), 1e-6);
    }
  }
}

// Scanning on a still neck when perception suddenly reports the path 3 cm and 20° elsewhere (a path seen
// again after an occlusion): x_d follows, but never faster than the blend's rate bounds, and it gets there.
TEST(Navigator, LargePerceptionJumpsAreAbsorbedAtBoundedRates) {
  navigation::NavigationParams p;
  p.trajectory_source = navigation::TrajectorySource::kPerFrame;  // the path itself jumps
  p.path_smoothing_s = 0.0;  // the jump reaches the path at once: only the fade bounds the rates
  Navigator nav(p);
  auto u = neckUpdate(0.0);
  Eigen::Vector3d x = pathPoint(*u, 0);
  const Eigen::Quaterniond q0 = u->frame_orientation * u->path_orientation[0];
  double t = 0.0;
  for (; t < 3.0; t += kDt) {  // the probe sits on the path: scanning
    x = advance(nav, at(t, x, q0, 10.0), republish(*u, t))
            .desired.position_m;  // the probe tracks x_d exactly
  }
  ASSERT_EQ(nav.output().mode, Mode::kScanning);
  for (int i = 0; i < 100; ++i) {
    u->path_position_m[i] += Eigen::Vector3d(0.0, 0.0, 0.03);
    u->path_orientation[i] =
        Eigen::AngleAxisd(20.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * u->path_orientation[i];
  }
  double v_max = 0.0, w_max = 0.0;
  for (const double end = t + 3.0; t < end; t += kDt) {
    const auto& out =
        advance(nav, at(t, nav.output().desired.position_m, nav.output().desired.orientation, 10.0),
                republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kScanning) << t;
    v_max = std::max(v_max, out.desired.velocity.head<3>().norm());
    w_max = std::max(w_max, out.desired.velocity.tail<3>().norm());
  }
  EXPECT_LT(v_max, 1.1 * p.blend_max_speed_m_per_s + 0.003);  // plus the slow motion along the path
  EXPECT_LT(w_max, 1.1 * p.blend_max_turn_rate_rad_per_s);
  const Eigen::Vector3d target = pathAtProgress(*u, nav.output().progress_s);
  EXPECT_LT((nav.output().desired.position_m - target).norm(), 1e-3);  // arrived within 3 s
}

// Scanning, then the probe is carried away (a push, a patient leaning off) and left there: recovery starts
// from the probe, and x_d's sweep from the scanning reference to it fades at the mode switch's rates, but
// within T_rec. The bound on ‖ẋ_d‖ is the fade's peak plus the recovery's own (each 1.875 × its distance
// over its duration). Faded in 0.5 s, as every switch was, the 0.4-m carry swept x_d at 1.5 m/s.
class CarriedAway : public ::testing::TestWithParam<double> {};

TEST_P(CarriedAway, TheSweepBackIsPacedAndEndsWithinTheRecovery) {
  const double carried_m = GetParam();
  const double turned_rad = 1.0;
  navigation::NavigationParams p;
  Navigator nav(p);
  auto u = neckUpdate(0.0);
  Eigen::Vector3d x = pathPoint(*u, 0);
  const Eigen::Quaterniond q0 = u->frame_orientation * u->path_orientation[0];
  double t = 0.0;
  for (; t < 3.0; t += kDt) x = advance(nav, at(t, x, q0, 10.0), republish(*u, t)).desired.position_m;
  ASSERT_EQ(nav.output().mode, Mode::kScanning);
  const Eigen::Vector3d away = x + Eigen::Vector3d(carried_m, 0.0, 0.0);
  const Eigen::Quaterniond q_away = Eigen::AngleAxisd(turned_rad, Eigen::Vector3d::UnitZ()) * q0;
  double switched_s = -1.0;
  while (switched_s < 0.0) {
    if (advance(nav, at(t, away, q_away), republish(*u, t)).mode == Mode::kRecovery) switched_s = t;
    t += kDt;
    ASSERT_LT(t, 4.0);
  }
  double v_max = 0.0, w_max = 0.0;
  for (; t < switched_s + p.recovery_duration_s + 0.01; t += kDt) {  // the probe stays where it was left
    const auto& out = advance(nav, at(t, away, q_away), republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kRecovery) << t;
    v_max = std::max(v_max, out.desired.velocity.head<3>().norm());
    w_max = std::max(w_max, out.desired.velocity.tail<3>().norm());
  }
  constexpr double kPeak = 1.875;
  const double fade_s = std::clamp(std::max(kPeak * carried_m / p.mode_blend_max_speed_m_per_s,
                                            kPeak * turned_rad / p.mode_blend_max_turn_rate_rad_per_s),
                                   p.mode_blend_s, p.recovery_duration_s);
  EXPECT_LT(v_max, 1.1 * kPeak * carried_m * (1.0 / fade_s + 1.0 / p.recovery_duration_s));
  EXPECT_LT(w_max, 1.1 * kPeak * turned_rad * (1.0 / fade_s + 1.0 / p.recovery_duration_s));
  const Eigen::Vector3d target = pathAtProgress(*u, nav.output().progress_s);
  EXPECT_LT((nav.output().desired.position_m - target).norm(), 1e-3);  // back within T_rec
  EXPECT_LT(nav.output().desired.orientation.angularDistance(q0), 1e-3);
}

// 0.4 m: paced at the speed limit (3 s); 1.5 m: the limit would take 11 s, T_rec caps it at 8.
INSTANTIATE_TEST_SUITE_P(Navigator, CarriedAway, ::testing::Values(0.4, 1.5));

// The same jump 0.5 s before the end of the task: the end of the task (a switch of the raw reference)
// starts while the jump is being faded, and the fade keeps its bounded rates through it.
TEST(Navigator, AJumpBeingFadedKeepsItsRatesThroughTheEndOfTheTask) {
  navigation::NavigationParams p;
  p.trajectory_source = navigation::TrajectorySource::kPerFrame;
  p.path_smoothing_s = 0.0;
  Navigator nav(p);
  constexpr double kFirm_N = 15.0;  // firm contact keeps it scanning at the path's ends, where a_p falls
  auto u = neckUpdate(0.0);
  Eigen::Vector3d x = pathPoint(*u, 0);
  const Eigen::Quaterniond q0 = u->frame_orientation * u->path_orientation[0];
  double t = 0.0;
  for (; t < 3.0; t += kDt) x = advance(nav, at(t, x, q0, kFirm_N), republish(*u, t)).desired.position_m;
  ASSERT_EQ(nav.output().mode, Mode::kScanning);
  while (nav.output().progress_s < p.task_duration_s - 0.5) {
    advance(nav, at(t, nav.output().desired.position_m, nav.output().desired.orientation, kFirm_N),
            republish(*u, t));
    t += kDt;
  }
  for (int i = 0; i < 100; ++i)
    u->path_orientation[i] =
        Eigen::AngleAxisd(35.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()) * u->path_orientation[i];
  double w_max = 0.0;
  for (const double end = t + 5.0; t < end; t += kDt) {
    const auto& out =
        advance(nav, at(t, nav.output().desired.position_m, nav.output().desired.orientation, kFirm_N),
                republish(*u, t));
    ASSERT_EQ(out.mode, Mode::kScanning) << t;
    w_max = std::max(w_max, out.desired.velocity.tail<3>().norm());
  }
  ASSERT_TRUE(nav.output().progress_complete);
  EXPECT_LT(w_max, 1.1 * p.blend_max_turn_rate_rad_per_s);
  const Eigen::Quaterniond last = u->frame_orientation * u->path_orientation[99];
  EXPECT_LT(nav.output().desired.orientation.angularDistance(last), 1e-3);  // arrived, and held
}

// A path whose probe orientation turns 0.5 rad along its length, no jump: the end of the task holds the
// last pose without a spike in ω_d (a re-fit sampled across t_p's clamp read the stop of the path's own
// turning as an angular acceleration: 0.56 rad/s, 33 times the scanning rate).
TEST(Navigator, TheEndOfTheTaskAddsNoTurnRate) {
  navigation::NavigationParams p;
  p.trajectory_source = navigation::TrajectorySource::kPerFrame;
  p.path_smoothing_s = 0.0;
  Navigator nav(p);
  auto u = neckUpdate(0.0);
  for (int i = 0; i < 100; ++i)
    u->path_orientation[i] =
        Eigen::AngleAxisd(0.5 * i / 99.0, Eigen::Vector3d::UnitZ()) * u->path_orientation[i];
  Eigen::Vector3d x = pathPoint(*u, 0);
  Eigen::Quaterniond q = u->frame_orientation * u->path_orientation[0];
  double w_scanning = 0.0, w_after = 0.0;
  for (double t = 0.0; t < 40.0; t += kDt) {
    const auto& out = advance(nav, at(t, x, q, 15.0), republish(*u, t));  // firm contact: scanning to the end
    x = out.desired.position_m, q = out.desired.orientation;
    const double w = out.desired.velocity.tail<3>().norm();
    if (out.progress_complete)
      w_after = std::max(w_after, w);
    else if (t > 5.0)
      w_scanning = std::max(w_scanning, w);
  }
  ASSERT_TRUE(nav.output().progress_complete);
  EXPECT_GT(w_scanning, 0.01);  // the path does turn
  EXPECT_LT(w_after, 1.05 * w_scanning) << w_scanning;
}

// The path's poses are smoothed across updates: one outlier frame moves the reference by a fraction of its
// error, not all of it.
TEST(Navigator, PathSmoothingAttenuatesAnOutlierFrame) {
  navigation::NavigationParams p;
  p.trajectory_source = navigation::TrajectorySource::kPerFrame;  // (a pre-scan path ignores it altogether)
  Navigator nav(p);
  auto u = neckUpdate(0.0);
  const Eigen::Vector3d x = pathPoint(*u, 0);
  const Eigen::Quaterniond q0 = u->frame_orientation * u->path_orientation[0];
  double t = 0.0;
  for (; t < 3.0; t += kDt) advance(nav, at(t, x, q0, 10.0), republish(*u, t));
  ASSERT_EQ(nav.output().mode, Mode::kScanning);
  auto outlier = std::make_unique<TrajectoryUpdate>(*u);
  outlier->capture_time_s = t;
  for (int i = 0; i < 100; ++i) outlier->path_position_m[i] += Eigen::Vector3d(0.0, 0.0, 0.02);
  const Eigen::Vector3d before = nav.output().desired.position_m;
  advance(nav, at(t, x, q0, 10.0), outlier.get());
  u->capture_time_s = t;
  double moved = 0.0;
  for (const double end = t + 1.0; (t += kDt) < end;) {
    advance(nav, at(t, x, q0, 10.0), republish(*u, t));
    moved = std::max(moved, (nav.output().desired.position_m - before).norm());
  }
  EXPECT_LT(moved,
            0.2 * 0.02);  // α = 1 − e^(−1/30/0.6) ≈ 5 % of the outlier's 2 cm, plus the path's own motion
}

// The paper's pre-scan trajectory: the patient's first path is kept and carried with the scan frame, where
// sonopath's own follows each update's; a gap in the scan frames forgets it.
TEST(Navigator, PrescanKeepsThePatientsFirstPathUntilAGap) {
  for (const auto source :
       {navigation::TrajectorySource::kPerFrame, navigation::TrajectorySource::kPrescan}) {
    navigation::NavigationParams p;
    p.trajectory_source = source;
    Navigator nav(p);
    auto u = neckUpdate(0.0);
    const Eigen::Vector3d x = pathPoint(*u, 0);
    const Eigen::Quaterniond q0 = u->frame_orientation * u->path_orientation[0];
    const auto depthInFrame = [&] {  // x_d's scan-frame z: how deep under the first path it lies
      return (u->frame_orientation.inverse() * (nav.output().desired.position_m - u->frame_origin_m)).z();
    };
    double t = 0.0;
    for (; t < 3.0; t += kDt) advance(nav, at(t, x, q0, 10.0), republish(*u, t));
    ASSERT_EQ(nav.output().mode, Mode::kScanning);
    EXPECT_NEAR(depthInFrame(), 0.0, 1e-3);
    // Perception now sees the path 2 cm further along z.
    for (int i = 0; i < 100; ++i) u->path_position_m[i].z() += 0.02;
    for (const double end = t + 3.0; t < end; t += kDt) advance(nav, at(t, x, q0, 10.0), republish(*u, t));
    const bool prescan = source == navigation::TrajectorySource::kPrescan;
    EXPECT_NEAR(depthInFrame(), prescan ? 0.0 : 0.02, 2e-3) << (prescan ? "prescan" : "per_frame");
    // A second without scan frames, then the same updates: the pre-scan path is taken anew.
    t += 1.0;
    for (const double end = t + 3.0; t < end; t += kDt) advance(nav, at(t, x, q0, 10.0), republish(*u, t));
    EXPECT_NEAR(depthInFrame(), 0.02, 2e-3) << (prescan ? "prescan" : "per_frame");
  }
}
