// The paper's experiment in the closed loop (issue 5's acceptance): `sonopath simulate --scenario
// carotid_restless` end to end, its summary.json against the figures. The binary arrives as the first
// argument, the output directory as the second (CTest passes both; the demo reads the same directory).

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/navigation/navigation_params.hpp"

#include "recording_fixture.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;
using namespace sonopath;

namespace {

std::string g_binary, g_out;

nlohmann::json runScenario() {
  static nlohmann::json summary;
  if (g_binary.empty()) {
    ADD_FAILURE() << "pass the sonopath binary and an output directory as arguments";
    return summary;
  }
  if (summary.is_null()) {
    const auto r =
        sonopath::test::runCommand(g_binary + " simulate --scenario carotid_restless --out " + g_out);
    EXPECT_EQ(r.code, 0) << r.output;
    summary = nlohmann::json::parse(sonopath::test::readText(fs::path(g_out) / "summary.json"));
  }
  return summary;
}

// log.csv as columns by name; `mode` as its text.
struct LogColumns {
  std::map<std::string, std::vector<double>> numbers;
  std::vector<std::string> modes;
};

LogColumns readLog() {
  LogColumns log;
  std::ifstream in(fs::path(g_out) / "log.csv");
  std::string line, field;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, field, ',');) header.push_back(field);
  while (std::getline(in, line)) {
    std::istringstream row(line);
    for (const auto& name : header) {
      std::getline(row, field, ',');
      if (name == "mode")
        log.modes.push_back(field);
      else
        log.numbers[name].push_back(std::stod(field));
    }
  }
  return log;
}

}  // namespace

TEST(CarotidRestless, ScanningReachesThePapersFigures) {
  const auto j = runScenario();
  const auto& s = j["scanning"];
  EXPECT_GE(s["mean_fz_N"].get<double>(), 8.0);
  EXPECT_LE(s["mean_fz_N"].get<double>(), 12.0);
  // The paper's a_f ≤ 0.3: measured 0.267 on this seed, 0.25–0.30 on seeds 2–5
  // (docs/experiments/2026-12-17-scan-frame-estimate.md).
  EXPECT_LE(s["max_af"].get<double>(), 0.3);
  // ‖x̃‖ in contact is the spring's stretch, ᴱf_z / K_d,z: with a_f ≤ 0.3 (ᴱf_z ≤ 10.85 N) and a_h = 0,
  // K_d,z = (1 − a_f) K_g ≥ 441 N/m, so ≤ 24.6 mm; 5 mm more for the tangential lag behind a moving path.
  // Measured 22.5 mm.
  const double k_min = (1.0 - 0.3) * control::ControllerParams{}.max_stiffness[2];
  EXPECT_LE(s["max_err_m"].get<double>(), 10.85 / k_min + 0.005);
  EXPECT_TRUE(j["progress_complete"].get<bool>()) << j["progress_max_s"];
}

TEST(CarotidRestless, TheDoctorTakesTheProbeWithinOneHundredMilliseconds) {
  const auto j = runScenario();
  ASSERT_EQ(j["guided"]["events"].size(), 2u);
  for (const auto& e : j["guided"]["events"]) {
    ASSERT_TRUE(e["latency_ms"].is_number()) << e.dump();  // null: the arm never softened
    EXPECT_GE(e["latency_ms"].get<double>(), 0.0) << e.dump();
    EXPECT_LE(e["latency_ms"].get<double>(), 100.0) << e.dump();
    EXPECT_LE(e["max_hand_to_probe_m"].get<double>(), 0.03) << e.dump();  // the probe follows the hand
  }
}

TEST(CarotidRestless, EveryContactLossIsRecovered) {
  const auto j = runScenario();
  EXPECT_GE(j["contact_losses"].size(), 5u);  // two pushes, two grabs, the dodge
  int via_recovery = 0;
  for (const auto& l : j["contact_losses"]) {
    EXPECT_TRUE(l["recovered"].get<bool>()) << l.dump();
    via_recovery += l["recovery_at_s"].is_number();  // null: scanning found the skin again by itself
  }
  EXPECT_GE(via_recovery, 5);  // each scripted loss was answered by recovery mode
  EXPECT_GE(j["recoveries"].get<int>(), via_recovery);
}

TEST(CarotidRestless, SafetyHolds) {
  const auto j = runScenario();
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>()) << j["estop"].dump();
  EXPECT_LE(j["max_contact_force_N"].get<double>(), j["safety_force_limit_N"].get<double>());
  EXPECT_EQ(j["torque_rate_violations"].get<int>(), 0);
  EXPECT_EQ(j["nan_torques"].get<int>(), 0);
}

