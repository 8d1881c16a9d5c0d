// The sonopath binary as users run it. Its path arrives as the first argument (CTest passes it).

#include <gtest/gtest.h>

#include <pcl/io/pcd_io.h>
#include <pcl/io/ply_io.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "recording_fixture.hpp"
#include "run_command.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using sonopath::test::TempDir;

namespace {

std::string g_binary;

sonopath::test::CommandResult run(const std::string& args) {
  return sonopath::test::runBinary(g_binary, args);
}

// Standard deviation of ᴱf_z over the scanning cycles after t0_s, from a run's log.csv.
double scanningForceSpreadN(const fs::path& log_csv, double t0_s) {
  std::istringstream in(sonopath::test::readText(log_csv));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::istringstream h(line); std::getline(h, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    if (it == header.end()) throw std::runtime_error(log_csv.string() + " has no column " + name);
    return static_cast<std::size_t>(it - header.begin());
  };
  const std::size_t t_col = column("t_s"), mode_col = column("mode"), fz_col = column("fz_N");
  double n = 0, sum = 0, sum2 = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    for (std::istringstream row(line); std::getline(row, line, ',');) f.push_back(line);
    // (getline drops an empty last field: the flags column is often empty)
    if (f.size() <= std::max({t_col, mode_col, fz_col}) || f[mode_col] != "scanning" ||
        std::stod(f[t_col]) < t0_s)
      continue;
    const double fz = std::stod(f[fz_col]);
    ++n, sum += fz, sum2 += fz * fz;
  }
  return n > 1 ? std::sqrt(std::max(0.0, sum2 / n - (sum / n) * (sum / n))) : -1.0;
}

}  // namespace

TEST(Cli, UsageErrorsExitWithTwo) {
  auto r = run("");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("sonopath --help"), std::string::npos) << r.output;
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("process").code, 2);
  EXPECT_EQ(run("synth --scenario nope --out /tmp/x").code, 2);
  const auto bogus = run("process /tmp --out /tmp/y --bogus 1");
  EXPECT_EQ(bogus.code, 2);
  EXPECT_NE(bogus.output.find("--bogus"), std::string::npos) << bogus.output;
  EXPECT_NE(bogus.output.find("sonopath process --help"), std::string::npos) << bogus.output;
  EXPECT_EQ(run("--help").code, 0);
  const auto version = run("--version");
  EXPECT_EQ(version.code, 0);
  EXPECT_NE(version.output.find(SONOPATH_VERSION), std::string::npos) << version.output;
}

namespace {

// The subcommands `sonopath --help` lists, in order.
std::vector<std::string> subcommands(const std::string& help) {
  std::vector<std::string> out;
  std::istringstream lines(help.substr(help.find("Subcommands:")));
  std::string line;
  std::getline(lines, line);
  while (std::getline(lines, line) && line.rfind("  ", 0) == 0) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    out.push_back(word);
  }
  return out;
}

}  // namespace

// Each command has its own help: its options, with their defaults, and what it writes.
TEST(Cli, EveryCommandHasItsOwnHelp) {
  const auto commands = subcommands(run("--help").output);
  ASSERT_GE(commands.size(), 10u);
  for (const auto& command : commands) {
    if (command == "bench") continue;  // sonopath-bench's own subcommands, below
    const auto r = run(command + " --help");
    EXPECT_EQ(r.code, 0) << command << "\n" << r.output;
    EXPECT_NE(r.output.find("sonopath " + command + " [OPTIONS]"), std::string::npos) << r.output;
    EXPECT_TRUE(r.output.find("Writes ") != std::string::npos ||
                r.output.find("writes no file") != std::string::npos)
        << command << " does not say what it writes:\n"
        << r.output;
  }
  const auto process = run("process --help");
  for (const char* option : {"--set", "--bodies", "--config", "--out", "--causal", "RECORDING"})
    EXPECT_NE(process.output.find(option), std::string::npos) << option << "\n" << process.output;
#ifndef SONOPATH_SANITIZED  // sonopath-bench is not built with a sanitizer
  for (const char* subject : {"controller", "perception"}) {
    const auto r = run(std::string("bench ") + subject + " --help");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("--json"), std::string::npos) << r.output;
  }
