// The paper's experiment in the closed loop (issue 5's acceptance): `sonopath simulate --scenario
// carotid_restless` end to end, its summary.json against the figures. The binary arrives as the first
// argument, the output directory as the second (CTest passes both; the demo reads the same directory).

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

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

}  // namespace

TEST(CarotidRestless, ScanningReachesThePapersFigures) {
  const auto j = runScenario();
  const auto& s = j["scanning"];
  EXPECT_GE(s["mean_fz_N"].get<double>(), 8.0);
  EXPECT_LE(s["mean_fz_N"].get<double>(), 12.0);
  // The paper's a_f ≤ 0.3: measured 0.267 on this seed, 0.25–0.30 on seeds 2–5
  // (docs/experiments/2026-12-17-scan-frame-estimate.md).
  EXPECT_LE(s["max_af"].get<double>(), 0.3);
  EXPECT_LE(s["max_err_m"].get<double>(), 0.04);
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

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 2) g_binary = argv[1], g_out = argv[2];
  return RUN_ALL_TESTS();
}
