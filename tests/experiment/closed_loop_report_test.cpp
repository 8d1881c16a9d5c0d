#include "sonopath/experiment/closed_loop_report.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sonopath/system/log_files.hpp"
#include "sonopath/system/run_figures.hpp"

using namespace sonopath;
using navigation::Mode;

namespace {

// A hand-made run at 1 kHz: waiting 0–1 s, recovery 1–3 s (contact from 2.5 s), scanning 3–8 s at 10 N with a
// contact loss 5.0–5.6 s answered by recovery, and a grab at 6.0 s that softens the arm 40 ms later.
experiment::ClosedLoopRun handMadeRun() {
  experiment::ClosedLoopRun run;
  for (int k = 0; k < 8000; ++k) {
    system::CycleLog c;
    c.t_s = k * 1e-3;
    c.mode = c.t_s < 1.0 ? Mode::kWaiting : c.t_s < 3.0 ? Mode::kRecovery : Mode::kScanning;
    if (c.t_s >= 5.0 && c.t_s < 5.6) c.mode = Mode::kRecovery;
    c.touching = c.t_s >= 2.5 && !(c.t_s >= 5.0 && c.t_s < 5.6);
    c.fz_N = c.touching ? 10.0 : 0.0;
    c.contact_force_N = c.fz_N;
    c.a_f = c.touching ? 0.2 : 0.0;
    c.error[0] = 0.01;
    c.stiffness[0] = c.t_s >= 6.04 && c.t_s < 7.0 ? 10.0 : 630.0;
    c.tau_Nm.setConstant(k == 4000 ? 2.0 : 0.0);  // one 2 N·m step: a rate violation in and out
    c.t_p_s = c.mode == Mode::kScanning ? c.t_s - 3.0 : 0.0;
    // The tank: spends 0.5 W for 1 s at the grab (held back for 100 cycles), refilled at 0.25 W afterwards.
    c.tank_injected_W = c.t_s >= 6.0 && c.t_s < 7.0 ? 0.5 : 0.0;
    c.tank_dissipated_W = c.t_s >= 7.0 ? 0.25 : 0.0;
    c.tank_J = 1.0 - 0.5 * std::clamp(c.t_s - 6.0, 0.0, 1.0) + 0.25 * std::max(0.0, c.t_s - 7.0);
    if (c.t_s >= 6.9 && c.t_s < 7.0) c.flags |= control::kTankLimited;
    c.tank_deficit_J = c.t_s >= 7.5 ? 0.125 : 0.0;
    run.cycles.push_back(c);
  }
  run.wall_s = 4.0;
  return run;
}

}  // namespace

TEST(ClosedLoopReport, ModeIntervalsAreTheRunsOfOneMode) {
  const auto intervals = system::modeIntervals(handMadeRun().cycles);
  ASSERT_EQ(intervals.size(), 5u);
  EXPECT_EQ(intervals[1].mode, Mode::kRecovery);
  EXPECT_NEAR(intervals[1].start_s, 1.0, 1e-9);
  EXPECT_NEAR(intervals[3].start_s, 5.0, 1e-9);
}

TEST(ClosedLoopReport, WhatNeverHappenedIsNullNotANumber) {
  auto run = handMadeRun();
  for (auto& c : run.cycles) c.stiffness[0] = 630.0;  // the grab never softens the arm
  run.cycles.resize(5500);                            // and the run ends before the lost contact comes back
  for (auto& c : run.cycles)
    if (c.t_s >= 5.0) c.mode = Mode::kScanning;  // nor did recovery answer it
  experiment::ClosedLoopOptions o;
  o.scenario.grabs = {{5.0, 5.2, 5.4, 5.45, Eigen::Vector3d::Zero()}};
  const auto j = experiment::summaryJson(run, o, control::ControllerParams{});
  EXPECT_TRUE(j["guided"]["events"][0]["latency_ms"].is_null()) << j["guided"].dump();
  EXPECT_TRUE(j["guided"]["latency_ms"].is_null()) << j["guided"].dump();
  ASSERT_EQ(j["contact_losses"].size(), 1u);
  const auto& loss = j["contact_losses"][0];
  EXPECT_TRUE(loss["recovery_at_s"].is_null()) << loss.dump();
  EXPECT_TRUE(loss["recontact_at_s"].is_null()) << loss.dump();
  EXPECT_TRUE(loss["recontact_s"].is_null()) << loss.dump();
  EXPECT_FALSE(loss["recovered"].get<bool>());
}

// The F/T bias estimate against the truth: the largest error over the run, the last, and the largest true
// bias.
TEST(ClosedLoopReport, TheBiasEstimateIsComparedWithTheTruth) {
  auto run = handMadeRun();
  for (std::size_t k = 0; k < run.cycles.size(); ++k) {
    run.cycles[k].force_bias_true_N = Eigen::Vector3d(0.0, 1e-3 * static_cast<double>(k), 0.0);
    run.cycles[k].wrench_bias[1] = 1e-3 * static_cast<double>(k) - (k == 100 ? 0.375 : 0.125);
  }
  const auto j = experiment::summaryJson(run, experiment::ClosedLoopOptions{}, control::ControllerParams{});
  const auto& b = j["wrench_bias"];
  EXPECT_TRUE(b["estimated"].get<bool>());
  EXPECT_NEAR(b["max_error_N"].get<double>(), 0.375, 1e-12);
  EXPECT_NEAR(b["final_error_N"].get<double>(), 0.125, 1e-12);
  EXPECT_NEAR(b["max_true_N"].get<double>(), 1e-3 * static_cast<double>(run.cycles.size() - 1), 1e-12);
}

