// The two-machine deployment on one machine: `sonopath control` and `sonopath perceive` as two processes over
// loopback DDS, each on a domain of its own per test (no other run on the machine hears them). The binary
// arrives as the first argument. Figures are counts and robot-time quantities; the latency is reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "recording_fixture.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using sonopath::test::TempDir;

namespace {

// sonopath, k4a_driver_player, netns_link.sh, dds_rogue, loopback_sniffer
std::string g_binary, g_player, g_netns_script, g_rogue, g_sniffer;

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

// Frame by frame: the same frames valid, and each valid one's skin points within 1e-9 m; the valid count.
int sameValidTrajectories(const fs::path& a_json, const fs::path& b_json) {
  const auto a = jsonOf(a_json)["frames"];
  const auto b = jsonOf(b_json)["frames"];
  EXPECT_EQ(a.size(), b.size());
  if (a.size() != b.size()) return 0;
  int valid = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["valid"], b[i]["valid"]) << "frame " << i;
    if (!a[i]["valid"].get<bool>() || !b[i]["valid"].get<bool>()) continue;
    ++valid;
    const auto& pa = a[i]["skin_points"];
    const auto& pb = b[i]["skin_points"];
    EXPECT_EQ(pa.size(), pb.size()) << "frame " << i;
    for (std::size_t k = 0; k < std::min(pa.size(), pb.size()); ++k)
      for (int e = 0; e < 3; ++e)
        EXPECT_NEAR(pa[k][e].get<double>(), pb[k][e].get<double>(), 1e-9) << "frame " << i;
  }
  return valid;
}

// The control node in the background for `control_args`, the camera node for `perceive_args` until the
// control node has exited, then Ctrl-C to it; the output ends with "control=CODE perceive=CODE".
sonopath::test::CommandResult twoNodes(const std::string& control_args, const std::string& perceive_args) {
  return sonopath::test::runCommand("(" + g_binary + " control --no-realtime " + control_args + " & c=$!; " +
                                    g_binary + " perceive " + perceive_args + " & p=$!; wait $c; rc=$?; " +
                                    "sleep 1; kill -INT $p; wait $p; echo control=$rc perceive=$?)");
}

// A keystore for the two nodes (and `extra` enclaves) on `domain`, made by scripts/make-keystore.sh.
void makeKeystore(const fs::path& dir, int domain, const std::string& extra = "") {
  const auto r = sonopath::test::runCommand(std::string(sonopath::test::kMakeKeystore) + " " + dir.string() +
                                            " --domain " + std::to_string(domain) + extra);
  ASSERT_EQ(r.code, 0) << r.output;
}

struct SplitRun {
  nlohmann::json control, perceive;
  std::string output;
};

// The simulator split in two: the control node steps the MuJoCo Panda and publishes the world; the camera
// node renders it, runs perception and publishes each trajectory. `security`: the nodes' shared arguments
// for the link (a domain, a keystore).
SplitRun simulatorSplit(const fs::path& dir, const std::string& link) {
  const auto control = dir / "control", perceive = dir / "perceive";
  const auto r =
      twoNodes("--backend sim --scenario approach_only --duration 20" + link + " --out " + control.string(),
               "--source sim" + link + " --out " + perceive.string());
  EXPECT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;
  if (!fs::exists(control / "control_summary.json") || !fs::exists(perceive / "perceive_summary.json"))
    return {};
  return {jsonOf(control / "control_summary.json"), jsonOf(perceive / "perceive_summary.json"), r.output};
}

void expectScannedAcrossTheLink(const SplitRun& run) {
  const auto& c = run.control;
  const auto& p = run.perceive;
  ASSERT_FALSE(c.is_null());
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
}

}  // namespace