// The energy tank (docs/control.md) is on by default: it paid for what the stiffness changes and the moving
// reference put in, stayed within its bounds and left nothing unpaid.
TEST(CarotidRestless, TheEnergyTankKeepsTheLoopPassive) {
  const auto j = runScenario();
  const auto& tank = j["tank"];
  EXPECT_TRUE(tank["enabled"].get<bool>());
  EXPECT_GT(tank["paid_J"].get<double>(), 1.0) << tank.dump();  // measured 9.2 J on this seed
  EXPECT_GE(tank["min_J"].get<double>(), 0.05 - 1e-12) << tank.dump();
  EXPECT_LE(tank["max_J"].get<double>(), 2.0 + 1e-12) << tank.dump();
  EXPECT_LT(j["passivity_violation_J"].get<double>(), 1e-9);
}

// Outside the tank's ledger (control/passivity_monitor.hpp): the simulator's TCP, wrench and work against
// the storage; the wrench's uncertainty allowance keeps the sensor's noise out of it.
TEST(CarotidRestless, TheLoopIsPassiveSeenFromTheSimulator) {
  const auto j = runScenario();
  const auto& p = j["passivity"];
  EXPECT_GE(p["margin_J"].get<double>(), -1e-6) << p.dump();  // measured 0 (min at the start)
  EXPECT_EQ(p["negative_cycles"].get<int>(), 0) << p.dump();
  EXPECT_TRUE(p["first_negative_s"].is_null()) << p.dump();
}

// A reader can recompute Algorithm alg_1 from log.csv alone: for each non-waiting cycle, the mode its
// columns (a_h, a_p, a_f, path_error_m) ask for, with the scanning ↔ recovery debounce run over the logged
// times and modes; and K_d = s K_g from kd_* and stiffness_scale.
TEST(CarotidRestless, AlgorithmOneFollowsFromTheLog) {
  runScenario();
  const LogColumns log = readLog();
  const navigation::NavigationParams nav;
  const control::ControllerParams ctl;
  const auto& t = log.numbers.at("t_s");
  const auto &a_h = log.numbers.at("a_h"), &a_p = log.numbers.at("a_p"), &a_f = log.numbers.at("a_f");
  const auto& path_error = log.numbers.at("path_error_m");
  ASSERT_GT(t.size(), 100000u);
  long counted = 0, agree = 0;
  double disagree_since = std::nan("");  // when alg_1's test began to ask for the other mode
  for (std::size_t i = 1; i < t.size(); ++i) {
    const std::string& before = log.modes[i - 1];
    if (log.modes[i] == "waiting") {
      disagree_since = std::nan("");
      continue;
    }
    const bool scan = (path_error[i] < nav.epsilon_m && a_p[i] > nav.a_pt) || a_f[i] > nav.a_ft;
    std::string wanted = a_h[i] >= nav.a_ht ? "human_guided" : scan ? "scanning" : "recovery";
    const bool swap =
        (wanted == "scanning" && before == "recovery") || (wanted == "recovery" && before == "scanning");
    if (!swap) {
      disagree_since = std::nan("");
    } else {
      if (std::isnan(disagree_since)) disagree_since = t[i];
      if (t[i] - disagree_since + 1e-9 < nav.switch_debounce_s)
        wanted = before;
      else
        disagree_since = std::nan("");
    }
    ++counted;
    agree += wanted == log.modes[i];
  }
  const double rate = static_cast<double>(agree) / static_cast<double>(counted);
  RecordProperty("mode_agreement", ::testing::PrintToString(rate));
  EXPECT_GT(counted, 50000);
  EXPECT_GE(rate, 0.999) << agree << " of " << counted;

  const auto& s = log.numbers.at("stiffness_scale");
  const char* axes[] = {"kd_x_N_per_m",     "kd_y_N_per_m",     "kd_z_N_per_m",
                        "kd_rx_Nm_per_rad", "kd_ry_Nm_per_rad", "kd_rz_Nm_per_rad"};
  double worst = 0.0;
  for (int a = 0; a < 6; ++a) {
    const auto& k = log.numbers.at(axes[a]);
    for (std::size_t i = 0; i < t.size(); ++i)
      worst = std::max(worst, std::abs(k[i] - s[i] * ctl.max_stiffness[a]) / ctl.max_stiffness[a]);
  }
  EXPECT_LT(worst, 1e-6);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 2) g_binary = argv[1], g_out = argv[2];
  return RUN_ALL_TESTS();
}
