// The fault campaign as CI runs it (issue 17): a short campaign in one process with two threads and the same
// one under `mpirun -n 2`; the safety keys are zero, the two campaign.json files are equal but for their
// timing, and a listed episode replays exactly with `simulate --episode-seed`. Arguments: the sonopath
// binary, mpiexec, an output directory.

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "run_command.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_binary, g_mpiexec, g_out;
constexpr const char* kCampaign = " campaign --episodes 10 --duration 10 --seed 3 --out ";

nlohmann::json campaign(const std::string& launcher, const std::string& name) {
  const auto dir = fs::path(g_out) / name;
  fs::remove_all(dir);
  const auto r = sonopath::test::runCommand(launcher + g_binary + kCampaign + dir.string() +
                                            (launcher.empty() ? " --jobs 2" : ""));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_GT(fs::file_size(dir / "campaign.png"), 10000u);
  return nlohmann::json::parse(sonopath::test::readText(dir / "campaign.json"));
}

}  // namespace

TEST(Campaign, OnMpiRanksAsInOneProcessAndSafe) {
  ASSERT_FALSE(g_mpiexec.empty()) << "pass the sonopath binary, mpiexec and an output directory";
  auto single = campaign("", "single");
  auto ranks = campaign(g_mpiexec + " --allow-run-as-root --oversubscribe -n 2 ", "mpi");
  EXPECT_EQ(single["timing"]["ranks"], 1);
  EXPECT_EQ(single["timing"]["threads_per_rank"], 2);
  EXPECT_EQ(ranks["timing"]["ranks"], 2);  // MPI really split the episodes
  for (const char* key : {"force_breaches", "nan_torques", "torque_rate_violations"})
    EXPECT_EQ(single[key], 0) << key << "\n" << single["failing_episodes"].dump(2);
  EXPECT_EQ(single["episodes"], 10);
  EXPECT_EQ(single["per_episode"].size(), 10u);
  // The energy balance from the simulator's state (docs/control.md): no episode below the tolerance.
  EXPECT_EQ(single["passivity"]["episodes_negative"], 0) << single["passivity"].dump();
  EXPECT_GE(single["passivity"]["margin_J"].get<double>(), -1e-6) << single["passivity"].dump();
  single.erase("timing");
  ranks.erase("timing");
  EXPECT_EQ(single, ranks) << "single:\n" << single.dump(1) << "\nmpi:\n" << ranks.dump(1);

  // Episode 4 again, alone: the same run to the last bit of its largest contact force.
  const auto& e = single["per_episode"][4];
  const auto replay = fs::path(g_out) / "replay";
  fs::remove_all(replay);
  const auto r = sonopath::test::runCommand(g_binary + " simulate --episode-seed " +
                                            std::to_string(e["seed"].get<std::uint64_t>()) +
                                            " --duration 10 --out " + replay.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(sonopath::test::readText(replay / "summary.json"));
  EXPECT_EQ(summary["max_contact_force_N"], e["max_contact_force_N"]);
  EXPECT_EQ(summary["estop"]["reason"], e["estop"]);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 3) g_binary = argv[1], g_mpiexec = argv[2], g_out = argv[3];
  return RUN_ALL_TESTS();
}