// The arm must reach scanning and hold it across the link, open and under DDS Security alike: the same
// scenario and seed give the same figures (within the noise of two wall-clock runs), and an open node says
// once that its link is unauthenticated.
TEST(TwoNodes, SimulatorScansAcrossTheLinkOpenAndSecured) {
  TempDir dir;
  const int domain = domainFor(1);
  const std::string d = " --domain " + std::to_string(domain);
  makeKeystore(dir.path() / "keystore", domain);
  const SplitRun open = simulatorSplit(dir.path() / "open", d);
  const SplitRun secured =
      simulatorSplit(dir.path() / "secured", d + " --security " + (dir.path() / "keystore").string());
  expectScannedAcrossTheLink(open);
  expectScannedAcrossTheLink(secured);
  ASSERT_FALSE(open.control.is_null() || secured.control.is_null());
  EXPECT_FALSE(open.control["link"]["security"]["enabled"].get<bool>());
  EXPECT_TRUE(secured.control["link"]["security"]["enabled"].get<bool>());
  EXPECT_EQ(secured.perceive["link"]["security"]["enclave"], "/sonopath/camera");
  const auto notes = [](const std::string& out) {
    std::size_t n = 0;
    for (auto at = out.find("not authenticated"); at != std::string::npos;
         at = out.find("not authenticated", at + 1))
      ++n;
    return n;
  };
  EXPECT_EQ(notes(open.output), 2u) << open.output;  // once per node
  EXPECT_EQ(notes(secured.output), 0u) << secured.output;
  // Scanning came at the same time (the approach is the controller's, not the link's) and the controller
  // took as many trajectories.
  EXPECT_NEAR(secured.control["first_scanning_s"].get<double>(),
              open.control["first_scanning_s"].get<double>(), 1.0);
  const double accepted_ratio = secured.control["link"]["trajectories"]["accepted"].get<double>() /
                                open.control["link"]["trajectories"]["accepted"].get<double>();
  EXPECT_GT(accepted_ratio, 0.8);
  EXPECT_LT(accepted_ratio, 1.25);
  std::cout << "frame → reference across the link, open: " << open.control["frame_to_reference_ms"].dump()
            << "\n                            secured: " << secured.control["frame_to_reference_ms"].dump()
            << "\nsecured / open accepted trajectories: " << accepted_ratio << '\n';
}

// Only the camera node may steer the arm (DDS Security, docs/deployment.md). While the control node runs
// secured, four rogues on its domain try for 2 s each to publish trajectories and read joint states: one
// without credentials, one with a certificate from another CA, one with a valid certificate whose
// permissions lack those topics, one with a valid certificate and permissions another CA signed. None is
// matched and the controller receives nothing from them; then the camera node's replay (its keystore given
// by the config's link.security_keystore) arrives in full. A control node given no valid keystore refuses to
// start.
TEST(TwoNodes, OnlyTheCameraEnclaveSteersTheArm) {
  ASSERT_FALSE(g_rogue.empty()) << "the test needs dds_rogue as its fourth argument";
  TempDir dir;
  const int domain = domainFor(6);
  const auto ours = dir.path() / "keystore", theirs = dir.path() / "theirs", forged = dir.path() / "forged";
  makeKeystore(ours, domain, " --enclave /sonopath/observer=observer --enclave /sonopath/rogue=camera");
  makeKeystore(theirs, domain, " --enclave /sonopath/rogue=camera");
  const auto forged_enclave = forged / "enclaves/sonopath/rogue";
  fs::create_directories(forged_enclave);
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem"})
    fs::copy_file(ours / "enclaves/sonopath/rogue" / f, forged_enclave / f);
  for (const char* f : {"permissions.p7s", "permissions_ca.cert.pem", "governance.p7s"})
    fs::copy_file(theirs / "enclaves/sonopath/rogue" / f, forged_enclave / f);

  const std::string d = " --domain " + std::to_string(domain), security = " --security " + ours.string();
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const auto control = dir.path() / "control", perceive = dir.path() / "perceive";
  const std::string rogue = g_rogue + " " + std::to_string(domain) + " 2";
  const auto out = [&](const char* name) { return (dir.path() / name).string(); };
  const auto r = sonopath::test::runCommand(
      "(" + g_binary + " control --no-realtime --backend kinematic --duration 18" + d + security + " --out " +
      control.string() + " & c=$!; sleep 1; " + rogue + " > " + out("plain.json") + "; " + rogue + " " +
      theirs.string() + " /sonopath/rogue > " + out("theirs.json") + "; " + rogue + " " + ours.string() +
      " /sonopath/observer > " + out("observer.json") + "; " + rogue + " " + forged.string() +
      " /sonopath/rogue > " + out("forged.json") + "; " + g_binary + " perceive --source " + sample + d +
      " --set link.security_keystore=" + ours.string() + " --out " + perceive.string() +
      "; p=$?; wait $c; echo control=$? perceive=$p)");
  ASSERT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;

  for (const char* name : {"plain.json", "theirs.json", "forged.json"}) {
    const auto j = jsonOf(dir.path() / name);
    SCOPED_TRACE(std::string(name) + ": " + j.dump());
    EXPECT_EQ(j["participant"], "created");  // locally each is a valid participant of its own
    EXPECT_GT(j["written"].get<long>(), 50);
    EXPECT_EQ(j["writer_matched"].get<long>(), 0);
    EXPECT_EQ(j["reader_matched"].get<long>(), 0);
    EXPECT_EQ(j["joint_states"].get<long>(), 0);
  }
  const auto observer = jsonOf(dir.path() / "observer.json");
  EXPECT_EQ(observer["participant"], "created") << observer.dump();
  EXPECT_EQ(observer["writer"], "refused") << observer.dump();
  EXPECT_EQ(observer["reader"], "refused") << observer.dump();

  const auto c = jsonOf(control / "control_summary.json");
  const auto p = jsonOf(perceive / "perceive_summary.json");
  expectSafe(c);
  const auto& link = c["link"]["trajectories"];
  // Every message the controller received was the camera node's, and it took them all.
  EXPECT_EQ(link["received"].get<long>(), p["link"]["trajectories"]["published"].get<long>()) << link.dump();
  EXPECT_EQ(link["accepted"].get<long>(), link["received"].get<long>());
  EXPECT_EQ(p["link"]["trajectories"]["published"].get<long>(), p["frames"]["processed"].get<long>());
  EXPECT_GT(p["link"]["joint_states_received"].get<long>(), 100);

  // No valid keystore: exit 2 naming the file, nothing written, never an open link.
  fs::remove(ours / "enclaves/sonopath/control/permissions.p7s");
  const auto refused =
      sonopath::test::runBinary(g_binary, "control --no-realtime --backend kinematic --duration 2" + d +
                                              security + " --out " + out("refused"));
  EXPECT_EQ(refused.code, 2) << refused.output;
  EXPECT_NE(refused.output.find("enclaves/sonopath/control/permissions.p7s"), std::string::npos)
      << refused.output;
  EXPECT_FALSE(fs::exists(out("refused")));
}

