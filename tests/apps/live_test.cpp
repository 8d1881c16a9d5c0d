// `sonopath live` as users run it: the threads in wall-clock time against the simulator and a recording, its
// faults, Ctrl-C and bad input. The binary arrives as the first argument (CTest passes it). These runs take
// their time in wall-clock seconds; their figures are in robot time or counts, never a wall-clock bound,
// except frame → reference latency, the issue's own figure.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using sonopath::test::TempDir;

namespace {

std::string g_binary;

sonopath::test::CommandResult run(const std::string& args) {
  return sonopath::test::runBinary(g_binary, args);
}

nlohmann::json summaryOf(const fs::path& dir) {
  return nlohmann::json::parse(sonopath::test::readText(dir / "live_summary.json"));
}

void expectSafe(const nlohmann::json& j) {
  EXPECT_EQ(j["nan_torques"].get<long>(), 0);
  EXPECT_EQ(j["torque_rate_violations"].get<long>(), 0);
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>()) << j["estop"].dump();
  EXPECT_LE(j["max_contact_force_N"].get<double>(), j["safety_force_limit_N"].get<double>());
}

// The last mode in log.csv.
std::string lastMode(const fs::path& log_csv) {
  const std::string text = sonopath::test::readText(log_csv);
  const auto last = text.find_last_of('\n', text.size() - 2);
  const std::string line = text.substr(last + 1);
  const auto a = line.find(',');
  return line.substr(a + 1, line.find(',', a + 1) - a - 1);
}

// A 60-s simulator run in the background that `signals` (shell, with $pid) interrupts once the run has said
// its handler is installed (at most 60 s of waiting for that line); the output ends with "exit=CODE".
sonopath::test::CommandResult interruptedRun(const fs::path& out, const std::string& signals) {
  const std::string err = out.string() + ".stderr";
  return sonopath::test::runCommand(
      "(" + g_binary + " live --source sim --scenario approach_only --duration 60 --out " + out.string() +
      " 2>" + err + " & pid=$!; for i in $(seq 3000); do grep -q 'live: running' " + err +
      " && break; sleep 0.02; done; " + signals + "; wait $pid; echo exit=$?; cat " + err + ")");
}

// One run with the three faults, shared by the tests of each, on a neck phantom (it never moves): what the
// probe does while its reference is stale is then the controller's doing alone, not the patient's.
const nlohmann::json& faultRun() {
  static TempDir dir;
  static nlohmann::json summary;
  if (summary.is_null()) {
    const auto r =
        run("live --source sim --scenario phantom --duration 24 --camera-blackout 9:2 "
            "--perception-stall 14:2 --skeleton-loss 19:2 --out " +
            (dir.path() / "out").string());
    EXPECT_EQ(r.code, 0) << r.output;
    summary = summaryOf(dir.path() / "out");
  }
  return summary;
}

// A fault during scanning: waiting within the staleness limit (0.5 s, data/config/default.yaml), the probe
// held within 5 mm of where waiting began, scanning again within 2 s once the reference is back. Until the
// reference is stale the arm scans on the predicted frame; that motion is reported (docs/live.md). With
// `source_resumes` the reference must be back within 2 s of the window's end too (a blackout or a stall leave
// perception's state as it was; after a skeleton loss it re-acquires the patient, which the held probe can
// hide: reported, docs/live.md).
void expectHeldAndResumed(const std::string& kind, bool source_resumes) {
  const auto& j = faultRun();
  expectSafe(j);
  const nlohmann::json* fault = nullptr;
  for (const auto& f : j["faults"])
    if (f["kind"] == kind) fault = &f;
  ASSERT_NE(fault, nullptr) << j["faults"].dump();
  const auto& f = *fault;
  EXPECT_TRUE(f["scanning_at_start"].get<bool>()) << f.dump();
  EXPECT_GE(f["waiting_after_s"].get<double>(), 0.0) << f.dump();
  EXPECT_LE(f["waiting_after_s"].get<double>(), 0.5 + 0.002) << f.dump();
  EXPECT_LE(f["hold_motion_mm"].get<double>(), 5.0) << f.dump();
  const double back = f["reference_after_s"].get<double>();
  if (source_resumes) {
    EXPECT_GE(back, 0.0) << f.dump();
    EXPECT_LE(back, 2.0) << f.dump();
  }
  if (back >= 0.0) {
    EXPECT_GE(f["scanning_after_s"].get<double>(), back) << f.dump();
    EXPECT_LE(f["scanning_after_s"].get<double>() - back, 2.0) << f.dump();
  }
}

}  // namespace