TEST(ClosedLoopReport, SummaryHasTheFiguresOfTheRun) {
  experiment::ClosedLoopOptions o;
  o.scenario.name = "hand_made";
  o.scenario.grabs = {{5.8, 6.0, 7.0, 7.5, Eigen::Vector3d::Zero()}};
  const auto j = experiment::summaryJson(handMadeRun(), o, control::ControllerParams{});
  EXPECT_NEAR(j["realtime_factor"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j["scanning"]["mean_fz_N"].get<double>(), 10.0, 1e-9);
  EXPECT_NEAR(j["scanning"]["max_af"].get<double>(), 0.2, 1e-9);
  EXPECT_NEAR(j["guided"]["latency_ms"].get<double>(), 40.0, 1.5);
  ASSERT_EQ(j["contact_losses"].size(), 1u);
  const auto& loss = j["contact_losses"][0];
  EXPECT_NEAR(loss["lost_at_s"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(loss["recovery_at_s"].get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(loss["recontact_s"].get<double>(), 0.6, 1e-9);
  EXPECT_TRUE(loss["recovered"].get<bool>());
  EXPECT_EQ(j["torque_rate_violations"].get<int>(), 2);
  EXPECT_EQ(j["nan_torques"].get<int>(), 0);
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>());
  EXPECT_NEAR(j["progress_max_s"].get<double>(), 4.999, 1e-6);
  EXPECT_EQ(j["mode_intervals"].size(), 5u);
  const auto& tank = j["tank"];
  EXPECT_TRUE(tank["enabled"].get<bool>());  // the default parameters'
  EXPECT_NEAR(tank["min_J"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(tank["max_J"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(tank["max_drawdown_J"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(tank["paid_J"].get<double>(), 0.5, 1e-9);
  EXPECT_NEAR(tank["refilled_J"].get<double>(), 0.25, 1e-9);
  EXPECT_EQ(tank["limited_cycles"].get<int>(), 100);
  EXPECT_NEAR(j["passivity_violation_J"].get<double>(), 0.125, 1e-12);
}

// log.csv: every row has the header's columns, and each column holds its field (a few spot checks by name).
TEST(ClosedLoopReport, CycleCsvRowsMatchTheHeader) {
  std::vector<system::CycleLog> cycles(2);
  cycles[1].flags = control::kTorqueRateLimited | control::kWrenchHeld;
  cycles[1].tank_J = 0.75;
  cycles[1].tank_deficit_J = 0.5;
  cycles[1].path_error_m = 0.0125;
  cycles[1].stiffness_scale = 0.375;
  cycles[1].error[4] = -0.25;
  cycles[1].error_rate[2] = 1.5;
  cycles[1].stiffness[5] = 22.5;
  cycles[1].damping[0] = 42.0;
  cycles[1].wrench[3] = -0.125;
  cycles[1].wrench_bias[1] = 0.0625;
  const std::string path = ::testing::TempDir() + "/cycle_log_test.csv";
  system::writeCycleCsv(path, cycles);
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> fields;
    std::stringstream ss(line);
    for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
    rows.push_back(fields);
  }
  ASSERT_EQ(rows.size(), 3u);
  for (std::size_t r = 1; r < rows.size(); ++r) EXPECT_EQ(rows[r].size(), rows[0].size()) << r;
  const auto at = [&](const std::string& name) {
    const auto it = std::find(rows[0].begin(), rows[0].end(), name);
    EXPECT_NE(it, rows[0].end()) << name;
    return it == rows[0].end() ? std::string() : rows[2][static_cast<std::size_t>(it - rows[0].begin())];
  };
  EXPECT_EQ(at("flags"), std::to_string(control::kTorqueRateLimited | control::kWrenchHeld));
  EXPECT_EQ(std::stod(at("tank_J")), 0.75);
  EXPECT_EQ(std::stod(at("tank_deficit_J")), 0.5);
  EXPECT_EQ(std::stod(at("path_error_m")), 0.0125);
  EXPECT_EQ(std::stod(at("stiffness_scale")), 0.375);
  EXPECT_EQ(std::stod(at("e_ry_rad")), -0.25);
  EXPECT_EQ(std::stod(at("de_z_m_per_s")), 1.5);
  EXPECT_EQ(std::stod(at("kd_rz_Nm_per_rad")), 22.5);
  EXPECT_EQ(std::stod(at("cd_x_Ns_per_m")), 42.0);
  EXPECT_EQ(std::stod(at("fe_rx_Nm")), -0.125);
  EXPECT_EQ(std::stod(at("fb_y_N")), 0.0625);
  EXPECT_EQ(rows[0].size(), 77u);  // docs/simulation.md lists them
  std::remove(path.c_str());
}
