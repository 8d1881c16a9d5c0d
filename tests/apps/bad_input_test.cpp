// Every family of bad input a user can hand the CLI, as one table: each case must exit 2 with a message that
// holds the words written with it (the file, option or key at fault and what is wrong), and leave nothing
// behind (no new file or folder anywhere in its temporary folder). docs/bad-inputs.md, the table of what the
// user sees, is generated from the runs: with SONOPATH_WRITE_BAD_INPUT_TABLE=1 the test rewrites it;
// otherwise it fails when the doc has drifted (the doc's freshness, not the cases' expectation).
// The sonopath binary arrives as the first argument (CTest passes it).

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "k4a_mkv_writer.hpp"
#include "recording_fixture.hpp"
#include "run_command.hpp"
#include "test_paths.hpp"

namespace fs = std::filesystem;
using sonopath::test::readText;
using sonopath::test::TempDir;
using sonopath::test::writeText;

namespace {

std::string g_binary;

struct Case {
  std::string family;                                 // a heading of the table
  std::string input;                                  // what is wrong, in words
  std::function<std::string(const fs::path&)> setup;  // writes the inputs under DIR; returns the arguments
  // Written by hand, never read back from a run: the message must contain each (the culprit — file, option
  // or key — and what is wrong with it); $DIR is the case's folder.
  std::vector<std::string> words;
};

std::string replaceAll(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

std::set<std::string> listing(const fs::path& dir) {
  std::set<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) files.insert(e.path().string());
  return files;
}

// A directory recording in DIR/rec (calibration, body_tracking.json, depth/*.png).
std::string rec(const fs::path& dir, int frames = 2) {
  sonopath::test::writeMinimalRecording(dir / "rec", frames);
  return (dir / "rec").string();
}

std::string process(const fs::path& dir, const std::string& recording, const std::string& extra = "") {
  return "process " + recording + " --out " + (dir / "out").string() + extra;
}

// `process` of a recording whose recording.yaml is `yaml`.
auto processWithRecordingYaml(std::string yaml) {
  return [yaml](const fs::path& d) {
    const std::string r = rec(d);
    writeText(d / "rec" / "recording.yaml", yaml);
    return process(d, r);
  };
}

// A one-frame recording with its depth image replaced by a point cloud, clouds/000000.<ext>.
std::string cloudRec(const fs::path& dir, const std::string& ext, const std::string& bytes) {
  const std::string r = rec(dir, 1);
  fs::remove_all(dir / "rec" / "depth");
  fs::create_directories(dir / "rec" / "clouds");
  writeText(dir / "rec" / "clouds" / ("000000." + ext), bytes);
  return r;
}

std::string pcdHeader(const std::string& points) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH " + points +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA binary\n" + std::string(24, '\0');
}

std::string plyHeader(const std::string& vertices) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + vertices +
         "\nproperty float x\nproperty float y\nproperty float z\nend_header\n" + std::string(24, '\0');
}

// A valid 16-bit PNG whose IHDR announces width × height (CRC recomputed): the header of a huge image.
std::string pngAnnouncing(std::uint32_t width, std::uint32_t height) {
  std::vector<std::uint8_t> png;
  cv::imencode(".png", cv::Mat(4, 4, CV_16U, cv::Scalar(1000)), png);
  const auto put = [&](std::size_t at, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) png[at + i] = static_cast<std::uint8_t>(v >> (24 - 8 * i));  // big-endian
  };
  put(16, width), put(20, height);             // IHDR data starts after signature, length and type
  put(29, crc32(0, png.data() + 12, 4 + 13));  // CRC over type and data
  return {png.begin(), png.end()};
}

// `process` of a recording whose calibration.json has its depth camera's entry changed by `edit`.
auto processWithDepthCamera(std::function<void(nlohmann::json&)> edit) {
  return [edit](const fs::path& d) {
    const std::string r = rec(d);
    const auto f = d / "rec" / "calibration.json";
    auto j = nlohmann::json::parse(readText(f));
    for (auto& camera : j["CalibrationInformation"]["Cameras"])
      if (camera["Location"] == "CALIBRATION_CameraLocationD0") edit(camera);
    writeText(f, j.dump(1));
    return process(d, r);
  };
}

