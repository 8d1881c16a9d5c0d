#include "sonopath/control/energy_tank.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

using namespace sonopath;
using control::EnergyTank;
using control::EnergyTankParams;
using control::TankDemand;

namespace {

EnergyTankParams holding(double initial_J, double min_J = 0.05, double max_J = 2.0) {
  EnergyTankParams p;
  p.initial_J = initial_J, p.min_J = min_J, p.max_J = max_J;
  return p;
}

TankDemand spring(double spring_J, double kinetic_J = 0.0, double port_work_J = 0.0) {
  TankDemand d;
  d.spring_J = spring_J;
  d.kinetic_J = kinetic_J;
  d.port_work_J = port_work_J;
  return d;
}

}  // namespace

TEST(EnergyTank, AnAffordableStiffnessIsTakenWholeAndPaidFor) {
  EnergyTank tank(EnergyTankParams{});
  EXPECT_DOUBLE_EQ(tank.admit(1.0, spring(0.1), 1e-3), 1.0);  // K_d 0 → K_g: the spring's whole 0.1 J
  EXPECT_FALSE(tank.limited());
  EXPECT_NEAR(tank.energy_J(), 0.9, 1e-12);
  EXPECT_NEAR(tank.injected_W(), 100.0, 1e-9);
}

TEST(EnergyTank, AStiffnessTheTankCannotPayForRisesAsItRefills) {
  const EnergyTankParams p = holding(0.5);
  EnergyTank tank(p);
  // Released 9 cm from x_d: ½ K_g x̃² = 2.55 J at K_g = 630 N/m; the tank holds 0.45 J above its floor.
  // Moving at first (0.1 J of ½ x̃̇ᵀ M_d x̃̇), then at rest with nothing pushing: the damping took 0.1 J.
  const double s = tank.admit(1.0, spring(2.55, 0.1), 1e-3);
  EXPECT_TRUE(tank.limited());
  EXPECT_NEAR(s, 0.45 / 2.55, 1e-12);
  EXPECT_NEAR(tank.energy_J(), p.min_J, 1e-12);
  EXPECT_NEAR(tank.admit(1.0, spring(2.55), 1e-3), s + 0.1 / 2.55, 1e-12);
  EXPECT_NEAR(tank.lost_W(), 100.0, 1e-9);
  EXPECT_NEAR(tank.energy_J(), p.min_J, 1e-12);
  EXPECT_DOUBLE_EQ(tank.deficit_J(), 0.0);
}

TEST(EnergyTank, ASofterSpringReturnsItsEnergyUpToTheBound) {
  EnergyTank tank(holding(2.0));
  tank.admit(1.0, spring(0.4), 1e-3);            // 0.4 J paid
  tank.admit(1.0, spring(0.4, 0.0, 0.3), 1e-3);  // the port's 0.3 J, lost by H: 1.9 J
  EXPECT_NEAR(tank.energy_J(), 1.9, 1e-12);
  EXPECT_DOUBLE_EQ(tank.admit(0.5, spring(0.4), 1e-3), 0.5);  // 0.2 J back; only 0.1 J fits
  EXPECT_NEAR(tank.energy_J(), 2.0, 1e-12);
  tank.admit(0.5, spring(0.4, 0.0, 0.05), 1e-3);  // the port put in 0.05 J that H did not keep
  EXPECT_NEAR(tank.energy_J(), 2.0, 1e-12);       // full: not kept
}

// What H gains beyond the port's work — the reference pulling against the contact force, anything the
// plant does that the law did not — costs energy; with the tank at its floor it is paid by softening the
// stretched spring, never from nothing.
TEST(EnergyTank, WhatTheStorageGainsIsPaidFromTheSpringWhenTheTankIsAtItsFloor) {
  const EnergyTankParams p = holding(0.06);
  EnergyTank tank(p);
  ASSERT_DOUBLE_EQ(tank.admit(1.0, spring(0.005), 1e-3), 1.0);
  // H = 0.005 J; now the spring holds 0.3 J at s = 1 after the port did 0.293 J: H gained 2 mJ beyond it,
  // and the tank holds 5 mJ above its floor.
  EXPECT_DOUBLE_EQ(tank.admit(1.0, spring(0.3, 0.0, 0.293), 1e-3), 1.0);
  EXPECT_NEAR(tank.energy_J(), p.min_J + 0.003, 1e-12);
  // 6 mJ more against 3 mJ left: soften by 3 mJ / 0.3 J.
  EXPECT_NEAR(tank.admit(1.0, spring(0.3, 0.0, -0.006), 1e-3), 1.0 - 0.003 / 0.3, 1e-12);
  EXPECT_TRUE(tank.limited());
  EXPECT_NEAR(tank.energy_J(), p.min_J, 1e-12);
  EXPECT_DOUBLE_EQ(tank.deficit_J(), 0.0);
}