TEST(Live, SimulatorRunIsSafeAndTimely) {
  TempDir dir;
  const auto out = dir.path() / "out";
  const auto r = run("live --source sim --scenario approach_only --duration 20 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = summaryOf(out);
  expectSafe(j);
  EXPECT_TRUE(j["scanning_reached"].get<bool>());
  // Timing, asserted with a margin: ≥ 5 Hz of references over the 20 s (30 Hz unloaded) and the issue's own
  // figure, a median frame → reference latency ≤ 100 ms (55 ms unloaded:
  // docs/experiments/2026-12-17-live-mode.md).
  EXPECT_GT(j["frame_to_reference_ms"]["n"].get<long>(), 100);
  EXPECT_LE(j["frame_to_reference_ms"]["p50"].get<double>(), 100.0) << j["frame_to_reference_ms"].dump();
  EXPECT_GE(j["duration_s"].get<double>(), 20.0);
  EXPECT_GE(j["cycles"].get<long>(), 20000);
  EXPECT_EQ(j["log_dropped_cycles"].get<long>(), 0);
  EXPECT_GT(j["frames"]["valid"].get<long>(), 0);
  for (const char* f : {"log.csv", "frames.csv", "trajectory.json", "timeline.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_EQ(lastMode(out / "log.csv"), "waiting");  // brought to rest before it stopped
}

TEST(LiveFaults, CameraBlackoutHoldsTheProbeAndResumes) {
  expectHeldAndResumed("camera_blackout", true);
}

TEST(LiveFaults, PerceptionStallHoldsTheProbeAndResumes) {
  expectHeldAndResumed("perception_stall", true);
}

TEST(LiveFaults, SkeletonLossHoldsTheProbeAndResumes) {
  expectHeldAndResumed("skeleton_loss", false);
}

// Counted against the run's own camera rate (captured and blacked-out frames over the run), not a nominal
// 30 Hz: on a loaded machine the virtual camera renders slower, and the 2-s windows hold fewer frames.
TEST(LiveFaults, AreCounted) {
  const auto& j = faultRun();
  const auto& f = j["frames"];
  const double rate_hz = static_cast<double>(f["captured"].get<long>() + f["blacked_out"].get<long>()) /
                         j["duration_s"].get<double>();
  RecordProperty("camera_rate_hz", ::testing::PrintToString(rate_hz));
  ASSERT_GT(rate_hz, 5.0);
  EXPECT_GE(f["blacked_out"].get<double>(), 0.75 * 2.0 * rate_hz) << f.dump();  // the 2-s blackout
  EXPECT_LE(f["blacked_out"].get<double>(), 1.25 * 2.0 * rate_hz + 1.0) << f.dump();
  EXPECT_GE(f["dropped"].get<double>(), 0.75 * 2.0 * rate_hz - 1.0) << f.dump();  // the stall (the last kept)
  EXPECT_GE(j["stale_reference_events"].get<long>(), 3);
}

// The same pipeline as `process --causal` on the same frames: with --every-frame the camera holds each frame
// until perception takes it, so none is dropped however busy the machine (the logic under test, not the
// timing), and the valid frames and trajectories are process's. 8 s of robot time for the 2-s recording:
// perception may run 3× slower than the camera before the run ends first.
// (On this sample's restless head the live azimuth σ sits at 3–4°, over the default limit: a 4° limit, in
// both runs, gives the comparison valid frames to compare.)
TEST(Live, ReplayGivesWhatProcessGives) {
  TempDir dir;
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const auto live = dir.path() / "live", offline = dir.path() / "process";
  const std::string settings =
      " --set perception.method=fast --set perception.scan_frame.max_azimuth_sigma_rad=0.07 --out ";
  auto r = run("live --source " + sample + " --every-frame --duration 8" + settings + live.string());
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("process " + sample + " --causal" + settings + offline.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = summaryOf(live);
  EXPECT_EQ(j["backend"], "kinematic");
  EXPECT_EQ(j["frames"]["dropped"].get<long>(), 0);
  EXPECT_EQ(j["frames"]["processed"].get<long>(), 60);
  expectSafe(j);
  const auto a = nlohmann::json::parse(sonopath::test::readText(live / "trajectory.json"))["frames"];
  const auto b = nlohmann::json::parse(sonopath::test::readText(offline / "trajectory.json"))["frames"];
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
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(pa[k][c].get<double>(), pb[k][c].get<double>(), 1e-9) << "frame " << i;
  }
  EXPECT_EQ(j["frames"]["valid"].get<int>(), valid);
  EXPECT_GT(valid, 20);  // measured: 31 of 60
}

// SIGINT (Ctrl-C) and SIGTERM (a service manager's stop) alike: the arm brought to rest, everything written.
class LiveStop : public ::testing::TestWithParam<const char*> {};

TEST_P(LiveStop, BringsTheArmToRestAndWritesTheSummary) {
  TempDir dir;
  const auto out = dir.path() / "out";
  const auto r = interruptedRun(out, std::string("sleep 8; kill -") + GetParam() + " $pid");
  ASSERT_NE(r.output.find("exit=0"), std::string::npos) << r.output;
  const auto j = summaryOf(out);
  EXPECT_TRUE(j["interrupted"].get<bool>());
  EXPECT_LT(j["duration_s"].get<double>(), 20.0);
  EXPECT_GE(j["stop_requested_at_s"].get<double>(), 0.0);
  expectSafe(j);
  EXPECT_EQ(lastMode(out / "log.csv"), "waiting");
}

INSTANTIATE_TEST_SUITE_P(Live, LiveStop, ::testing::Values("INT", "TERM"));

// The first signal is the handler's: 0.1 s later the run is still winding down (the arm approaching, 4 s in,
// takes longer to come to rest); the second ends it at once with 130: no summary, no timeline (the streamed
// log stays as far as it was flushed). Measured against two
// broken handlers: one that ignores the second signal, and none at all for SIGINT (a background job then
// inherits SIG_IGN): both fail here.
TEST(Live, SecondInterruptExitsAtOnceWith130) {
  TempDir dir;
  const auto out = dir.path() / "out";
  const auto r = interruptedRun(
      out, "sleep 4; kill -INT $pid; sleep 0.1; kill -0 $pid && echo still-running; kill -INT $pid");
  EXPECT_NE(r.output.find("still-running"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exit=130"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "live_summary.json"));
  EXPECT_FALSE(fs::exists(out / "timeline.png"));
}

// Refused SCHED_FIFO (an unprivileged user): one warning, then the run goes on best effort.
TEST(Live, WithoutPrivilegesWarnsOnceAndRunsBestEffort) {
  if (getuid() != 0) GTEST_SKIP() << "needs root to run the command as an unprivileged user";
  TempDir dir;
  fs::permissions(dir.path(), fs::perms::all);  // writable for the unprivileged user
  const auto out = dir.path() / "out";
  const auto r = sonopath::test::runCommand(
      "setpriv --reuid=65534 --regid=65534 --clear-groups " + g_binary +
      " live --source sim --scenario approach_only --duration 2 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto first = r.output.find("warning: not real-time");
  ASSERT_NE(first, std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("warning:", first + 1), std::string::npos) << r.output;  // once
  const auto j = summaryOf(out);
  EXPECT_FALSE(j["realtime"].get<bool>());
  EXPECT_FALSE(j["realtime_detail"]["warning"].get<std::string>().empty());
  expectSafe(j);
}

TEST(Live, BadInputExitsWithTwoAndWritesNothing) {
  TempDir dir;
  const auto out = dir.path() / "out";
  const std::string o = " --out " + out.string();
  const std::string sim = "live --source sim --scenario approach_only";
  const std::map<std::string, std::string> cases = {
      {"live --source " + (dir.path() / "missing.mkv").string() + o, "missing.mkv"},
      {"live --source " + dir.path().string() + o, dir.path().string()},  // a directory, not a recording
      {sim + " --duration 0" + o, "--duration"},
      {sim + " --duration -3" + o, "--duration"},
      {sim + " --duration abc" + o, "--duration"},
      {sim + " --duration nan" + o, "--duration"},
      {sim + " --duration 1e300" + o, "--duration"},
      {sim + " --duration 0.001" + o, "--duration"},
      {"live --source sim --scenario carotid_restles" + o, "carotid_restles"},
      {"live --source sim" + o, "--scenario"},
      {sim + " --camera-blackout 5" + o, "--camera-blackout"},
      {sim + " --perception-stall 5:-1" + o, "--perception-stall"},
      {sim + " --skeleton-loss x:1" + o, "--skeleton-loss"},
      {sim + " --seed x" + o, "--seed"},
      {sim + " --set perception.trajectory.points=300" + o, "perception.trajectory.points"},
  };
  for (const auto& [args, named] : cases) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_binary = argv[1];  // absent while CTest only lists the tests
  return RUN_ALL_TESTS();
}