// body_tracking.json with the first frame's timestamp replaced (as text: the value may not fit a double).
std::string withFirstTimestamp(const fs::path& file, const std::string& value) {
  std::string text = readText(file);
  const auto colon = text.find(':', text.find("\"timestamp_usec\""));
  const auto end = text.find_first_of(",}\n", colon);
  return text.replace(colon + 1, end - colon - 1, " " + value);
}

// A k4arecorder-like MKV of two captures with a colour track; `jpeg` is each capture's colour image.
std::string mkv(const fs::path& dir, const std::vector<std::uint8_t>& jpeg, const std::string& mode) {
  sonopath::test::K4aMkvContent c;
  for (int i = 0; i < 2; ++i) {
    c.depth_mm.emplace_back(576, 640, CV_16UC1, cv::Scalar(1000));
    c.timestamps_usec.push_back(2000000 + 33333 * i);
    c.colour_jpeg.push_back(jpeg);
  }
  c.colour_mode = mode;
  c.calibration_json = readText(sonopath::test::kCalibrationFile);
  const auto path = (dir / "rec.mkv").string();
  sonopath::test::writeK4aMkv(path, c);
  return path;
}

std::vector<std::uint8_t> goodJpeg() {
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(90)), jpeg);
  return jpeg;
}

std::vector<Case> cases() {
  const auto p = [](const fs::path& d) { return process(d, rec(d)); };
  std::vector<Case> c;
  // --- command line
  c.push_back({"command line",
               "an unknown command",
               [](auto&) { return std::string("frobnicate"); },
               {"frobnicate", "unknown command"}});
  c.push_back({"command line",
               "an unknown option",
               [&](const fs::path& d) { return p(d) + " --bogus 1"; },
               {"--bogus", "not expected"}});
  c.push_back({"command line",
               "a missing --out",
               [](const fs::path& d) { return "process " + rec(d); },
               {"--out", "required"}});
  c.push_back(
      {"command line",
       "a frame index out of range",
       [](const fs::path& d) { return "export " + rec(d) + " --frame 7 --out " + (d / "c.ply").string(); },
       {"--frame", "0..1"}});
  for (const std::string v : {"1e9", "1e300", "0.001", "-1", "nan"})
    c.push_back({"command line",
                 "simulate --duration " + v,
                 [v](const fs::path& d) {
                   return "simulate --scenario approach_only --duration " + v + " --out " +
                          (d / "out").string();
                 },
                 {"--duration", "'" + v + "'", "[0.1, 3600]"}});
  c.push_back({"command line",
               "simulate --seed past 2^64",
               [](const fs::path& d) {
                 return "simulate --scenario approach_only --seed 99999999999999999999 --out " +
                        (d / "out").string();
               },
               {"--seed", "99999999999999999999", "[0, 18446744073709551615]"}});
  c.push_back({"command line",
               "an F/T bias drift with two components",
               [](const fs::path& d) {
                 return "simulate --scenario approach_only --ft-bias-drift 10:20:0.1,0.2 --out " +
                        (d / "out").string();
               },
               {"--ft-bias-drift", "10:20:0.1,0.2", "START:DURATION:X,Y,Z"}});
  c.push_back({"command line",
               "campaign --episodes 1e9",
               [](const fs::path& d) { return "campaign --episodes 1e9 --out " + (d / "out").string(); },
               {"--episodes", "1e9", "1 to 100000"}});
  c.push_back({"command line",
               "control --domain 999 (ROS 2 allows 0 to 232)",
               [](const fs::path& d) {
                 return "control --backend kinematic --domain 999 --out " + (d / "out").string();
               },
               {"--domain", "999", "0 to 232"}});
  c.push_back({"command line",
               "control --backend sim without a scenario",
               [](const fs::path& d) { return "control --backend sim --out " + (d / "out").string(); },
               {"--backend sim", "--scenario"}});
  c.push_back({"command line",
               "live --every-frame with the simulator as source",
               [](const fs::path& d) {
                 return "live --source sim --scenario approach_only --every-frame --out " +
                        (d / "out").string();
               },
               {"--every-frame", "recording source"}});
  c.push_back({"command line",
               "perceive from a recording that does not exist",
               [](const fs::path& d) {
                 return "perceive --source " + (d / "nothing").string() + " --out " + (d / "out").string();
               },
               {"$DIR/nothing", "no such recording"}});
  // --- configuration
  c.push_back({"configuration",
               "a typo in a --set key",
               [&](const fs::path& d) { return p(d) + " --set perception.mls.serach_radius_m=0.5"; },
               {"--set perception.mls.serach_radius_m=0.5", "unknown key",
                "did you mean 'perception.mls.search_radius_m'"}});
  c.push_back({"configuration",
               "a typo in a --config file",
               [](const fs::path& d) {
                 writeText(d / "my.yaml", "perception:\n  mls:\n    serach_radius_m: 0.5\n");
                 return process(d, rec(d), " --config " + (d / "my.yaml").string());
               },
               {"$DIR/my.yaml", "unknown key 'perception.mls.serach_radius_m'", "did you mean"}});
  c.push_back({"configuration",
               "a negative radius",
               [&](const fs::path& d) { return p(d) + " --set perception.mls.search_radius_m=-1"; },
               {"--set perception.mls.search_radius_m=-1", "must be > 0"}});
  c.push_back({"configuration",
               "NaN for a radius",
               [&](const fs::path& d) { return p(d) + " --set perception.mls.search_radius_m=nan"; },
               {"--set perception.mls.search_radius_m=nan", "'nan'", "finite"}});
  c.push_back({"configuration",
               "a size that would run away",
               [&](const fs::path& d) { return p(d) + " --set perception.trajectory.points=100000000"; },
               {"perception.trajectory.points", "100000000", "[2, 10000]"}});
  c.push_back({"configuration",
               "a joint-limit guard that leaves a joint no range",
               [](const fs::path& d) {
                 return "simulate --scenario approach_only --set control.joint_limit_guard_rad=1.6 --out " +
                        (d / "out").string();
               },
               {"control.joint_limit_guard_rad", "1.6", "joint 4", "no range"}});
  c.push_back({"configuration",
               "a joint speed bound at the safety's stop",
               [](const fs::path& d) {
                 return "simulate --scenario approach_only --set control.joint_speed_fraction=0.95 --out " +
                        (d / "out").string();
               },
               {"control.joint_speed_fraction", "0.95", "below control.safety.joint_velocity_fraction"}});
  c.push_back({"configuration",
               "a value where a section belongs",
               [&](const fs::path& d) { return p(d) + " --set perception.mls=0.02"; },
               {"--set perception.mls=0.02", "is a section"}});
  c.push_back({"configuration",
               "an empty --set value",
               [&](const fs::path& d) { return p(d) + " --set perception.mls.search_radius_m="; },
               {"--set perception.mls.search_radius_m=", "no value"}});
  c.push_back(
      {"configuration",
       "an unknown section by --set",
       [&](const fs::path& d) { return p(d) + " --set percepton.mls.search_radius_m=0.02"; },
       {"--set percepton.mls.search_radius_m=0.02", "unknown key 'percepton'", "did you mean 'perception'"}});
  c.push_back({"configuration",
               "--set without '='",
               [&](const fs::path& d) { return p(d) + " --set perception.mls.search_radius_m"; },
               {"--set perception.mls.search_radius_m", "key=value"}});
  c.push_back({"configuration",
               "--config is a directory",
               [](const fs::path& d) { return process(d, rec(d), " --config " + d.string()); },
               {"--config", "directory", "$DIR"}});
  c.push_back({"configuration",
               "--config is not YAML",
               [](const fs::path& d) {
                 writeText(d / "my.yaml", "perception: [1, 2\n");
                 return process(d, rec(d), " --config " + (d / "my.yaml").string());
               },
               {"$DIR/my.yaml", "invalid YAML"}});
  // --- recording directory
  c.push_back({"recording",
               "the recording does not exist",
               [](const fs::path& d) { return process(d, (d / "nothing").string()); },
               {"$DIR/nothing", "does not exist"}});
  c.push_back({"recording",
               "body_tracking.json is a directory",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 fs::remove(d / "rec" / "body_tracking.json");
                 fs::create_directory(d / "rec" / "body_tracking.json");
                 return process(d, r);
               },
               {"$DIR/rec/body_tracking.json", "directory"}});
  c.push_back({"recording",
               "recording.yaml is a directory",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 fs::create_directory(d / "rec" / "recording.yaml");
                 return process(d, r);
               },
               {"$DIR/rec/recording.yaml", "directory"}});
  c.push_back({"recording",
               "a typo in recording.yaml's artery_side",
               processWithRecordingYaml("artery_side: rihgt\n"),
               {"$DIR/rec/recording.yaml", "artery_side", "'rihgt'"}});
  c.push_back({"recording",
               "an unknown depth mode in recording.yaml",
               processWithRecordingYaml("depth_mode: NFOV_4K\n"),
               {"$DIR/rec/recording.yaml", "depth_mode", "NFOV_4K"}});
  c.push_back({"recording",
               "a misspelt key in recording.yaml",
               processWithRecordingYaml("artery_sde: left\n"),
               {"$DIR/rec/recording.yaml", "artery_sde", "did you mean 'artery_side'"}});
  c.push_back({"recording",
               "body_tracking.json cut short",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 const auto f = d / "rec" / "body_tracking.json";
                 const std::string text = readText(f);
                 writeText(f, text.substr(0, text.size() / 2));
                 return process(d, r);
               },
               {"$DIR/rec/body_tracking.json", "malformed JSON"}});
  c.push_back({"recording",
               "a body frame's timestamp_usec of -2^63",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 const auto f = d / "rec" / "body_tracking.json";
                 writeText(f, withFirstTimestamp(f, "-9223372036854775808"));
                 return process(d, r);
               },
               {"$DIR/rec/body_tracking.json", "frames[0].timestamp_usec", "-9223372036854775808"}});
  // ModelParameters: cx cy fx fy k1 …
  for (const auto& parameter : {std::pair<std::string, int>{"cx", 0}, {"k1", 4}})
    c.push_back(
        {"recording",
         "calibration.json's " + parameter.first + " of 1e300",
         processWithDepthCamera([index = parameter.second](nlohmann::json& camera) {
           camera["Intrinsics"]["ModelParameters"][index] = 1e300;
         }),
         {"$DIR/rec/calibration.json",
          "ModelParameters[" + std::to_string(parameter.second) + "] (" + parameter.first + ")", "1e+300"}});
  c.push_back({"recording",
               "calibration.json's SensorWidth of 1e20",
               processWithDepthCamera([](nlohmann::json& camera) { camera["SensorWidth"] = 1e20; }),
               {"$DIR/rec/calibration.json", "Cameras[0].SensorWidth", "whole number", "1e+20"}});
  c.push_back({"recording",
               "calibration.json's Location a number",
               processWithDepthCamera([](nlohmann::json& camera) { camera["Location"] = 5; }),
               {"$DIR/rec/calibration.json", "Cameras[0].Location", "must be a string", "is 5"}});
  c.push_back({"recording",
               "the depth folder is a file",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 fs::remove_all(d / "rec" / "depth");
                 writeText(d / "rec" / "depth", "x");
                 return process(d, r);
               },
               {"$DIR/rec", "depth/"}});
  c.push_back({"recording",
               "an 8-bit depth image",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 cv::imwrite((d / "rec" / "depth" / "000000.png").string(),
                             cv::Mat(576, 640, CV_8U, cv::Scalar(1)));
                 return process(d, r);
               },
               {"$DIR/rec/depth/000000.png", "16-bit", "8-bit"}});
  c.push_back({"recording",
               "a depth PNG announcing 60000 × 60000",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 writeText(d / "rec" / "depth" / "000000.png", pngAnnouncing(60000, 60000));
                 return process(d, r);
               },
               {"$DIR/rec/depth/000000.png", "60000x60000", "640x576"}});
  c.push_back({"recording",
               "a PCD of garbage",
               [](const fs::path& d) { return process(d, cloudRec(d, "pcd", "\x01garbage\xff\n\n")); },
               {"$DIR/rec/clouds/000000.pcd", "not a PCD"}});
  c.push_back({"recording",
               "an empty PCD",
               [](const fs::path& d) { return process(d, cloudRec(d, "pcd", "")); },
               {"$DIR/rec/clouds/000000.pcd", "empty file"}});
  c.push_back({"recording",
               "a PCD header announcing 4e9 points",
               [](const fs::path& d) { return process(d, cloudRec(d, "pcd", pcdHeader("4000000000"))); },
               {"$DIR/rec/clouds/000000.pcd", "4000000000 points", "24 bytes"}});
  c.push_back({"recording",
               "a PCD header announcing -5 points",
               [](const fs::path& d) { return process(d, cloudRec(d, "pcd", pcdHeader("-5"))); },
               {"$DIR/rec/clouds/000000.pcd", "WIDTH", "'-5'"}});
  c.push_back({"recording",
               "a PLY header announcing 4e9 vertices",
               [](const fs::path& d) { return process(d, cloudRec(d, "ply", plyHeader("4000000000"))); },
               {"$DIR/rec/clouds/000000.ply", "4000000000 points", "24 bytes"}});
  c.push_back({"recording",
               "a PLY header announcing -3 vertices",
               [](const fs::path& d) { return process(d, cloudRec(d, "ply", plyHeader("-3"))); },
               {"$DIR/rec/clouds/000000.ply", "element vertex", "'-3'"}});
  // --- Azure Kinect MKV
  c.push_back({"Kinect MKV",
               "cut inside its depth frame",
               [](const fs::path& d) {
                 const std::string real = std::string(sonopath::test::kRealK4aDir) + "/recording.mkv";
                 writeText(d / "cut.mkv", readText(real).substr(0, 900000));
                 return process(d, (d / "cut.mkv").string());
               },
               {"$DIR/cut.mkv", "DEPTH track", "truncated"}});
  c.push_back({"Kinect MKV",
               "a colour image that is not a JPEG",
               [](const fs::path& d) {
                 return process(d, mkv(d, std::vector<std::uint8_t>(4000, 0x5a), "MJPG_720P"));
               },
               {"$DIR/rec.mkv", "colour frame 0", "MJPG_720P"}});
  c.push_back({"Kinect MKV",
               "a colour mode no Azure Kinect has",
               [](const fs::path& d) { return process(d, mkv(d, goodJpeg(), "RGB_720P")); },
               {"$DIR/rec.mkv", "K4A_COLOR_MODE", "RGB_720P"}});
  c.push_back({"Kinect MKV",
               "colour frames of another size than their mode's",
               [](const fs::path& d) { return process(d, mkv(d, goodJpeg(), "NV12_720P")); },
               {"$DIR/rec.mkv", "colour frame 0", "expected 1382400"}});
  c.push_back({"Kinect MKV",
               "--bodies from another recording",
               [](const fs::path& d) {
                 const std::string r = rec(d);
                 const std::string real = std::string(sonopath::test::kRealK4aDir) + "/recording.mkv";
                 return process(d, real, " --bodies " + (d / "rec" / "body_tracking.json").string());
               },
               {"$DIR/rec/body_tracking.json", "another recording"}});
  // --- outputs
  c.push_back({"output",
               "--out is empty",
               [](const fs::path& d) { return "process " + rec(d) + " --out ''"; },
               {"--out", "''"}});
  c.push_back({"output",
               "--out is a file",
               [](const fs::path& d) {
                 writeText(d / "file", "x");
                 return "process " + rec(d) + " --out " + (d / "file").string();
               },
               {"$DIR/file", "$DIR/file is a file"}});
  c.push_back({"output",
               "--out lies under a file",
               [](const fs::path& d) {
                 writeText(d / "file", "x");
                 return "process " + rec(d) + " --out " + (d / "file" / "out").string();
               },
               {"$DIR/file/out", "$DIR/file is a file"}});
  c.push_back({"output",
               "--out cannot be created",
               [](const fs::path& d) { return "process " + rec(d) + " --out /proc/sonopath-out"; },
               {"/proc/sonopath-out", "cannot create"}});
  c.push_back({"output",
               "a cloud written to a full disk",
               [](const fs::path& d) {
                 fs::create_symlink("/dev/full", d / "full.ply");
                 return "export " + rec(d) + " --frame 0 --out " + (d / "full.ply").string();
               },
               {"$DIR/full.ply", "cannot write"}});
  c.push_back(
      {"output",
       "a cloud of another format than .ply or .pcd",
       [](const fs::path& d) { return "export " + rec(d) + " --frame 0 --out " + (d / "c.xyz").string(); },
       {"--out", ".ply or .pcd", "c.xyz"}});
  c.push_back({"output",
               "evaluate: a trajectory.json of garbage",
               [](const fs::path& d) {
                 fs::create_directories(d / "run");
                 writeText(d / "run" / "trajectory.json", "{\"frames\": [1, 2");
                 writeText(d / "truth.json", "{}");
                 return "evaluate " + (d / "run").string() + " --truth " + (d / "truth.json").string();
               },
               {"$DIR/run/trajectory.json", "malformed"}});
  return c;
}