TEST(EnergyTank, WhatEvenNoStiffnessCannotPayIsADeficit) {
  const EnergyTankParams p = holding(0.06);
  EnergyTank tank(p);
  tank.admit(1.0, spring(0.0), 1e-3);
  // H gained 20 mJ of motion that no port paid for, with no spring to soften.
  EXPECT_DOUBLE_EQ(tank.admit(1.0, spring(0.0, 0.02), 1e-3), 1.0);  // not lowered for nothing
  EXPECT_NEAR(tank.deficit_J(), 0.01, 1e-12);
  EXPECT_NEAR(tank.energy_J(), p.min_J, 1e-12);
}

TEST(EnergyTank, DisabledItNeverLimitsButKeepsTheLedger) {
  EnergyTankParams p;
  p.enabled = false;
  EnergyTank tank(p);
  EXPECT_DOUBLE_EQ(tank.admit(1.0, spring(2.55), 1e-3), 1.0);
  EXPECT_FALSE(tank.limited());
  EXPECT_NEAR(tank.deficit_J(), 2.55 - (p.initial_J - p.min_J), 1e-12);
  EXPECT_NEAR(tank.energy_J(), p.min_J, 1e-12);
}

// After a stop the law restarts: the spring is paid from K_d = 0 again, and the motion found then is taken
// as given (the passive stop law, not the tank, handled the energy in between).
TEST(EnergyTank, AReleaseStartsTheSpringFromZero) {
  EnergyTank tank(EnergyTankParams{});
  tank.admit(1.0, spring(0.1), 1e-3);
  tank.release();  // a stop: the law is off
  tank.admit(1.0, spring(0.1, 0.3), 1e-3);
  EXPECT_NEAR(tank.energy_J(), 0.8, 1e-12);
}

// ---- The unified impedance model with the tank: M_d x̃̈ + C_d x̃̇ + K_d(t) x̃ = f_e (unifiedModel), in
// three translational dimensions, against skin (a stiffening spring and damper that never pulls), a doctor's
// hand (a grip spring and damper dragged along a path) and a patient's push (a force bump), with K_d(t) =
// (1 − a_h)(1 − a_f) K_g through the tank. The reference follows a moving scan point, and the probe while
// it is held, as navigation does.