// Encryption on the wire: a packet capture on the loopback sees the talker's trajectory frame (x =
// 0.4817263549 m, dds_rogue's marker) in the clear on an open link, and nowhere once the link is secured,
// while the control node receives the same messages.
TEST(TwoNodes, TheSecuredLinkCarriesNoPlaintextPose) {
  ASSERT_FALSE(g_rogue.empty() || g_sniffer.empty()) << "the test needs dds_rogue and loopback_sniffer";
  TempDir dir;
  const int domain = domainFor(7);
  const auto ks = dir.path() / "keystore";
  makeKeystore(ks, domain);
  const auto run = [&](const std::string& name, const std::string& security, const std::string& talker) {
    const auto control = dir.path() / (name + "-control");
    const auto sniff = dir.path() / (name + "-sniff.json"), talk = dir.path() / (name + "-talk.json");
    const auto r = sonopath::test::runCommand(
        "(" + g_sniffer + " 6 0.4817263549 > " + sniff.string() + " & s=$!; sleep 0.5; " + g_binary +
        " control --no-realtime --backend kinematic --duration 5 --domain " + std::to_string(domain) +
        security + " --out " + control.string() + " & c=$!; sleep 1; " + g_rogue + " " +
        std::to_string(domain) + " 2" + talker + " > " + talk.string() +
        "; wait $c; rc=$?; wait $s; echo control=$rc sniffer=$?)");
    EXPECT_NE(r.output.find("control=0 sniffer=0"), std::string::npos) << r.output;
    const auto lines = sonopath::test::readText(sniff);
    const auto j = nlohmann::json::parse(lines.substr(lines.rfind('{')));
    const auto t = jsonOf(talk);
    const auto c = jsonOf(control / "control_summary.json");
    EXPECT_EQ(t["writer_matched"].get<long>(), 1) << t.dump();
    EXPECT_GT(c["link"]["trajectories"]["received"].get<long>(), 20) << c["link"].dump();
    EXPECT_GT(j["frames"].get<long>(), 100) << j.dump();
    std::cout << name << ": " << j.dump() << "; control received " << c["link"]["trajectories"]["received"]
              << '\n';
    return j["found"].get<long>();
  };
  EXPECT_GT(run("open", "", ""), 20);  // the capture does see what is sent in the clear
  EXPECT_EQ(run("secured", " --security " + ks.string(), " " + ks.string() + " /sonopath/camera"), 0);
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
  ASSERT_EQ(p["frames"]["dropped"].get<long>(), 0) << "the replay dropped frames: this run compares nothing";
  EXPECT_GT(sameValidTrajectories(perceive / "trajectory.json", offline / "trajectory.json"),
            20);  // 31 of 60
}

