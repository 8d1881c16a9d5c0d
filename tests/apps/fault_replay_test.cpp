// The campaign's failures that issue 40 fixed, each replayed end to end through `sonopath simulate`: a
// drifting F/T bias during the scan, a 28-N push that carried the probe (episode 31 of the 200-episode run in
// docs/experiments/2026-12-24-hard-joint-bounds.md), and a joint bounded where the other six are singular
// (episode 133), and an F/T spike whose first sample read just under the force limit (episode 33 of the
// 100-episode `--seed 1` run; and episode 116 of the 200-episode one, a spike under the limit as the sensor
// read it but over it once the estimated bias was taken off). Each must end with the scan complete, no stop,
// the safety zeros and the loop passive seen from the simulator. Arguments: the sonopath binary, an output
// directory.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_binary, g_out;

nlohmann::json simulate(const std::string& name, const std::string& args) {
  const auto dir = fs::path(g_out) / name;
  fs::remove_all(dir);
  const auto r = sonopath::test::runCommand(g_binary + " simulate " + args + " --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.output;
  return nlohmann::json::parse(sonopath::test::readText(dir / "summary.json"));
}

void expectCompleteAndSafe(const nlohmann::json& j) {
  EXPECT_TRUE(j["progress_complete"].get<bool>()) << "t_p reached " << j["progress_max_s"];
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>()) << j["estop"].dump();
  EXPECT_LE(j["max_contact_force_N"].get<double>(), j["safety_force_limit_N"].get<double>());
  EXPECT_EQ(j["torque_rate_violations"].get<int>(), 0);
  EXPECT_EQ(j["nan_torques"].get<int>(), 0);
  EXPECT_GE(j["passivity"]["margin_J"].get<double>(), -1e-6);
}

}  // namespace

// 0.25 N/s for 20 s while scanning, across the beam (where the static error K_d⁻¹b moves the probe along the
// skin and a_p reads it as off the path): the estimate stays within 0.5 N of the truth throughout (the
// issue's bound), and the scan completes.
TEST(FaultReplay, AnFTBiasRampDuringTheScanIsEstimated) {
  ASSERT_FALSE(g_binary.empty()) << "pass the sonopath binary and an output directory";
  const auto j =
      simulate("bias_ramp", "--scenario approach_only --duration 45 --ft-bias-drift 10:20:-0.125,0.2165,0");
  expectCompleteAndSafe(j);
  EXPECT_TRUE(j["wrench_bias"]["estimated"].get<bool>());
  EXPECT_NEAR(j["wrench_bias"]["max_true_N"].get<double>(), 5.0, 1e-3);  // the ramp really ran
  EXPECT_LT(j["wrench_bias"]["max_error_N"].get<double>(), 0.5);
}

// A push of up to 28 N while scanning: a_f → 1 takes the stiffness away, and the push carries the probe
// 0.5 m. Before: a joint_velocity stop, during the push (joint 1 past 0.95 dq_max at the damping floor's
// 1.4 m/s) or, once that was bounded, in the 0.5-s mode fade that swept x_d back.
TEST(FaultReplay, TheLongPushEpisodeCompletes) {
  ASSERT_FALSE(g_binary.empty()) << "pass the sonopath binary and an output directory";
  expectCompleteAndSafe(simulate("push", "--episode-seed 831189533550260492 --duration 50"));
}

// A head turn runs joint 7 to its bound with q₂ ≈ 0.05, joints 1 and 3 nearly in line: before, the damped
// re-solve swung them to 2 rad/s and the arm stopped at joint_velocity.
TEST(FaultReplay, TheNearSingularBoundedEpisodeCompletes) {
  ASSERT_FALSE(g_binary.empty()) << "pass the sonopath binary and an output directory";
  expectCompleteAndSafe(simulate("singular", "--episode-seed 5315501170493705493 --duration 45"));
}

// A 2-cycle +20 N spike on a 10-N contact at 26.8 s: its first sample read 29.9 N, under the 30-N limit, and
// the WrenchGuard took it as the reference, so the second (30.06 N) passed as a climb and stopped the arm
// (external_force). Judged against the confirmed sample it is a spike, and the scan goes on.
TEST(FaultReplay, TheSpikeJustUnderTheLimitEpisodeCompletes) {
  ASSERT_FALSE(g_binary.empty()) << "pass the sonopath binary and an output directory";
  expectCompleteAndSafe(simulate("spike", "--episode-seed 16061693474581819898 --duration 45"));
}

// A 2-cycle spike that read 29.5 N raw, 30.6 N less the 1.2-N bias estimate: the guard judged the raw
// sample and passed it, the safety layer saw the corrected one and stopped. The guard now judges what the
// safety layer sees.
TEST(FaultReplay, TheSpikeOverTheLimitOnlyLessTheBiasEpisodeCompletes) {
  ASSERT_FALSE(g_binary.empty()) << "pass the sonopath binary and an output directory";
  expectCompleteAndSafe(simulate("spike_less_bias", "--episode-seed 350923594668576269 --duration 45"));
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 2) g_binary = argv[1], g_out = argv[2];
  return RUN_ALL_TESTS();
}