namespace {

using Eigen::Vector3d;

constexpr double kMd_kg = 3.0, kKg_N_per_m = 630.0, kCfloor_Ns_per_m = 20.0;
constexpr double kDt_s = 2e-5;

struct Hold {
  double grab_s, release_s;
  Vector3d carry_m;
  bool reference_follows = true;  // navigation's guided mode: x_d follows the held probe
};
struct Bump {
  double start_s, end_s, peak_N;
  bool abrupt_end = false;  // the hand lets go at its peak (else a smooth bump)
};
struct Script {
  double duration_s = 0;
  std::vector<Hold> holds;
  std::vector<Bump> pushes;
  std::vector<double> scan_moves_s;  // the scan point steps along x at these times
  bool instant_switch = true;        // a_h jumps (else it ramps over 0.1 s)
};

double pushShape(double t, const Bump& b) {
  if (t <= b.start_s || t >= b.end_s) return 0.0;
  const double u = (t - b.start_s) / (b.end_s - b.start_s);
  if (b.abrupt_end) return std::min(1.0, 4.0 * u);
  return std::sin(M_PI * u) * std::sin(M_PI * u);
}

struct Trace {
  // S = H + T − W_in: the robot's storage plus the tank (none when it is disabled), minus the energy the
  // environment has put in. Passive: S never rises. max_rise_J is the largest S(t1) − S(t0) over t0 < t1.
  double max_rise_J = 0, tank_min_J = 1e9, tank_max_J = -1e9, deficit_J = 0, delivered_max_J = 0;
  long limited_steps = 0;
};

Trace run(const Script& sc, const EnergyTankParams& params) {
  EnergyTank tank(params);
  const Vector3d skin_point(0, 0, 0), normal(0, 0, 1);  // skin: the plane z = 0, tissue below
  Vector3d xd(0, 0, -0.03), vd = Vector3d::Zero();      // x_d 3 cm under the skin
  Vector3d e(0, 0, 0.03), de = Vector3d::Zero();        // the probe starts on the skin, at rest
  Vector3d scan_point = xd;
  Vector3d hand = Vector3d::Zero(), hand_v = Vector3d::Zero(), grip_from = Vector3d::Zero();
  int held = -1;
  bool follow = false;
  double w_in = 0.0, last_step_work = 0.0, s_min_so_far = 1e300;
  Trace tr;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int steps = static_cast<int>(sc.duration_s / kDt_s);
  for (int step = 0; step < steps; ++step) {
    const double t = step * kDt_s;
    const Vector3d x = xd + e, v = vd + de;
    // The doctor: a grip spring to a hand that carries the probe along a smooth path.
    double a_h = 0.0;
    Vector3d f_hand = Vector3d::Zero();
    follow = false;
    for (int i = 0; i < static_cast<int>(sc.holds.size()); ++i) {
      const Hold& h = sc.holds[static_cast<std::size_t>(i)];
      if (t < h.grab_s || t >= h.release_s) continue;
      if (held != i) held = i, grip_from = x;
      const double u = std::min(1.0, (t - h.grab_s) / 1.0), du = u < 1.0 ? 1.0 : 0.0;
      const double shape = u * u * (3 - 2 * u), dshape = 6 * u * (1 - u) * du;
      hand = grip_from + shape * h.carry_m;
      hand_v = dshape * h.carry_m;
      f_hand = 2000.0 * (hand - x) + 60.0 * (hand_v - v);
      a_h = sc.instant_switch ? 1.0 : std::min(1.0, (t - h.grab_s) / 0.1);
      follow = h.reference_follows;
    }
    if (!sc.instant_switch && a_h == 0.0)
      for (const auto& h : sc.holds)
        if (t >= h.release_s && t < h.release_s + 0.1) a_h = 1.0 - (t - h.release_s) / 0.1;
    // The skin: f_n = k0 δ + ½ k1 δ² + c δ̇ along the normal, never pulling.
    const double depth = -(x - skin_point).dot(normal), depth_rate = -v.dot(normal);
    const double f_n =
        depth > 0.0 ? std::max(0.0, 300.0 * depth + 0.5 * 1.4e5 * depth * depth + 20.0 * depth_rate) : 0.0;
    double push = 0.0;
    for (const auto& b : sc.pushes) push += b.peak_N * pushShape(t, b);
    const Vector3d f_e = f_n * normal + f_hand + push * normal;
    const double a_f = std::min(0.8, push / 20.0);

    // The reference: a critically damped follower of the scan point, or of the probe while it is held.
    for (double m : sc.scan_moves_s)
      if (t >= m && t < m + kDt_s) scan_point.x() += 0.02 * (noise(rng) > 0 ? 1.0 : -1.0);
    const Vector3d target = follow ? x : scan_point;
    const Vector3d ad = 25.0 * (target - xd) - 10.0 * vd;

    // The controller: K_d through the tank (the port's work over the last step as the robot measures it),
    // critical damping above a floor.
    TankDemand d;
    d.spring_J = 0.5 * kKg_N_per_m * e.squaredNorm();
    d.kinetic_J = 0.5 * kMd_kg * de.squaredNorm();
    d.port_work_J = last_step_work;
    const double s = tank.admit((1.0 - a_h) * (1.0 - a_f), d, kDt_s);
    const double k = s * kKg_N_per_m, c = std::max(2.0 * std::sqrt(kMd_kg * k), kCfloor_Ns_per_m);
    tr.limited_steps += tank.limited();

    const double h = 0.5 * kMd_kg * de.squaredNorm() + 0.5 * k * e.squaredNorm();
    const double storage = h + (params.enabled ? tank.energy_J() : 0.0) - w_in;
    s_min_so_far = std::min(s_min_so_far, storage);
    tr.max_rise_J = std::max(tr.max_rise_J, storage - s_min_so_far);
    tr.delivered_max_J = std::max(tr.delivered_max_J, -w_in);
    tr.tank_min_J = std::min(tr.tank_min_J, tank.energy_J());
    tr.tank_max_J = std::max(tr.tank_max_J, tank.energy_J());

    // One step of the model (semi-implicit Euler); the environment's work is f_e over the probe's move.
    const Vector3d dde = (f_e - c * de - k * e) / kMd_kg;
    const Vector3d x_before = x;
    vd += kDt_s * ad;
    xd += kDt_s * vd;
    de += kDt_s * dde;
    e += kDt_s * de;
    last_step_work = f_e.dot((xd + e) - x_before);
    w_in += last_step_work;
  }
  tr.deficit_J = tank.deficit_J();
  return tr;
}

Script randomScript(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Script sc;
  sc.duration_s = 30.0;
  sc.instant_switch = u(rng) < 0.5;
  for (double t = 2.0 + 3.0 * u(rng); t < 26.0; t += 3.0 + 4.0 * u(rng)) {
    const double kind = u(rng);
    if (kind < 0.5) {
      const Vector3d carry(0.1 * (u(rng) - 0.5), 0.1 * (u(rng) - 0.5), 0.02 + 0.08 * u(rng));
      sc.holds.push_back({t, t + 1.0 + 2.0 * u(rng), carry, u(rng) < 0.5});
    } else if (kind < 0.8) {
      sc.pushes.push_back({t, t + 1.0 + 1.0 * u(rng), 5.0 + 15.0 * u(rng), u(rng) < 0.5});
    } else {
      sc.scan_moves_s.push_back(t);
    }
  }
  return sc;
}

// The tank observes H and the port's work over each step of the model itself, so S is conserved but for
// rounding (terms of ≈ 1 J summed over 1.5 M steps): the tolerance of the passivity checks below.
constexpr double kTolerance_J = 1e-9;

}  // namespace

