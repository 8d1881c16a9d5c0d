#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception_io/open_recording.hpp"

using sonopath::InputError;
using namespace sonopath::perception;
using sonopath::test::TempDir;
using sonopath::test::writeMinimalRecording;
using sonopath::test::writeText;
namespace fs = std::filesystem;

namespace {

// Opens the recording and reads every frame; returns the error message (empty when all went well).
std::string openAndRead(const fs::path& dir) {
  try {
    const auto rec = openRecording(dir.string());
    for (int i = 0; i < rec->frameCount(); ++i) rec->frame(i);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

#define EXPECT_MESSAGE(msg, needle) EXPECT_NE((msg).find(needle), std::string::npos) << (msg)

}  // namespace

TEST(DirectoryRecording, ReadsAValidRecording) {
  TempDir dir;
  writeMinimalRecording(dir.path(), 3);
  const auto rec = openRecording(dir.path().string());
  ASSERT_EQ(rec->frameCount(), 3);
  const auto f = rec->frame(2);
  EXPECT_EQ(f.depth_mm.cols, 640);
  EXPECT_EQ(f.depth_mm.type(), CV_16UC1);
  EXPECT_EQ(f.timestamp_usec, 1000 + 2 * 33333);
  EXPECT_EQ(rec->config().artery_side, ArterySide::kRight);
  EXPECT_NEAR(rec->depthIntrinsics().fx(), 504.608, 1e-3);
}

TEST(DirectoryRecording, MissingDirectory) {
  EXPECT_MESSAGE(openAndRead("/nonexistent/rec"), "does not exist");
}

TEST(DirectoryRecording, MissingCalibration) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  fs::remove(dir.path() / "calibration.json");
  EXPECT_MESSAGE(openAndRead(dir.path()), "calibration.json: missing");
}

TEST(DirectoryRecording, MissingBodyTracking) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  fs::remove(dir.path() / "body_tracking.json");
  EXPECT_MESSAGE(openAndRead(dir.path()), "body_tracking.json: missing");
}

TEST(DirectoryRecording, NoFrameFolder) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  fs::remove_all(dir.path() / "depth");
  EXPECT_MESSAGE(openAndRead(dir.path()), "neither a depth/ nor a clouds/");
}

TEST(DirectoryRecording, EightBitPng) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  cv::imwrite((dir.path() / "depth" / "000001.png").string(), cv::Mat(576, 640, CV_8U, cv::Scalar(9)));
  const auto msg = openAndRead(dir.path());
  EXPECT_MESSAGE(msg, "000001.png");
  EXPECT_MESSAGE(msg, "16-bit");
}

TEST(DirectoryRecording, WrongImageSizeForTheMode) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  cv::imwrite((dir.path() / "depth" / "000000.png").string(), cv::Mat(288, 320, CV_16U, cv::Scalar(9)));
  EXPECT_MESSAGE(openAndRead(dir.path()), "320x288 but NFOV_UNBINNED is 640x576");
}

TEST(DirectoryRecording, TruncatedPng) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  const auto file = dir.path() / "depth" / "000000.png";
  const auto bytes = sonopath::test::readText(file);
  writeText(file, bytes.substr(0, bytes.size() / 3));
  EXPECT_MESSAGE(openAndRead(dir.path()), "cannot decode");
  // A header that announces 60000 × 60000 (OpenCV would assert while allocating): the size is read first.
  std::string huge = bytes;
  for (const std::size_t at : {16u, 20u}) huge.replace(at, 4, std::string("\x00\x00\xea\x60", 4));
  writeText(file, huge);
  EXPECT_MESSAGE(openAndRead(dir.path()),
                 "000000.png: depth image is 60000x60000 but NFOV_UNBINNED is 640x576");
}

TEST(DirectoryRecording, MismatchedFrameCounts) {
  TempDir dir;
  writeMinimalRecording(dir.path(), 2);
  cv::imwrite((dir.path() / "depth" / "000002.png").string(), cv::Mat(576, 640, CV_16U, cv::Scalar(9)));
  EXPECT_MESSAGE(openAndRead(dir.path()), "3 depth images but body_tracking.json has 2 frames");
}