#endif
  EXPECT_NE(run("campaign --help").output.find("--jobs INT:INT in [1 - 256]=1"), std::string::npos)
      << run("campaign --help").output;
}

// CLI11 checks numbers, files and choices, naming the option; a command's own checks do too. Exit 2.
TEST(Cli, UsageErrorsNameTheOption) {
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {"simulate --scenario carotid_restless --out /tmp/x --duration 1e9", "--duration"},
           {"simulate --scenario carotid_restless --out /tmp/x --seed -1", "--seed"},
           {"simulate --scenario nope --out /tmp/x", "--scenario"},
           {"process /no/such/recording --out /tmp/x", "RECORDING"},
           {"process /tmp --out /tmp/x --config /no/such.yaml", "--config"},
           {"process /tmp --out /tmp/x --show-frame two", "--show-frame"},
           {"synth --scenario static --out /tmp/x --side middle", "--side"},
           {"export /tmp --frame -3 --out /tmp/x.ply", "--frame"},
           {"model --q 1,2,3", "--q"},
           {"live --source sim --out /tmp/x", "--scenario"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << "\n" << r.output;
  }
}

// The two kinds of scenario are listed apart, each from its own table (a name may be in both: head_turn).
TEST(Cli, HelpListsRecordingAndClosedLoopScenariosApart) {
  const auto r = run("--help");
  ASSERT_EQ(r.code, 0);
  const auto recording = r.output.find("recording scenarios (synth):");
  const auto loop = r.output.find("closed-loop scenarios (simulate, live --source sim):");
  ASSERT_NE(recording, std::string::npos) << r.output;
  ASSERT_NE(loop, std::string::npos) << r.output;
  ASSERT_LT(recording, loop);
  for (const char* name : {"  static: ", "  look_away: ", "  head_turn: "}) {
    const auto at = r.output.find(name, recording);
    EXPECT_LT(at, loop) << name;
  }
  for (const char* name : {"  carotid_restless: ", "  grab_release: ", "  head_turn: "})
    EXPECT_NE(r.output.find(name, loop), std::string::npos) << name;
  // A bad name is answered with the names of its own kind.
  const auto bad = run("synth --scenario nope --out /tmp/x");
  EXPECT_NE(bad.output.find("look_away"), std::string::npos) << bad.output;
  EXPECT_EQ(bad.output.find("carotid_restless"), std::string::npos) << bad.output;
}

// The README's command list and the tool's help name the same commands: neither can gain one alone.
TEST(Cli, ReadmeListsTheCommandsTheHelpHas) {
  std::ifstream readme(std::string(sonopath::test::kDataDir) + "/../README.md");
  ASSERT_TRUE(readme) << "README.md";
  std::set<std::string> listed;
  for (std::string line; std::getline(readme, line);) {
    std::istringstream words(line);
    std::string first, command;
    if (words >> first >> command && first == "sonopath" && command.front() != '-') listed.insert(command);
  }
  const auto help = run("--help");
  ASSERT_EQ(help.code, 0);
  const auto commands = subcommands(help.output);
  EXPECT_EQ(listed, std::set<std::string>(commands.begin(), commands.end())) << help.output;
}

// `config --dump`: every value with where it came from; a typo or an out-of-range value is exit 2 naming it.
TEST(Cli, ConfigDumpShowsEachValueAndItsSource) {
  const auto r = run("config --dump --set perception.mls.search_radius_m=0.02");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("perception.mls.search_radius_m: 0.02"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("# --set perception.mls.search_radius_m=0.02"), std::string::npos);
  EXPECT_NE(r.output.find("task.f0_N: 12.5"), std::string::npos);
  EXPECT_NE(r.output.find("config/default.yaml"), std::string::npos);

  const auto typo = run("config --dump --set perception.mls.serach_radius_m=0.5");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.output.find("unknown key 'perception.mls.serach_radius_m'"), std::string::npos)
      << typo.output;
  EXPECT_NE(typo.output.find("did you mean 'perception.mls.search_radius_m'"), std::string::npos);
  const auto negative = run("config --dump --set perception.mls.search_radius_m=-0.5");
  EXPECT_EQ(negative.code, 2);
  EXPECT_NE(negative.output.find("perception.mls.search_radius_m is -0.5; it must be > 0"), std::string::npos)
      << negative.output;
  const auto tool = run("config --dump --set robot.tool.mass_kg=nan");
  EXPECT_EQ(tool.code, 2) << tool.output;
  EXPECT_NE(tool.output.find("robot.tool.mass_kg"), std::string::npos) << tool.output;
  EXPECT_EQ(run("config").code, 2);
}