// With a tank too large ever to limit or clamp, S = H + T − W_in is conserved but for rounding.
TEST(EnergyTankModel, TheLedgerBalancesTheModelWithinTheTolerance) {
  const EnergyTankParams unbounded = holding(100.0, 0.05, 1000.0);
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) {
    const Trace tr = run(randomScript(rng), unbounded);
    worst = std::max(worst, tr.max_rise_J);
    EXPECT_EQ(tr.limited_steps, 0);
    EXPECT_LT(tr.max_rise_J, kTolerance_J / 2) << "sequence " << i;
  }
  RecordProperty("worst_rise_uJ", static_cast<int>(1e6 * worst));
}

TEST(EnergyTankModel, RandomGrabPushReleaseSequencesStayPassiveWithTheTank) {
  std::mt19937 rng(2026);
  double worst = 0.0;
  long limited = 0;
  for (int i = 0; i < 24; ++i) {
    const Script sc = randomScript(rng);
    const Trace tr = run(sc, EnergyTankParams{});
    worst = std::max(worst, tr.max_rise_J);
    limited += tr.limited_steps;
    EXPECT_LT(tr.max_rise_J, kTolerance_J) << "sequence " << i;
    EXPECT_GE(tr.tank_min_J, EnergyTankParams{}.min_J - 1e-12) << "sequence " << i;
    EXPECT_LE(tr.tank_max_J, EnergyTankParams{}.max_J + 1e-12) << "sequence " << i;
    EXPECT_LT(tr.deficit_J, 1e-9) << "sequence " << i;
  }
  EXPECT_GT(limited, 0);  // the sequences did make the tank hold the stiffness back
  RecordProperty("worst_rise_uJ", static_cast<int>(1e6 * worst));
}

// Without the tank, a patient who pushes the probe out and lets go gets energy from nowhere: a_f softens the
// spring while the push stretches it, and when the hand lets go K_d jumps back with x̃ ≈ 13 cm, creating
// ½ (K_g − K_d) x̃² ≈ 4 J that the spring then drives into the skin. The tank pays for 1 J of it at most.
TEST(EnergyTankModel, WithoutTheTankAPushThatLetsGoCreatesEnergy) {
  Script sc;
  sc.duration_s = 16.0;
  for (int i = 0; i < 3; ++i) sc.pushes.push_back({1.0 + 5.0 * i, 3.0 + 5.0 * i, 16.0, true});
  EnergyTankParams off;
  off.enabled = false;
  const Trace without = run(sc, off), with = run(sc, EnergyTankParams{});
  EXPECT_GT(without.max_rise_J, 3.0 * EnergyTankParams{}.initial_J);
  EXPECT_GT(without.deficit_J, 3.0 * EnergyTankParams{}.initial_J);  // the ledger sees what the physics shows
  EXPECT_LT(with.max_rise_J, kTolerance_J);
  EXPECT_GT(with.limited_steps, 0);
  RecordProperty("energy_created_without_tank_mJ", static_cast<int>(1e3 * without.max_rise_J));
  RecordProperty("rise_with_tank_uJ", static_cast<int>(1e6 * with.max_rise_J));
}