// The camera node on the Azure Kinect ROS 2 driver's topics: the bundled sample played as the driver
// publishes a live camera gives process --causal's trajectories, frame by frame.
TEST(TwoNodes, TheAzureKinectDriversTopicsGiveWhatProcessGives) {
  ASSERT_FALSE(g_player.empty()) << "the test needs k4a_driver_player as its second argument";
  TempDir dir;
  const int domain = domainFor(5);
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const std::string settings =
      " --set perception.method=fast --set perception.scan_frame.max_azimuth_sigma_rad=0.07";
  const auto perceive = dir.path() / "perceive", offline = dir.path() / "process";
  const auto r = sonopath::test::runCommand(
      "(" + g_player + " " + sample + " " + std::to_string(domain) + " 2 3 & d=$!; " + g_binary +
      " perceive --source ros2 --recording-config " + sample + "/recording.yaml" + settings + " --domain " +
      std::to_string(domain) + " --out " + perceive.string() +
      " & p=$!; wait $d; rd=$?; sleep 1; kill -INT $p; " + "wait $p; echo driver=$rd perceive=$?)");
  ASSERT_NE(r.output.find("driver=0 perceive=0"), std::string::npos) << r.output;
  const auto offline_run = sonopath::test::runBinary(
      g_binary, "process " + sample + " --causal" + settings + " --out " + offline.string());
  ASSERT_EQ(offline_run.code, 0) << offline_run.output;
  const auto p = jsonOf(perceive / "perceive_summary.json");
  EXPECT_EQ(p["driver"]["frames"].get<long>(), 60) << p.dump(1);
  EXPECT_EQ(p["driver"]["frames_without_bodies"].get<long>(), 0);
  ASSERT_EQ(p["frames"]["dropped"].get<long>(), 0) << "perception dropped frames: this run compares nothing";
  EXPECT_GT(sameValidTrajectories(perceive / "trajectory.json", offline / "trajectory.json"), 20);
}

// The camera node crashes mid-scan (SIGKILL: no goodbye) and is started again: the controller goes to waiting
// once the reference is stale and scans again on the new node's trajectories, without a stop. On a neck
// phantom, so that what the probe does meanwhile is the controller's alone.
TEST(TwoNodes, ACrashedCameraNodeMeansWaitingThenScanningAgain) {
  TempDir dir;
  const std::string d = " --domain " + std::to_string(domainFor(4));
  const auto control = dir.path() / "control";
  const std::string perceive = g_binary + " perceive --source sim" + d + " --out ";
  // The kill's CLOCK_REALTIME, mapped onto the robot's clock through the control node's summary.
  const auto r = sonopath::test::runCommand(
      "(" + g_binary + " control --no-realtime --backend sim --scenario phantom --duration 26" + d +
      " --out " + control.string() + " & c=$!; " + perceive + (dir.path() / "p1").string() +
      " & p=$!; sleep 12; kill -9 $p; echo kill_at_ns=$(date +%s%N); sleep 3; " + perceive +
      (dir.path() / "p2").string() + " & p=$!; wait $c; rc=$?; kill -INT $p; wait $p; " +
      "echo control=$rc perceive=$?)");
  ASSERT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;
  const auto at = r.output.find("kill_at_ns=");
  ASSERT_NE(at, std::string::npos) << r.output;
  const auto c = jsonOf(control / "control_summary.json");
  // The robot's clock falls behind the wall's in the simulator: its zero drifts, linearly over the run, from
  // the first cycle's estimate to the last's.
  const double kill_rt = 1e-9 * std::stod(r.output.substr(at + 11));
  const double z0 = c["robot_clock_zero_realtime_s"]["first_cycle"].get<double>();
  const double z1 = c["robot_clock_zero_realtime_s"]["last_cycle"].get<double>();
  const double kill_s = (kill_rt - z0) / (1.0 + (z1 - z0) / c["duration_s"].get<double>());
  expectSafe(c);
  EXPECT_GE(c["stale_reference_events"].get<long>(), 1);
  // The modes after the kill, from log.csv: waiting within the staleness limit, then scanning again.
  const std::string log = sonopath::test::readText(control / "log.csv");
  std::istringstream in(log);
  std::string line;
  std::getline(in, line);  // the header
  std::optional<double> waiting_s, scanning_again_s;
  bool scanned_before = false;
  while (std::getline(in, line)) {
    const auto comma = line.find(',');
    const double t = std::stod(line.substr(0, comma));
    const std::string mode = line.substr(comma + 1, line.find(',', comma + 1) - comma - 1);
    if (t < kill_s) {
      scanned_before = scanned_before || mode == "scanning";
      continue;
    }
    if (!waiting_s && mode == "waiting") waiting_s = t;
    if (waiting_s && !scanning_again_s && mode == "scanning") scanning_again_s = t;
  }
  EXPECT_TRUE(scanned_before);
  ASSERT_TRUE(waiting_s.has_value()) << "no waiting after the kill at " << kill_s << " s";
  // navigation.stale_after_s = 0.5 (data/config/default.yaml) after the last frame, which is at most 1/30 s
  // before the kill; 0.1 s for the cycle that notices it.
  EXPECT_LE(*waiting_s - kill_s, 0.5 + 0.1);
  EXPECT_GE(*waiting_s - kill_s, -0.1);  // not before it (0.1 s: the clock mapping's slack)
  ASSERT_TRUE(scanning_again_s.has_value()) << "no scanning after the restart";
  // Scanning again on the second camera node's trajectories: the controller took some of them too.
  const auto p2 = jsonOf(dir.path() / "p2" / "perceive_summary.json");
  const long second = p2["link"]["trajectories"]["published"].get<long>();
  EXPECT_GT(second, 30);
  EXPECT_GT(c["link"]["trajectories"]["accepted"].get<long>(), second);
  EXPECT_EQ(c["link"]["trajectories"]["dropped"].get<long>(), 0);
  std::cout << "killed at " << kill_s << " s, waiting at " << *waiting_s << " s, scanning again at "
            << *scanning_again_s << " s (robot clock)\n";
}