// `config --schema`: the same keys as --dump, each with its default, type and range; nothing else is needed.
TEST(Cli, ConfigSchemaListsEveryKeyWithItsTypeAndRange) {
  const auto keys = [](const std::string& text) {
    std::set<std::string> out;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (const auto colon = line.find(':'); colon != std::string::npos && line[0] != '#')
        out.insert(line.substr(0, colon));
    return out;
  };
  const auto schema = run("config --schema");
  ASSERT_EQ(schema.code, 0) << schema.output;
  const auto dump = run("config --dump");
  ASSERT_EQ(dump.code, 0) << dump.output;
  EXPECT_GT(keys(schema.output).size(), 100u);
  EXPECT_EQ(keys(schema.output), keys(dump.output));
  EXPECT_NE(schema.output.find("task.r_p_m: 0.15"), std::string::npos) << schema.output;
  EXPECT_NE(schema.output.find("# number, > 0: a_p radius"), std::string::npos);
  EXPECT_NE(schema.output.find("control.hard_joint_limits: true"), std::string::npos);
  EXPECT_NE(schema.output.find("# true|false: "), std::string::npos);
  EXPECT_EQ(run("config --schema --dump").code, 2);
}

// The campaign's and the replay's options are range-checked before any episode runs; nothing is written.
TEST(Cli, CampaignOptionsAreCheckedFirst) {
  TempDir dir;
  const std::string out = " --out " + (dir.path() / "c").string();
  for (const auto& [args, named] : std::vector<std::pair<std::string, std::string>>{
           {"campaign --episodes 0" + out, "--episodes"},
           {"campaign --episodes 1e9" + out, "--episodes"},
           {"campaign --episodes 2 --jobs 0" + out, "--jobs"},
           {"campaign --episodes 2 --duration 0" + out, "--duration"},
           {"campaign --episodes 2 --seed -4" + out, "--seed"},
           {"campaign --episodes 2 --set control.safety.wrench_hold_cycles=99" + out, "wrench_hold_cycles"},
           {"simulate --episode-seed x" + out, "--episode-seed"},
           {"simulate --episode-seed 3 --scenario approach_only" + out, "--scenario"},
           {"simulate --episode-seed 3 --seed 4" + out, "--seed"}}) {
    const auto r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(dir.path() / "c")) << args;
  }
}