TEST(DirectoryRecording, BadRecordingYaml) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  writeText(dir.path() / "recording.yaml", "depth_mode: NFOV_HUGE\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "unknown depth mode 'NFOV_HUGE'");
  writeText(dir.path() / "recording.yaml", "artery_side: middle\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "artery_side must be 'left' or 'right'");
  writeText(dir.path() / "recording.yaml", "artery_sid: left\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "unknown key 'artery_sid' (did you mean 'artery_side'?)");
  writeText(dir.path() / "recording.yaml",
            "camera_to_base: {rotation: [1,0,0, 0,1,0, 0,0,1], shift: [0,0,0]}\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "unknown key 'camera_to_base.shift'");
  writeText(dir.path() / "recording.yaml",
            "camera_to_base: {rotation: [1,0,0, 0,2,0, 0,0,1], translation: [0,0,0]}\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "not a rotation matrix");
  writeText(dir.path() / "recording.yaml", "depth_mode: [\n");
  EXPECT_MESSAGE(openAndRead(dir.path()), "invalid YAML");
}

TEST(DirectoryRecording, ReadsRecordingYaml) {
  TempDir dir;
  writeMinimalRecording(dir.path());
  writeText(dir.path() / "recording.yaml",
            "depth_mode: NFOV_UNBINNED\nartery_side: left\npatient_body_id: 4\n"
            "camera_to_base: {rotation: [0,-1,0, 1,0,0, 0,0,1], translation: [0.1, 0.2, 0.3]}\n");
  const auto rec = openRecording(dir.path().string());
  EXPECT_EQ(rec->config().artery_side, ArterySide::kLeft);
  EXPECT_EQ(rec->config().patient_body_id, 4);
  ASSERT_TRUE(rec->config().base_from_camera.has_value());
  EXPECT_NEAR(rec->config().base_from_camera->translation().z(), 0.3, 1e-12);
  EXPECT_NEAR(rec->config().base_from_camera->linear()(0, 1), -1.0, 1e-12);
}

TEST(DirectoryRecording, PointCloudRecording) {
  TempDir dir;
  writeMinimalRecording(dir.path(), 1);
  fs::remove_all(dir.path() / "depth");
  fs::create_directories(dir.path() / "clouds");
  writeText(dir.path() / "clouds" / "000000.pcd",
            "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 3\nHEIGHT 1\n"
            "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 3\nDATA ascii\n0.1 0.2 1.0\nnan nan nan\n0.3 0.1 1.2\n");
  const auto rec = openRecording(dir.path().string());
  const auto f = rec->frame(0);
  EXPECT_TRUE(f.depth_mm.empty());
  ASSERT_TRUE(f.cloud_m);
  EXPECT_EQ(f.cloud_m->size(), 2u);  // the NaN "no return" point is dropped
}

namespace {

// A one-frame recording whose cloud is `bytes` under `name`; the error message of reading it.
std::string readCloudFile(const std::string& name, const std::string& bytes) {
  TempDir dir;
  writeMinimalRecording(dir.path(), 1);
  fs::remove_all(dir.path() / "depth");
  fs::create_directories(dir.path() / "clouds");
  writeText(dir.path() / "clouds" / name, bytes);
  return openAndRead(dir.path());
}

const std::string kPcdHead =
    "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\n";
const std::string kPlyHead = "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n";

}  // namespace

// PCL 1.13's readers crash on an empty or garbage PCD and allocate what a header announces: the header is
// checked first, and every bad one is an InputError that names the file and what is wrong.
TEST(DirectoryRecording, BadCloudHeadersAreInputErrors) {
  using namespace std::string_literals;
  const struct {
    const char* name;
    std::string bytes, needle;
  } cases[] = {
      {"000000.pcd", "", "empty file"},
      {"000000.pcd", "\x89\x12garbage\0\0\xff\n\x01"s, "not a PCD"},
      {"000000.pcd", std::string(100000, 'q'), "does not end"},
      {"000000.pcd", kPcdHead, "does not end"},                                // no DATA
      {"000000.pcd", kPcdHead + "DATA binary\n" + std::string(24, '\0'), ""},  // a valid binary cloud
      {"000000.pcd", "FIELDS x y\nSIZE 4 4\nTYPE F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2\n", "no 'z'"},
      {"000000.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1000000000000\nHEIGHT 1\nDATA binary\n" +
           std::string(24, '\0'),
       "announces 1000000000000 points"},
      {"000000.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH -5\nHEIGHT 1\nDATA ascii\n",
       "WIDTH is '-5'"},
      {"000000.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nHEIGHT 1\nPOINTS 7\nDATA ascii\n1 2 3\n",
       "POINTS is 7"},
      {"000000.pcd", "FIELDS x y z\nSIZE 4 4 3\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA ascii\n1 2 3\n",
       "SIZE of z is 3"},
      {"000000.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nHEIGHT 1\nDATA zipped\n",
       "DATA is 'zipped'"},
      {"000000.pcd",
       "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 2\nHEIGHT 1\nDATA binary_compressed\n\x10\0\0\0\x18\0\0\0"s,
       "announces 16 bytes"},
      {"000000.ply", "", "empty file"},
      {"000000.ply", "plx\nformat ascii 1.0\n", "does not start with 'ply'"},
      {"000000.ply", kPlyHead + "end_header\n1 2\n3 4\n", "no property 'z'"},
      {"000000.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n" +
           std::string(12, '\0'),
       "announces 4000000000 points"},
      {"000000.ply", kPlyHead + "property quaternion z\nend_header\n", "type 'quaternion'"},
      {"000000.ply",
       "ply\nformat cbor 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
       "property float z\nend_header\n1 2 3\n",
       "format is 'cbor'"},
  };
  for (const auto& c : cases) {
    const std::string msg = readCloudFile(c.name, c.bytes);
    if (c.needle.empty()) {
      EXPECT_EQ(msg, "") << c.name;
      continue;
    }
    EXPECT_MESSAGE(msg, c.needle);
    EXPECT_MESSAGE(msg, c.name);
  }
}

// An input file that is a directory (or is missing) is named in the error; the standard library's
// "basic_filebuf::underflow" never reaches the user.
TEST(DirectoryRecording, InputFilesThatAreDirectories) {
  for (const char* name : {"calibration.json", "body_tracking.json", "recording.yaml"}) {
    TempDir dir;
    writeMinimalRecording(dir.path(), 1);
    fs::remove(dir.path() / name);
    fs::create_directories(dir.path() / name);
    const std::string msg = openAndRead(dir.path());
    EXPECT_MESSAGE(msg, (dir.path() / name).string());
    EXPECT_MESSAGE(msg, "it is a directory");
  }
}
