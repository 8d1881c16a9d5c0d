// The two-machine deployment on one machine: `sonopath control` and `sonopath perceive` as two processes over
// loopback DDS, each on a domain of its own per test (no other run on the machine hears them). The binary
// arrives as the first argument. Figures are counts and robot-time quantities; the latency is reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using sonopath::test::TempDir;

namespace {

std::string g_binary;

// A domain no other test process uses at the same time: from the pid, within ROS 2's 0..232.
int domainFor(int test) {
  return 100 + (static_cast<int>(getpid()) * 3 + test) % 100;
}

nlohmann::json jsonOf(const fs::path& file) {
  return nlohmann::json::parse(sonopath::test::readText(file));
}

void expectSafe(const nlohmann::json& j) {
  EXPECT_EQ(j["nan_torques"].get<long>(), 0);
  EXPECT_EQ(j["torque_rate_violations"].get<long>(), 0);
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>()) << j["estop"].dump();
}

// The control node in the background for `control_args`, the camera node for `perceive_args` until the
// control node has exited, then Ctrl-C to it; the output ends with "control=CODE perceive=CODE".
sonopath::test::CommandResult twoNodes(const std::string& control_args, const std::string& perceive_args) {
  return sonopath::test::runCommand("(" + g_binary + " control --no-realtime " + control_args + " & c=$!; " +
                                    g_binary + " perceive " + perceive_args + " & p=$!; wait $c; rc=$?; " +
                                    "sleep 1; kill -INT $p; wait $p; echo control=$rc perceive=$?)");
}

}  // namespace

// The simulator split in two: the control node steps the MuJoCo Panda and publishes the world; the camera
// node renders it, runs perception and publishes each trajectory. The arm must reach scanning and hold it.
TEST(TwoNodes, SimulatorScansAcrossTheLink) {
  TempDir dir;
  const std::string d = " --domain " + std::to_string(domainFor(1));
  const auto control = dir.path() / "control", perceive = dir.path() / "perceive";
  const auto r =
      twoNodes("--backend sim --scenario approach_only --duration 20" + d + " --out " + control.string(),
               "--source sim" + d + " --out " + perceive.string());
  ASSERT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;
  const auto c = jsonOf(control / "control_summary.json");
  const auto p = jsonOf(perceive / "perceive_summary.json");
  expectSafe(c);
  EXPECT_TRUE(c["scanning_reached"].get<bool>()) << c.dump(1);
  const auto& link = c["link"]["trajectories"];
  EXPECT_GT(link["accepted"].get<long>(), 100);  // 30 Hz for most of 20 s
  EXPECT_EQ(link["dropped"].get<long>(), 0) << link.dump();
  EXPECT_EQ(link["lost"].get<long>(), 0);  // reliable, on loopback
  // Everything the controller took was published by the camera node; it may have published a few more after
  // the control node had gone.
  EXPECT_LE(link["received"].get<long>(), p["link"]["trajectories"]["published"].get<long>());
  EXPECT_GT(p["link"]["joint_states_received"].get<long>(), 100);  // the self-filter's input
  EXPECT_GT(p["link"]["world_snapshots_received"].get<long>(), 100);
  std::cout << "frame → reference across the link: " << c["frame_to_reference_ms"].dump() << '\n';
}

// A recording split in two: the camera node replays it, the stand-in arm follows. No message lost, so the
// controller took every trajectory the camera node published, and those are process --causal's.
TEST(TwoNodes, ReplayGivesWhatProcessGives) {
  TempDir dir;
  const std::string d = " --domain " + std::to_string(domainFor(2));
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const std::string settings =
      " --set perception.method=fast --set perception.scan_frame.max_azimuth_sigma_rad=0.07";
  const auto control = dir.path() / "control", perceive = dir.path() / "perceive",
             offline = dir.path() / "process";
  // The camera node ends with the recording; the control node runs past it.
  const auto r = sonopath::test::runCommand(
      "(" + g_binary + " control --no-realtime --backend kinematic --duration 6" + d + " --out " +
      control.string() + " & c=$!; sleep 1; " + g_binary + " perceive --source " + sample + settings + d +
      " --out " + perceive.string() + "; p=$?; wait $c; echo control=$? perceive=$p)");
  ASSERT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;
  const auto offline_run = sonopath::test::runBinary(
      g_binary, "process " + sample + " --causal" + settings + " --out " + offline.string());
  ASSERT_EQ(offline_run.code, 0) << offline_run.output;
  const auto c = jsonOf(control / "control_summary.json");
  const auto p = jsonOf(perceive / "perceive_summary.json");
  expectSafe(c);
  const auto& link = c["link"]["trajectories"];
  EXPECT_EQ(link["received"].get<long>(), p["link"]["trajectories"]["published"].get<long>());
  EXPECT_EQ(link["accepted"].get<long>(), link["received"].get<long>());
  EXPECT_EQ(link["lost"].get<long>(), 0);
  EXPECT_EQ(p["link"]["trajectories"]["published"].get<long>(), p["frames"]["processed"].get<long>());
  // Frame by frame, the processed frames are the offline ones (a frame perception skipped is not compared).
  const auto a = jsonOf(perceive / "trajectory.json")["frames"];
  const auto b = jsonOf(offline / "trajectory.json")["frames"];
  ASSERT_EQ(p["frames"]["dropped"].get<long>(), 0) << "the replay dropped frames: this run compares nothing";
  ASSERT_EQ(a.size(), b.size());
  int valid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i]["valid"], b[i]["valid"]) << "frame " << i;
    if (!a[i]["valid"].get<bool>()) continue;
    ++valid;
    const auto& pa = a[i]["skin_points"];
    const auto& pb = b[i]["skin_points"];
    ASSERT_EQ(pa.size(), pb.size());
    for (std::size_t k = 0; k < pa.size(); ++k)
      for (int e = 0; e < 3; ++e)
        EXPECT_NEAR(pa[k][e].get<double>(), pb[k][e].get<double>(), 1e-9) << "frame " << i;
  }
  EXPECT_GT(valid, 20);  // 31 of 60 in one process (Live.ReplayGivesWhatProcessGives)
}

// Bad input: a node without its peer is a status, not a hang (the control node waits; its summary says no
// camera matched), and a bad domain is a usage error.
TEST(TwoNodes, AMissingPeerIsAStatusNotAHang) {
  TempDir dir;
  const auto out = dir.path() / "control";
  const auto r =
      sonopath::test::runBinary(g_binary, "control --no-realtime --backend kinematic --duration 2 --domain " +
                                              std::to_string(domainFor(3)) + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto c = jsonOf(out / "control_summary.json");
  EXPECT_EQ(c["link"]["cameras_matched"].get<int>(), 0);
  EXPECT_EQ(c["link"]["trajectories"]["received"].get<long>(), 0);
  EXPECT_FALSE(c["scanning_reached"].get<bool>());
  const auto bad = sonopath::test::runBinary(
      g_binary, "control --backend kinematic --domain 999 --out " + (dir.path() / "x").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--domain"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_binary = argv[1];
  return RUN_ALL_TESTS();
}