TEST(Cli, BadRecordingExitsWithTwoAndNamesTheFile) {
  TempDir dir;
  sonopath::test::writeMinimalRecording(dir.path() / "rec");
  cv::imwrite((dir.path() / "rec" / "depth" / "000000.png").string(),
              cv::Mat(576, 640, CV_8U, cv::Scalar(1)));
  const auto r = run("process " + (dir.path() / "rec").string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("000000.png"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("16-bit"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir.path() / "out"));  // nothing half-written, not even the folder
  const auto missing =
      run("process " + (dir.path() / "nothing").string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("does not exist"), std::string::npos);
}

// An --out that is a file, or lies under one, is refused before any work, naming the file.
TEST(Cli, OutputDirectoryInTheWayExitsWithTwo) {
  TempDir dir;
  sonopath::test::writeMinimalRecording(dir.path() / "rec");
  const auto file = dir.path() / "a_file";
  sonopath::test::writeText(file, "x");
  const std::string rec = (dir.path() / "rec").string();
  for (const auto& out : {file, file / "sub"}) {
    for (const std::string& cmd :
         std::vector<std::string>{"process " + rec + " --out ", "synth --scenario static --frames 2 --out ",
                                  "simulate --scenario approach_only --duration 1 --out ",
                                  "export " + rec + " --frame 0 --out "}) {
      const bool cloud = cmd.rfind("export", 0) == 0;
      const auto r = run(cmd + (cloud ? (out / "c.ply").string() : out.string()));
      EXPECT_EQ(r.code, 2) << cmd << out << "\n" << r.output;
      EXPECT_NE(r.output.find(file.string() + " is a file"), std::string::npos) << cmd << "\n" << r.output;
    }
  }
  EXPECT_EQ(sonopath::test::readText(file), "x");
}

TEST(Cli, BadConfigExitsWithTwo) {
  TempDir dir;
  sonopath::test::writeMinimalRecording(dir.path() / "rec");
  const auto r = run("process " + (dir.path() / "rec").string() + " --out " + (dir.path() / "out").string() +
                     " --set perception.mls.search_radius_m=-1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("search_radius_m"), std::string::npos) << r.output;
  // A size that would run away (2 GB and counting, before this check) is out of range, not a long run.
  const auto huge = run("process " + (dir.path() / "rec").string() + " --out " +
                        (dir.path() / "out").string() + " --set perception.trajectory.points=100000000");
  EXPECT_EQ(huge.code, 2) << huge.output;
  EXPECT_NE(huge.output.find("--set perception.trajectory.points=100000000: perception.trajectory.points is "
                             "100000000; it must be in [2, 10000]"),
            std::string::npos)
      << huge.output;  // the override named, not the file it overrides
}

TEST(Cli, SynthProcessEvaluateEndToEnd) {
  TempDir dir;
  const auto rec = (dir.path() / "rec").string(), out = (dir.path() / "out").string();
  auto r = run("synth --scenario static --frames 12 --seed 3 --out " + rec);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("process " + rec + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"trajectory.json", "summary.json", "depth_overlay.png", "neck_cloud.png",
                        "trajectories_over_time.png"})
    EXPECT_TRUE(fs::exists(fs::path(out) / f)) << f;
  const auto summary = nlohmann::json::parse(sonopath::test::readText(fs::path(out) / "summary.json"));
  EXPECT_EQ(summary["frames"], 12);
  // A still patient seen for 12 frames: all but the frames at the ends, whose scan-frame estimate has the
  // fewest neighbours to smooth with, pass the 5-mm origin limit (measured: 11, the last one out).
  EXPECT_GE(summary["valid_frames"].get<int>(), 10);
  EXPECT_EQ(summary["smoothing"], "whole_recording");
  EXPECT_GT(summary["median_ms_per_frame"].get<double>(), 0.0);
  EXPECT_TRUE(summary["stage_median_ms"].contains("mls"));
  // Offline the head is registered in the first pass, and its time is still each frame's.
  EXPECT_GT(summary["stage_median_ms"]["head"].get<double>(), 0.0);
  EXPECT_EQ(cv::imread((fs::path(out) / "neck_cloud.png").string()).cols, 1040);
  r = run("evaluate " + out + " --truth " + rec + "/ground_truth.json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("skin to true surface"), std::string::npos);
  // Against the synthetic truth: no frame valid but wrong, the skin within the depth noise (σ ≈ 1–2 mm at
  // 0.85 m, averaged over each fit's hundreds of points: measured 0.09 mm RMS), the scan frame within the
  // false-valid limits (10 mm, 5°) by a wide margin.
  const auto eval = nlohmann::json::parse(sonopath::test::readText(fs::path(out) / "evaluation.json"));
  EXPECT_EQ(eval["valid_frames"], summary["valid_frames"]);
  EXPECT_EQ(eval["false_valid_frames"], 0);
  EXPECT_LT(eval["skin_rms_mm"].get<double>(), 0.3);
  EXPECT_LT(eval["origin_error_mm"]["max"].get<double>(), 3.0);
  EXPECT_LT(eval["azimuth_error_deg"]["max"].get<double>(), 3.5);
}

TEST(Cli, BundledSampleIsWhatTheDemoProcesses) {
  TempDir dir;
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const auto out = (dir.path() / "demo").string();
  auto r = run("process " + sample + " --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("evaluate " + out + " --truth " + sample + "/ground_truth.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto eval = nlohmann::json::parse(sonopath::test::readText(fs::path(out) / "evaluation.json"));
  EXPECT_EQ(eval["false_valid_frames"], 0);
  EXPECT_GT(eval["valid_frames"].get<int>(), 30);
  EXPECT_LT(eval["skin_rms_mm"].get<double>(), 1.5);

  // The fast path on the same sample (measured: 54 valid of 60, skin 0.17 mm RMS, the reference 47), with its
  // neck picture drawn from the unsmoothed cloud.
  const auto fast = (dir.path() / "fast").string();
  r = run("process " + sample + " --out " + fast + " --set perception.method=fast");
  ASSERT_EQ(r.code, 0) << r.output;
  r = run("evaluate " + fast + " --truth " + sample + "/ground_truth.json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto fast_eval = nlohmann::json::parse(sonopath::test::readText(fs::path(fast) / "evaluation.json"));
  EXPECT_GE(fast_eval["valid_frames"].get<int>(), eval["valid_frames"].get<int>());
  EXPECT_LT(fast_eval["skin_rms_mm"].get<double>(), 1.5);
  EXPECT_EQ(cv::imread((fs::path(fast) / "neck_cloud.png").string()).cols, 1040);
  EXPECT_EQ(run("process " + sample + " --out " + fast + " --set perception.method=quick").code, 2);
}

// The real Azure Kinect file as it comes from k4arecorder: processed straight from the .mkv (no person in it:
// "no patient"), pictures on depth and on colour, the frame exported to PLY/PCD.
TEST(Cli, RealKinectRecording) {
  TempDir dir;
  const std::string rec = std::string(sonopath::test::kRealK4aDir) + "/recording.mkv";
  const auto out = dir.path() / "out";
  auto r = run("process " + rec + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto summary = nlohmann::json::parse(sonopath::test::readText(out / "summary.json"));
  EXPECT_EQ(summary["frames"], 1);
  EXPECT_EQ(summary["valid_frames"], 0);
  EXPECT_EQ(summary["invalid_reasons"], nlohmann::json({{"no_patient", 1}}));
  EXPECT_EQ(cv::imread((out / "depth_overlay.png").string()).cols, 640);
  EXPECT_EQ(cv::imread((out / "colour_overlay.png").string()).size(), cv::Size(1280, 720));

  const cv::Mat depth =
      cv::imread(std::string(sonopath::test::kRealK4aDir) + "/depth/000000.png", cv::IMREAD_UNCHANGED);
  const auto ply = dir.path() / "cloud.ply";
  r = run("export " + rec + " --frame 0 --out " + ply.string());
  ASSERT_EQ(r.code, 0) << r.output;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  ASSERT_EQ(pcl::io::loadPLYFile(ply.string(), cloud), 0);
  EXPECT_EQ(static_cast<int>(cloud.size()), cv::countNonZero(depth));  // every pixel with a return, no other
  const auto [lo, hi] =
      std::minmax_element(cloud.begin(), cloud.end(), [](auto& a, auto& b) { return a.z < b.z; });
  EXPECT_NEAR(lo->z, 0.165, 1e-6);  // metres: the nearest return is 165 mm
  EXPECT_NEAR(hi->z, 3.690, 1e-6);

  const auto pcd = dir.path() / "cloud.pcd";
  ASSERT_EQ(run("export " + rec + " --frame 0 --out " + pcd.string()).code, 0);
  pcl::PointCloud<pcl::PointXYZ> same;
  ASSERT_EQ(pcl::io::loadPCDFile(pcd.string(), same), 0);
  EXPECT_EQ(same.size(), cloud.size());

  const auto coloured = dir.path() / "coloured.ply";
  r = run("export " + rec + " --frame 0 --colour --out " + coloured.string());
  ASSERT_EQ(r.code, 0) << r.output;
  pcl::PointCloud<pcl::PointXYZRGB> rgb;
  ASSERT_EQ(pcl::io::loadPLYFile(coloured.string(), rgb), 0);
  EXPECT_EQ(rgb.size(), cloud.size());
  const auto lit = std::count_if(rgb.begin(), rgb.end(), [](auto& p) { return p.r + p.g + p.b > 60; });
  EXPECT_GT(lit, static_cast<long>(rgb.size()) * 3 / 4);
}

TEST(Cli, BadKinectFilesExitWithTwo) {
  TempDir dir;
  const std::string rec = std::string(sonopath::test::kRealK4aDir) + "/recording.mkv";
  const auto cut = dir.path() / "cut.mkv";
  sonopath::test::writeText(cut, sonopath::test::readText(rec).substr(0, 900000));
  auto r = run("process " + cut.string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("truncated"), std::string::npos) << r.output;
  EXPECT_EQ(run("export " + cut.string() + " --frame 0 --out " + (dir.path() / "c.ply").string()).code, 2);

  const auto bodies = dir.path() / "bodies.json";
  sonopath::perception::BodyFrame other;
  other.timestamp_usec = 12345;  // not this recording's clock
  sonopath::perception::writeBodyTrackingJson(bodies.string(), {other}, "other.mkv");
  r = run("process " + rec + " --bodies " + bodies.string() + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("timestamp_usec 12345"), std::string::npos) << r.output;

  EXPECT_EQ(run("export " + rec + " --frame 1 --out " + (dir.path() / "c.ply").string()).code, 2);
  EXPECT_EQ(run("export " + rec + " --frame 0 --out " + (dir.path() / "c.xyz").string()).code, 2);
  EXPECT_EQ(run("export " + rec + " --out " + (dir.path() / "c.ply").string()).code, 2);
}

// `sonopath model` at the home pose: the flange where the DH chain puts it (docs/sources.md), the probe tip
// 15 cm below, M symmetric; bad joint vectors are usage errors.
TEST(Cli, ModelPrintsTheRobotAtAState) {
  const auto r = run("model --q 0,0,0,-1.5707963267948966,0,1.5707963267948966,-0.7853981633974483 --json");
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  const auto flange = j["flange"]["position_m"].get<std::vector<double>>();
  EXPECT_NEAR(flange[0], 0.5545, 1e-4);
  EXPECT_NEAR(flange[1], 0.0, 1e-4);
  EXPECT_NEAR(flange[2], 0.6245, 1e-4);
  EXPECT_NEAR(j["tcp"]["position_m"][2].get<double>(), 0.6245 - 0.15, 1e-4);  // probe pointing down
  ASSERT_EQ(j["jacobian"].size(), 6u);
  ASSERT_EQ(j["mass_matrix"].size(), 7u);
  for (int a = 0; a < 7; ++a)
    for (int b = 0; b < 7; ++b) EXPECT_DOUBLE_EQ(j["mass_matrix"][a][b], j["mass_matrix"][b][a]);
  EXPECT_GT(std::abs(j["gravity_Nm"][1].get<double>()), 1.0);  // the shoulder carries the arm
  EXPECT_TRUE(j["joints_outside_limits"].empty());

  const auto text = run("model --q 0,0,0,-1.57,0,1.57,-0.78 --dq 0.1,0,0,0,0,0,0");
  EXPECT_EQ(text.code, 0) << text.output;
  EXPECT_NE(text.output.find("g(q)"), std::string::npos);
  EXPECT_EQ(run("model --q 1,2,3").code, 2);
  EXPECT_EQ(run("model --q 0,0,0,x,0,0,0").code, 2);
  EXPECT_EQ(run("model --q 0,0,0,-1.57,0,1.57,-0.78 --dq 1").code, 2);
  const auto outside = run("model --q 0,0,0,0,0,1.57,0 --json");
  EXPECT_EQ(outside.code, 0);
  EXPECT_NE(outside.output.find("outside"), std::string::npos);  // q4 = 0 is beyond its limit: said
  EXPECT_EQ(run("model --q 0,0,0,-1.57,0,1.57,-0.78 --set robot.urdf=robots/none.urdf").code, 2);
}

// The bench's JSON has the keys of issue 4 and counts the allocations (0 in the 1 kHz cycle). Times are
// reported, not asserted: the machines are shared.
TEST(Cli, BenchControllerWritesItsFigures) {
#ifdef SONOPATH_SANITIZED
  GTEST_SKIP() << "sonopath-bench replaces malloc to count allocations: not built with a sanitizer";
#endif
  TempDir dir;
  const auto file = (dir.path() / "bench.json").string();
  const auto r = run("bench controller --steps 5000 --json " + file);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(sonopath::test::readText(file));
  for (const char* key : {"median", "p99", "p999", "max"})
    EXPECT_GT(j["controller_step_us"][key].get<double>(), 0.0) << key;
  EXPECT_LE(j["controller_step_us"]["median"].get<double>(), j["controller_step_us"]["max"].get<double>());
  EXPECT_EQ(j["allocations_per_step"].get<double>(), 0.0);
  EXPECT_EQ(j["scanning_fraction"].get<double>(), 1.0);
  EXPECT_EQ(run("bench robot").code, 2);
  const auto few = run("bench controller --steps 10");
  EXPECT_EQ(few.code, 2);
  EXPECT_NE(few.output.find("--steps"), std::string::npos) << few.output;
}

// Both perception methods on the same frames of the bundled sample: the keys of issue 15, the accuracy
// against its ground truth, and no allocation per frame on the fast path. Times are reported, not asserted.
TEST(Cli, BenchPerceptionComparesBothMethods) {
#ifdef SONOPATH_SANITIZED
  GTEST_SKIP() << "sonopath-bench replaces malloc to count allocations: not built with a sanitizer";
#endif
  TempDir dir;
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  const auto file = (dir.path() / "bench.json").string();
  const auto r = run("bench perception " + sample + " --frames 10 --json " + file);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(sonopath::test::readText(file));
  EXPECT_EQ(j["frames"], 10);
  for (const char* method : {"reference", "fast"}) {
    const auto& m = j[method];
    EXPECT_GT(m["total_ms"]["median"].get<double>(), 0.0) << method;
    EXPECT_LE(m["total_ms"]["median"].get<double>(), m["total_ms"]["p99"].get<double>()) << method;
    for (const char* stage : {"head", "scan_frame", "cylinder_crop", "neck_cylinder"})
      EXPECT_TRUE(m["stages_ms"].contains(stage)) << stage;
    EXPECT_GT(m["valid_frames"].get<int>(), 3) << method;
    EXPECT_LT(m["rms_mm"].get<double>(), 0.5) << method;
    EXPECT_LT(m["normal_median_deg"].get<double>(), 2.0) << method;
    EXPECT_EQ(m["false_valid_frames"], 0) << method;
  }
  EXPECT_TRUE(j["reference"]["stages_ms"].contains("mls"));
  EXPECT_TRUE(j["fast"]["stages_ms"].contains("scan_line_fit"));
  // The speed-up is what it says: the two medians' ratio in this run (its size is the benchmark's to report).
  EXPECT_NEAR(
      j["speedup_median"].get<double>(),
      j["reference"]["total_ms"]["median"].get<double>() / j["fast"]["total_ms"]["median"].get<double>(),
      1e-6 * j["speedup_median"].get<double>());
  EXPECT_EQ(j["allocations_per_frame"]["fast"].get<double>(), 0.0);
  EXPECT_GT(j["allocations_per_frame"]["reference"].get<double>(), 0.0);  // the count does count
  EXPECT_LE(j["fast_vs_reference"]["skin_mm"]["max"].get<double>(), 0.5);
  EXPECT_EQ(run("bench perception " + sample + " --frames 0").code, 2);
  EXPECT_EQ(run("bench perception").code, 2);
  EXPECT_EQ(run("bench perception " + (dir.path() / "missing").string()).code, 2);
  EXPECT_EQ(run("bench perception " + sample + " --steps 10").code, 2);
}

// The closed loop, short: approach, contact and settled scanning with the real perception in the loop; the
// safety keys hold and every output is written.
TEST(Cli, SimulateShortScenarioIsSafe) {
  TempDir dir;
  const auto out = dir.path() / "sim";
  const auto r = run("simulate --scenario approach_only --duration 10 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(sonopath::test::readText(out / "summary.json"));
  EXPECT_FALSE(j["estop"]["stopped"].get<bool>()) << j["estop"].dump();
  EXPECT_LE(j["max_contact_force_N"].get<double>(), j["safety_force_limit_N"].get<double>());
  EXPECT_EQ(j["torque_rate_violations"].get<int>(), 0);
  EXPECT_EQ(j["nan_torques"].get<int>(), 0);
  EXPECT_GT(j["scanning"]["seconds"].get<double>(), 1.0);
  EXPECT_GE(j["scanning"]["mean_fz_N"].get<double>(), 8.0);
  EXPECT_LE(j["scanning"]["mean_fz_N"].get<double>(), 12.0);
  EXPECT_LE(j["scanning"]["max_err_m"].get<double>(), 0.04);
  EXPECT_GT(j["realtime_factor"].get<double>(), 0.0);
  // The fast perception path gives a trajectory on nearly every frame whose scan frame estimate is trusted,
  // probe in view or not (the reference pipeline managed ≈ 1 in 5 while scanning).
  const auto& p = j["perception"];
  const auto& reasons = p["invalid_reasons"];
  const int patient_frames = p["frames"].get<int>() - reasons.value("no_patient", 0) -
                             reasons.value("origin_uncertain", 0) - reasons.value("azimuth_uncertain", 0) -
                             reasons.value("not_processed", 0);
  EXPECT_GE(p["valid_frames"].get<int>(), 0.9 * patient_frames) << p.dump();
  for (const char* f : {"log.csv", "timeline.png", "snapshots.png"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // Deterministic for a seed: the same run again logs the same cycles, byte for byte.
  const auto again = dir.path() / "again";
  ASSERT_EQ(run("simulate --scenario approach_only --duration 10 --out " + again.string()).code, 0);
  EXPECT_EQ(sonopath::test::readText(out / "log.csv"), sonopath::test::readText(again / "log.csv"));
  const cv::Mat timeline = cv::imread((out / "timeline.png").string());
  EXPECT_EQ(timeline.cols, 1400);
  EXPECT_EQ(run("simulate --scenario nope --out " + out.string()).code, 2);
  EXPECT_EQ(run("simulate --scenario approach_only --duration -1 --out " + out.string()).code, 2);
  // Shorter than the first snapshot: no snapshots.png, and none announced.
  const auto brief = dir.path() / "brief";
  const auto short_run = run("simulate --scenario approach_only --duration 0.2 --out " + brief.string());
  ASSERT_EQ(short_run.code, 0) << short_run.output;
  EXPECT_EQ(short_run.output.find("snapshots.png"), std::string::npos) << short_run.output;
  EXPECT_FALSE(fs::exists(brief / "snapshots.png"));
  EXPECT_TRUE(fs::exists(brief / "timeline.png"));
  for (const char* d : {"1e9", "1e300", "0.001"}) {  // out of memory, or no cycle to draw
    const auto bad = dir.path() / "bad";
    const auto r =
        run("simulate --scenario approach_only --duration " + std::string(d) + " --out " + bad.string());
    EXPECT_EQ(r.code, 2) << d << "\n" << r.output;
    EXPECT_NE(r.output.find("--duration: '" + std::string(d) + "' is not a number in [0.1, 3600]"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(bad)) << d;
  }
  EXPECT_EQ(run("simulate --scenario approach_only --out " + out.string() +
                " --set simulation.sensor.force_noise_N=-1")
                .code,
            2);
}

// The scan frame's two steadiers in the loop, on the same still patient: the rigid segments
// (rigid_segment.hpp) and the frame anchor (scan_frame_anchor.hpp). Without the segments the skeleton's
// jitter keeps the frame estimate's σ over its limits at this joint noise, and it is never trusted: no scan;
// without the anchor, the frame wanders more and navigation carries x_d, and the force, with it.
TEST(Cli, SteadyScanFrameSteadiesTheScanningForce) {
  TempDir dir;
  const std::string scan = "simulate --scenario approach_only --duration 20 --out ";
  const auto spreadN = [&](const std::string& name, const std::string& settings) {
    const auto out = dir.path() / name;
    EXPECT_EQ(run(scan + out.string() + settings).code, 0) << name;
    return scanningForceSpreadN(out / "log.csv", 10.0);
  };
  const double both = spreadN("both", "");
  const double segments = spreadN("segments", " --set perception.frame_anchor.time_constant_s=0");
  const double neither = spreadN("neither",
                                 " --set perception.frame_anchor.time_constant_s=0"
                                 " --set perception.rigid_segments.shape_time_constant_s=0");
  ASSERT_GT(both, 0.0);
  ASSERT_GT(segments, 0.0);
  EXPECT_LT(neither, 0.0) << "scanned without the rigid segments";  // no scanning sample
  EXPECT_LT(both, segments) << both << " vs " << segments << " N";
  const auto summary = nlohmann::json::parse(sonopath::test::readText(dir.path() / "both" / "summary.json"));
  EXPECT_LE(summary["scanning"]["max_af"].get<double>(), 0.3);
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_binary = argv[1];  // absent while CTest only lists the tests
  return RUN_ALL_TESTS();
}