// The error's line: the first of sonopath's lines that is not a note (nor the usage text after it).
std::string errorLine(const std::string& output) {
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("sonopath: ", 0) == 0 && line.rfind("sonopath: note:", 0) != 0) return line;
  return output.substr(0, output.find('\n'));
}

std::string markdownCell(std::string s) {
  return "`" + replaceAll(replaceAll(std::move(s), "|", "\\|"), "`", "'") + "`";
}

}  // namespace

TEST(BadInput, EveryCaseExitsWithTwoNamesTheCulpritAndWritesNothing) {
  std::ostringstream table;
  table
      << "# Bad input: what the user sees\n\n"
      << "Generated by tests/apps/bad_input_test.cpp (`BadInput.*`, run by `make test` in the plain and the\n"
      << "ASan + UBSan builds), which checks each row: exit code 2, a message naming the culprit, and no "
         "file\n"
      << "or folder written. `DIR` is the case's temporary folder, `DATA` the repository's data/. To "
         "refresh\n"
      << "after changing a message: `SONOPATH_WRITE_BAD_INPUT_TABLE=1 ctest -R BadInput` in build/.\n";
  std::string family;
  for (const Case& k : cases()) {
    TempDir dir;
    const fs::path d = fs::canonical(dir.path());
    const std::string args = k.setup(d);
    const auto before = listing(d);
    const auto r = sonopath::test::runBinary(g_binary, args);
    EXPECT_EQ(r.code, 2) << k.input << ": " << args << "\n" << r.output;
    const std::string message = errorLine(r.output);
    for (const auto& word : k.words)
      EXPECT_NE(message.find(replaceAll(word, "$DIR", d.string())), std::string::npos)
          << k.input << ": no \"" << word << "\" in\n"
          << r.output;
    EXPECT_EQ(listing(d), before) << k.input << ": " << args << " wrote files\n" << r.output;
    const auto clean = [&](const std::string& s) {
      return replaceAll(replaceAll(s, d.string(), "DIR"), sonopath::test::kDataDir, "DATA");
    };
    if (k.family != family) {
      family = k.family;
      table << "\n## " << family << "\n\n| bad input | command | exit | message |\n|---|---|---|---|\n";
    }
    table << "| " << k.input << " | " << markdownCell("sonopath " + clean(args)) << " | " << r.code << " | "
          << markdownCell(clean(message)) << " |\n";
  }
  const fs::path doc = fs::path(sonopath::test::kDocsDir) / "bad-inputs.md";
  if (std::getenv("SONOPATH_WRITE_BAD_INPUT_TABLE")) {
    writeText(doc, table.str());
  } else {
    EXPECT_EQ(readText(doc), table.str())
        << doc
        << " is not what the cases give: SONOPATH_WRITE_BAD_INPUT_TABLE=1 ctest -R BadInput rewrites it";
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (argc > 1) g_binary = argv[1];
  return RUN_ALL_TESTS();
}