// Two hosts of their own (network namespaces, tests/apps/netns_link.sh): 20 % of the robot host's incoming
// UDP dropped, 50 ms held on the trajectory's path. Reliable delivery retransmits, a few trajectories are
// superseded before they arrive (lost), the latency grows: the arm still reaches scanning, with no safety
// fault and no message dropped as bad. The figures are printed (docs/deployment.md).
TEST(TwoNodes, AcrossTwoHostsWithPacketLossAndDelay) {
  ASSERT_FALSE(g_netns_script.empty()) << "the test needs netns_link.sh as its third argument";
  TempDir dir;
  const auto r = sonopath::test::runCommand("bash " + g_netns_script + " " + g_binary + " " +
                                            dir.path().string() + " 20");
  if (r.code == 77) GTEST_SKIP() << r.output;
  ASSERT_NE(r.output.find("control=0 perceive=0"), std::string::npos) << r.output;
  const auto c = jsonOf(dir.path() / "control" / "control_summary.json");
  expectSafe(c);
  EXPECT_TRUE(c["scanning_reached"].get<bool>()) << c.dump(1);
  const auto& link = c["link"]["trajectories"];
  EXPECT_GT(link["accepted"].get<long>(), 100);
  EXPECT_EQ(link["dropped"].get<long>(), 0);
  std::cout << "20 % loss, 50 ms delay: accepted " << link["accepted"] << ", lost " << link["lost"]
            << ", frame → reference " << c["frame_to_reference_ms"].dump() << ", stale events "
            << c["stale_reference_events"] << '\n';
}

// Bad input: a node without its peer is a status, not a hang (the control node waits; its summary says no
// camera matched), Ctrl-C ends it with its summary written, and a bad domain is a usage error.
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
  // Ctrl-C: the arm to rest, the summary written, exit 0.
  const auto stopped = dir.path() / "stopped";
  const auto i =
      sonopath::test::runCommand("(" + g_binary + " control --no-realtime --backend kinematic --duration 60" +
                                 " --domain " + std::to_string(domainFor(3)) + " --out " + stopped.string() +
                                 " & c=$!; sleep 3; kill -INT $c; wait $c; echo exit=$?)");
  ASSERT_NE(i.output.find("exit=0"), std::string::npos) << i.output;
  EXPECT_TRUE(jsonOf(stopped / "control_summary.json")["interrupted"].get<bool>());
  const auto bad = sonopath::test::runBinary(
      g_binary, "control --backend kinematic --domain 999 --out " + (dir.path() / "x").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--domain"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir.path() / "x"));
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_binary = argv[1];
  if (argc > 2) g_player = argv[2];
  if (argc > 3) g_netns_script = argv[3];
  if (argc > 4) g_rogue = argv[4];
  if (argc > 5) g_sniffer = argv[5];
  return RUN_ALL_TESTS();
}
