#include "sonopath/sim/closed_loop_scenario.hpp"

#include <cmath>

#include "motion_profiles.hpp"

#include "sonopath/sim/recording_scenario.hpp"

namespace sonopath::sim {

namespace {

using detail::bump;
using detail::kDeg;
using detail::ramp;

const Eigen::Vector3d kHandRest = PeoplePose{}.doctor_hand_m;
// A head turn takes 3 s each way (peak 0.4 rad/s for 35°): the scan frame turns with the head, and the probe,
// orbiting the neck with it, needs elbow and wrist speeds near the Panda's at twice that pace (a 1.5 s turn
// tripped the joint-velocity guard, docs/experiments/2026-12-19-closing-the-loop.md).
constexpr double kTurn_s = 3.0;

std::vector<ClosedLoopScenario> all() {
  std::vector<ClosedLoopScenario> out;
  {
    // The paper's section "Experiment", figure fig_task2_result.
    ClosedLoopScenario s;
    s.name = "carotid_restless";
    s.description =
        "the paper's experiment: patient seated at 9 s, approach, scanning, a sneeze, two pushes 35-45 s, a "
        "forward tilt, probe taken away 51-59 s, head turn at 68 s, gel 79-95 s, a dodge, a body shift";
    s.duration_s = 146.0;
    s.patient_arrives_s = 9.0;
    s.sneezes = {{27.0}};
    s.pushes = {{{35.0, 36.5}, 16.0}, {{41.0, 42.5}, 16.0}};
    s.tilts = {{{45.5, 48.5}, 10.0 * kDeg}};
    s.grabs = {{49.8, 51.0, 59.0, 61.0, Eigen::Vector3d(0.06, -0.12, 0.05)},
               {77.8, 79.0, 95.0, 97.0, Eigen::Vector3d(0.05, -0.10, -0.02)}};
    s.head_turns = {{{68.0, 76.0}, 35.0 * kDeg}, {{128.0, 135.0}, 20.0 * kDeg}};
    s.dodges = {{{104.0, 107.5}, Eigen::Vector3d(0.0, 0.07, 0.0)}};
    s.moves = {{{112.0, 114.0}, Eigen::Vector3d(0.01, 0.02, 0.0)}};
    // The paper's task2_snapshots: (a) approach, (b) retreat during a push, (c) probe taken away, (d) head
    // turned, (e) gel, (f) scanning.
    s.snapshot_times_s = {12.0, 35.8, 55.0, 70.0, 87.0, 135.0};
    out.push_back(s);
  }
  {
    ClosedLoopScenario s;
    s.name = "approach_only";
    s.description = "patient seated at 1 s; the probe approaches, makes contact and scans";
    s.duration_s = 25.0;
    s.patient_arrives_s = 1.0;
    s.snapshot_times_s = {4.0, 8.0, 20.0};
    out.push_back(s);
  }
  {
    // What the controller does by itself (a fault's hold, its drift) shows only against a neck that does not
    // move: a phantom on the chair.
    ClosedLoopScenario s;
    s.name = "phantom";
    s.description =
        "a neck phantom placed at 1 s that never moves (no breathing, no sway); approach and scan";
    s.duration_s = 25.0;
    s.patient_arrives_s = 1.0;
    s.sway_m = 0.0;
    s.breathes = false;
    s.snapshot_times_s = {4.0, 8.0, 20.0};
    out.push_back(s);
  }
  {
    ClosedLoopScenario s;
    s.name = "head_turn";
    s.description = "scanning while the head turns 35 deg left at 18 s and 25 deg right at 27 s";
    s.duration_s = 36.0;
    s.patient_arrives_s = 1.0;
    s.head_turns = {{{18.0, 25.0}, 35.0 * kDeg}, {{27.0, 34.0}, -25.0 * kDeg}};
    s.snapshot_times_s = {15.0, 22.5, 30.0};
    out.push_back(s);
  }
  {
    ClosedLoopScenario s;
    s.name = "doctor_grab";
    s.description = "the doctor takes the probe away at 18 s, holds it, lets go at 24 s";
    s.duration_s = 34.0;
    s.patient_arrives_s = 1.0;
    s.grabs = {{16.8, 18.0, 24.0, 26.0, Eigen::Vector3d(0.06, -0.12, 0.05)}};
    s.snapshot_times_s = {15.0, 21.0, 32.0};
    out.push_back(s);
  }
  {
    // Where the stiffness changes fastest: every grab drops K_d to 0 and every release brings it back, five
    // times in 25 s (the energy tank's comparison, docs/control.md).
    ClosedLoopScenario s;
    s.name = "grab_release";
    s.description = "the doctor takes the probe and lets go five times, every 5 s from 12 s, 2 s each";
    s.duration_s = 60.0;  // the scan completes after the last release
    s.patient_arrives_s = 1.0;
    const Eigen::Vector3d carries[] = {{0.04, -0.06, 0.03},
                                       {0.02, -0.08, -0.02},
                                       {0.05, -0.04, 0.04},
                                       {0.03, -0.07, 0.0},
                                       {0.04, -0.05, -0.03}};
    for (int i = 0; i < 5; ++i) {
      const double t = 12.0 + 5.0 * i;
      s.grabs.push_back({t - 0.6, t, t + 2.0, t + 3.0, carries[i]});
    }
    s.snapshot_times_s = {11.0, 13.5, 50.0};
    out.push_back(s);
  }
  {
    ClosedLoopScenario s;
    s.name = "contact_loss";
    s.description = "the patient dodges 7 cm away at 18 s, then pushes the probe back at 28 s";
    s.duration_s = 38.0;
    s.patient_arrives_s = 1.0;
    s.dodges = {{{18.0, 21.5}, Eigen::Vector3d(0.0, 0.07, 0.0)}};
    s.pushes = {{{28.0, 29.5}, 16.0}};
    s.snapshot_times_s = {15.0, 19.0, 28.8};
    out.push_back(s);
  }
  return out;
}

}  // namespace

ClosedLoopScenario closedLoopScenarioByName(const std::string& name) {
  return detail::byName(all(), name);
}

std::vector<std::string> closedLoopScenarioNames() {
  return detail::namesOf(all());
}

ClosedLoopScript::ClosedLoopScript(ClosedLoopScenario scenario)
    : s_(std::move(scenario)), push_reaches_(s_.pushes.size()) {}

bool ClosedLoopScript::probeWithinPatientsReach(const ScanWorld& world) {
  if (world.truth().contact.touching) return true;
  const NeckSurface neck = world.scene().neckSurface();
  const Eigen::Vector3d tip = world.truth().tcp.translation();
  return neck.withinHeight(tip) && neck.distance(tip) <= kPushReach_m;
}

void ClosedLoopScript::at(double t, const ScanWorld& world, PeoplePose& p, ProbeDisturbance& d) {
  p = s_.breathes ? breathing(t) : PeoplePose{};
  p.patient_present = t >= s_.patient_arrives_s;
  p.patient_offset_m.y() +=
      s_.sway_m * std::sin(2.0 * M_PI * t / s_.sway_period_s);  // a restless patient sways
  for (const auto& h : s_.head_turns)
    p.head_yaw_rad += h.yaw_rad * (ramp(t, h.when.start_s, h.when.start_s + kTurn_s) -
                                   ramp(t, h.when.end_s - kTurn_s, h.when.end_s));
  for (const auto& tl : s_.tilts) p.neck_tilt_rad += tl.forward_rad * bump(t, tl.when.start_s, tl.when.end_s);
  for (const auto& sn : s_.sneezes) {
    p.neck_tilt_rad += 6.0 * kDeg * bump(t, sn.at_s, sn.end_s());
    p.lean_forward_rad += 1.5 * kDeg * bump(t, sn.at_s, sn.end_s());
  }
  for (const auto& dg : s_.dodges)  // away in a flash, back at a patient's pace
    p.patient_offset_m += dg.shift_m * (ramp(t, dg.when.start_s, dg.when.start_s + 0.25) -
                                        ramp(t, dg.when.end_s - 1.5, dg.when.end_s));
  for (const auto& mv : s_.moves) p.patient_offset_m += mv.shift_m * ramp(t, mv.when.start_s, mv.when.end_s);

  d = ProbeDisturbance{};
  const Eigen::Vector3d beam = world.truth().tcp.linear().col(2);
  for (std::size_t i = 0; i < s_.pushes.size(); ++i) {
    const Push& pu = s_.pushes[i];
    if (t < pu.when.start_s || t >= pu.when.end_s) continue;
    if (!push_reaches_[i]) push_reaches_[i] = probeWithinPatientsReach(world);
    if (*push_reaches_[i]) d.push_N -= pu.peak_N * bump(t, pu.when.start_s, pu.when.end_s) * beam;
  }

  p.doctor_hand_m = kHandRest;
  for (int i = 0; i < static_cast<int>(s_.grabs.size()); ++i) {
    const Grab& g = s_.grabs[static_cast<std::size_t>(i)];
    if (t < g.approach_s || t >= g.gone_s) continue;
    if (t < g.grab_s) {  // reaching for the probe where it is now
      if (grab_index_ != i) grab_index_ = i, approach_from_ = kHandRest;
      p.doctor_hand_m =
          approach_from_ + ramp(t, g.approach_s, g.grab_s) * (world.gripPoint() - approach_from_);
    } else if (t < g.release_s) {
      if (!grabbed_) {
        grabbed_ = true;
        grip_at_grab_ = world.gripPoint();
        attitude_at_grab_ = Eigen::Quaterniond(world.truth().tcp.linear());
      }
      const double carry = ramp(t, g.grab_s, g.grab_s + 2.0);
      // Applying gel: the hand holds the probe away from the neck, moving it a little, and lets go there.
      const Eigen::Vector3d wiggle =
          0.01 * std::sin(2.0 * M_PI * (t - g.grab_s) / 1.5) * Eigen::Vector3d::UnitZ();
      hand_at_release_ = grip_at_grab_ + carry * (g.carry_m + wiggle);
      p.doctor_hand_m = hand_at_release_;
      d.grabbed = true;
      d.grip_target_m = hand_at_release_;
      d.grip_attitude = attitude_at_grab_;
    } else {  // let go: the hand withdraws
      grabbed_ = false;
      p.doctor_hand_m = hand_at_release_ + ramp(t, g.release_s, g.gone_s) * (kHandRest - hand_at_release_);
    }
  }
}

}  // namespace sonopath::sim
