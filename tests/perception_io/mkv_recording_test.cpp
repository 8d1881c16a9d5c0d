// The k4arecorder reader on a real device's file (data/samples/real-k4a), and on copies of it broken one
// piece at a time.

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <array>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "k4a_mkv_writer.hpp"
#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/depth_points.hpp"
#include "sonopath/perception/neck_pipeline.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception/recording_processor.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "test_paths.hpp"

using sonopath::InputError;
using namespace sonopath::perception;
using sonopath::test::TempDir;
namespace fs = std::filesystem;

namespace {

const std::string kMkv = std::string(sonopath::test::kRealK4aDir) + "/recording.mkv";
const std::string kPng = std::string(sonopath::test::kRealK4aDir) + "/depth/000000.png";
// The capture's block timecode (463945 µs) + K4A_START_OFFSET_NS (336277000 ns), as ffprobe reports them.
constexpr std::int64_t kDeviceTimestamp_us = 463945 + 336277;

#define EXPECT_MESSAGE(msg, needle) EXPECT_NE((msg).find(needle), std::string::npos) << (msg)

std::string openAndRead(const std::string& file, const std::optional<std::string>& bodies = std::nullopt) {
  try {
    const auto rec = openRecording(file, bodies);
    for (int i = 0; i < rec->frameCount(); ++i) rec->frame(i);
    return "";
  } catch (const InputError& e) {
    return e.what();
  }
}

// A copy of the real file with one EBML string value replaced by another of the same length (so the file's
// structure stays valid), written to `dir`.
std::string patched(const TempDir& dir, const std::string& from, const std::string& to) {
  auto bytes = sonopath::test::readText(kMkv);
  const auto at = bytes.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(from.size(), to.size());
  if (at != std::string::npos) bytes.replace(at, from.size(), to);
  const auto out = (dir.path() / "patched.mkv").string();
  sonopath::test::writeText(out, bytes);
  return out;
}

void expectSameCamera(const CameraCalibration& a, const CameraCalibration& b) {
  const auto params = [](const RawBrownConrady& r) {
    return std::array{r.cx, r.cy, r.fx,   r.fy,   r.k1, r.k2, r.k3,           r.k4,
                      r.k5, r.k6, r.codx, r.cody, r.p1, r.p2, r.metric_radius};
  };
  EXPECT_EQ(params(a.intrinsics), params(b.intrinsics));
  EXPECT_EQ(a.sensor_width, b.sensor_width);
  EXPECT_EQ(a.sensor_height, b.sensor_height);
  EXPECT_EQ(a.rotation, b.rotation);
  EXPECT_EQ(a.translation_m, b.translation_m);
}

struct PlaneFit {
  int points = 0;
  double rms_m = 0.0;
};

// Least-squares plane through the points of the depth pixels in `box`: RMS of the orthogonal residuals.
PlaneFit fitPlane(const cv::Mat& depth_mm, const RayTable& rays, cv::Rect box) {
  std::vector<Eigen::Vector3d> pts;
  for (int v = box.y; v < box.y + box.height; ++v)
    for (int u = box.x; u < box.x + box.width; ++u) {
      const auto d = depth_mm.at<std::uint16_t>(v, u);
      if (d != 0 && rays.valid(u, v)) pts.push_back(rays.point(u, v, 1e-3f * d).cast<double>());
    }
  PlaneFit fit;
  fit.points = static_cast<int>(pts.size());
  if (pts.size() < 3) return fit;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) cov += (p - mean) * (p - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  fit.rms_m = std::sqrt(eig.eigenvalues()(0) / static_cast<double>(pts.size()));
  return fit;
}

}  // namespace

TEST(MkvRecording, ReadsTheRealDevicesRecording) {
  const auto rec = openRecording(kMkv);
  ASSERT_EQ(rec->frameCount(), 1);
  EXPECT_EQ(rec->config().depth_mode, DepthMode::kNfovUnbinned);
  const auto f = rec->frame(0);
  EXPECT_EQ(f.depth_mm.cols, 640);
  EXPECT_EQ(f.depth_mm.rows, 576);
  EXPECT_EQ(f.depth_mm.type(), CV_16UC1);
  EXPECT_EQ(f.timestamp_usec, kDeviceTimestamp_us);
  EXPECT_TRUE(f.bodies.empty());  // no body tracking given
}

TEST(MkvRecording, CalibrationEqualsTheFactoryFile) {
  const auto rec = openRecording(kMkv);
  const auto file = readCalibrationJson(sonopath::test::kCalibrationFile);
  EXPECT_EQ(rec->calibration().serial, "001514394512");
  EXPECT_EQ(rec->calibration().serial, file.serial);
  expectSameCamera(rec->calibration().depth, file.depth);
  ASSERT_TRUE(rec->calibration().colour && file.colour);
  expectSameCamera(*rec->calibration().colour, *file.colour);
  // The bundled factory calibration's own values (docs/sources.md, Azure Kinect).
  EXPECT_NEAR(rec->depthIntrinsics().fx(), 504.608, 1e-3);
  EXPECT_NEAR(rec->depthIntrinsics().cy(), 348.830, 1e-3);
}

TEST(MkvRecording, DepthIsFfmpegsPngPixelForPixel) {
  const auto rec = openRecording(kMkv);
  const cv::Mat png = cv::imread(kPng, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(png.type(), CV_16UC1);
  const auto f = rec->frame(0);
  ASSERT_EQ(png.size(), f.depth_mm.size());
  EXPECT_EQ(cv::countNonZero(png != f.depth_mm), 0);
  double lo = 0, hi = 0;
  cv::minMaxLoc(f.depth_mm, &lo, &hi, nullptr, nullptr, f.depth_mm > 0);
  EXPECT_EQ(lo, 165);  // mm: the byte order is right (swapped, these would be 42240 and 31246)
  EXPECT_EQ(hi, 3690);
  // Read again (a seek back to the same block) and in the other order: the same frame.
  EXPECT_EQ(cv::countNonZero(rec->frame(0).depth_mm != f.depth_mm), 0);
}

TEST(MkvRecording, ColourTrack) {
  const auto rec = openRecording(kMkv);
  const auto& colour = rec->colourStream();
  ASSERT_TRUE(colour.has_value());
  EXPECT_EQ(toString(colour->mode), "MJPG_720P");
  EXPECT_EQ(colour->intrinsics.width(), 1280);
  EXPECT_EQ(colour->intrinsics.height(), 720);
  // Extrinsics from the calibration: depth → colour, 3.2 cm apart (docs/sources.md, Azure Kinect).
  EXPECT_NEAR(colour->colour_from_depth.translation().x(), -0.03208, 1e-5);
  const cv::Mat img = rec->colourImage(0);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 1280);
  EXPECT_EQ(img.rows, 720);
  EXPECT_GT(cv::mean(img)[0], 30.0);  // a lit room, not a black frame
  EXPECT_EQ(cv::countNonZero(rec->frame(0).depth_mm != cv::imread(kPng, cv::IMREAD_UNCHANGED)), 0);
}

// The walls and the table top are planes: unprojected with the real Brown–Conrady calibration, they come out
// flat to the sensor's noise, 1–2 mm RMS on these matte surfaces at 0.3–1.5 m (on a 40 px grid over the
// frame, plane patches of the walls and the table give 0.1–2.4 mm). The bound, 3 mm, sits between that and
// what a plausible mistake does: unprojecting with a pinhole model (the same focal length and centre, no
// distortion) bends the tilted left wall, which spans most of the image width, to 4.8 mm RMS.
TEST(MkvRecording, WallsAndTableAreFlat) {
  constexpr double kFlat_m = 0.003;
  const auto rec = openRecording(kMkv);
  const auto f = rec->frame(0);
  const RayTable rays(rec->depthIntrinsics());
  RawBrownConrady pinhole = rec->calibration().depth.intrinsics;
  pinhole.k1 = pinhole.k2 = pinhole.k3 = pinhole.k4 = pinhole.k5 = pinhole.k6 = pinhole.p1 = pinhole.p2 = 0;
  const RayTable pinhole_rays(CameraIntrinsics::fromRaw(pinhole, DepthMode::kNfovUnbinned));
  // Depth-image boxes (u, v, width, height), chosen on the picture `sonopath process` draws of this frame.
  const std::vector<std::pair<std::string, cv::Rect>> regions = {
      {"left wall", {10, 60, 210, 250}},   // 0.6–1.4 m, tilted across the image
      {"back wall", {360, 400, 240, 70}},  // under the window, ≈ 1.45 m
      {"table", {150, 515, 410, 30}},      // its near edge, ≈ 0.26 m
  };
  for (const auto& [name, box] : regions) {
    const auto fit = fitPlane(f.depth_mm, rays, box);
    const auto bent = fitPlane(f.depth_mm, pinhole_rays, box);
    std::printf("%-9s %6d points: plane RMS %.2f mm (pinhole model: %.2f mm)\n", name.c_str(), fit.points,
                1e3 * fit.rms_m, 1e3 * bent.rms_m);
    RecordProperty(name + " RMS mm", std::to_string(1e3 * fit.rms_m));
    EXPECT_GT(fit.points, 10000) << name;
    EXPECT_LT(fit.rms_m, kFlat_m) << name;
    if (name == "left wall") {
      EXPECT_GT(bent.rms_m, kFlat_m) << "the test would not see a missing distortion model";
    }
  }
}

TEST(MkvRecording, NoPatientInTheRealFrame) {
  const auto rec = openRecording(kMkv);
  NeckPipeline pipeline(PerceptionConfig{}, rec->depthIntrinsics(), rec->config());
  const auto r = pipeline.process(rec->frame(0));
  EXPECT_FALSE(r.trajectory.valid);
  EXPECT_EQ(r.trajectory.reason, sonopath::core::InvalidReason::kNoPatient);
}

TEST(MkvRecording, BodyTrackingMatchedByTimestamp) {
  TempDir dir;
  const auto json = (dir.path() / "bodies.json").string();
  BodyFrame bf;
  bf.timestamp_usec = kDeviceTimestamp_us;
  Body b;
  b.id = 7;
  for (auto& j : b.joints_m) j = Eigen::Vector3d(0.1, -0.2, 1.5);
  bf.bodies = {b};
  writeBodyTrackingJson(json, {bf}, "recording.mkv");
  const auto rec = openRecording(kMkv, json);
  const auto f = rec->frame(0);
  ASSERT_EQ(f.bodies.size(), 1u);
  EXPECT_EQ(f.bodies[0].id, 7);
  EXPECT_NEAR(f.bodies[0].joint(JointId::kNeck).z(), 1.5, 1e-9);

  bf.timestamp_usec = 33366;  // another recording's clock
  writeBodyTrackingJson(json, {bf}, "other.mkv");
  const auto msg = openAndRead(kMkv, json);
  EXPECT_MESSAGE(msg, "timestamp_usec 33366");
  EXPECT_MESSAGE(msg, "nearest 800222");
  writeBodyTrackingJson(json, {}, "recording.mkv");
  EXPECT_MESSAGE(openAndRead(kMkv, json), "no frame for depth frame 0");
}

TEST(MkvRecording, TruncatedFile) {
  TempDir dir;
  const auto bytes = sonopath::test::readText(kMkv);
  const auto out = (dir.path() / "cut.mkv").string();
  // Cut inside the depth block (bytes 224671–961951) and before it, in the colour block; then in the header.
  for (const std::size_t size : {std::size_t{900000}, std::size_t{200000}}) {
    sonopath::test::writeText(out, bytes.substr(0, size));
    EXPECT_MESSAGE(openAndRead(out), "holds no complete frame (truncated?)");
  }
  sonopath::test::writeText(out, bytes.substr(0, 5000));
  EXPECT_MESSAGE(openAndRead(out), "cannot read it as Matroska");
  sonopath::test::writeText(out, "");
  EXPECT_MESSAGE(openAndRead(out), "cannot read it as Matroska");
}

TEST(MkvRecording, MissingDepthTrack) {
  TempDir dir;
  const auto msg =
      openAndRead(patched(dir, std::string("Sn\x85", 3) + "DEPTH", std::string("Sn\x85", 3) + "DEPTX"));
  EXPECT_MESSAGE(msg, "no DEPTH track (tracks: COLOR, DEPTX, IR, IMU)");
}

TEST(MkvRecording, MissingCalibrationAttachment) {
  TempDir dir;
  const auto msg = openAndRead(patched(dir, std::string("Fn\x90", 3) + "calibration.json",
                                       std::string("Fn\x90", 3) + "notes_about.txt!"));
  EXPECT_MESSAGE(msg, "no calibration.json attachment");
}

TEST(MkvRecording, BrokenCalibrationAttachment) {
  TempDir dir;
  const auto msg = openAndRead(patched(dir, "\"CalibrationInformation\"", "\"CalibrationInformatioX\""));
  EXPECT_MESSAGE(msg, "calibration.json attachment");
  EXPECT_MESSAGE(msg, "missing field \"CalibrationInformation\"");
}

TEST(MkvRecording, UnknownDepthMode) {
  TempDir dir;
  const auto msg = openAndRead(patched(dir, "NFOV_UNBINNED", "NFOV_UNBINNEX"));
  EXPECT_MESSAGE(msg, "K4A_DEPTH_MODE: unknown depth mode 'NFOV_UNBINNEX'");
}

TEST(MkvRecording, NotAFile) {
  EXPECT_MESSAGE(openAndRead("/nonexistent/recording.mkv"), "does not exist");
  TempDir dir;
  const auto png = (dir.path() / "frame.png").string();
  fs::copy_file(kPng, png);
  EXPECT_MESSAGE(openAndRead(png), "not Matroska");
}

// The bundled synthetic session (a patient, 60 frames) written as k4arecorder would have written it: read
// through the MKV reader — by timestamp, in any order — it is the directory recording frame for frame, and
// the pipeline gives the same trajectories from either.
TEST(MkvRecording, SameSessionAsTheDirectoryRecording) {
  const std::string sample = std::string(sonopath::test::kDataDir) + "/samples/restless";
  TempDir tmp;
  // The test writer's timecodes are in ms (k4arecorder's in µs): put the skeletons on that clock too, for
  // both.
  auto bodies = readBodyTrackingJson(sample + "/body_tracking.json");
  const auto start = bodies.front().timestamp_usec;
  for (auto& b : bodies) b.timestamp_usec = start + 1000 * ((b.timestamp_usec - start + 500) / 1000);
  const auto json = (tmp.path() / "bodies.json").string();
  writeBodyTrackingJson(json, bodies, "session.mkv");
  const auto dir_rec = openRecording(sample, json);
  sonopath::test::K4aMkvContent content;
  for (int i = 0; i < dir_rec->frameCount(); ++i) {
    const auto f = dir_rec->frame(i);
    content.depth_mm.push_back(f.depth_mm);
    content.timestamps_usec.push_back(f.timestamp_usec);
  }
  content.depth_mode = toString(dir_rec->config().depth_mode);
  content.calibration_json = sonopath::test::readText(sample + "/calibration.json");
  const auto mkv = (tmp.path() / "session.mkv").string();
  sonopath::test::writeK4aMkv(mkv, content);
  fs::copy_file(sample + "/recording.yaml", tmp.path() / "session.yaml");  // artery side, patient id
  const auto mkv_rec = openRecording(mkv, json);

  ASSERT_EQ(mkv_rec->frameCount(), dir_rec->frameCount());
  EXPECT_EQ(mkv_rec->config().depth_mode, DepthMode::kNfov2x2Binned);
  EXPECT_EQ(mkv_rec->config().patient_body_id, dir_rec->config().patient_body_id);
  EXPECT_FALSE(mkv_rec->colourStream().has_value());
  EXPECT_THROW(mkv_rec->colourImage(0), InputError);
  const int n = mkv_rec->frameCount();
  for (int i : {n - 1, 3, 0, n / 2, 4}) {  // seeking back and forth
    const auto a = dir_rec->frame(i), b = mkv_rec->frame(i);
    EXPECT_EQ(b.timestamp_usec, a.timestamp_usec) << i;
    EXPECT_EQ(cv::countNonZero(a.depth_mm != b.depth_mm), 0) << i;
    ASSERT_EQ(b.bodies.size(), a.bodies.size()) << i;
    for (std::size_t k = 0; k < a.bodies.size(); ++k) EXPECT_EQ(b.bodies[k].joints_m, a.bodies[k].joints_m);
  }
  // As `process` runs them: the scan frames smoothed over the whole recording.
  const auto trajectories = [](const Recording& rec) {
    NeckPipeline pipeline(PerceptionConfig{}, rec.depthIntrinsics(), rec.config());
    std::vector<sonopath::core::ScanTrajectory> out;
    processRecording(rec, pipeline, FrameSmoothing::kWholeRecording,
                     [&](const RecordingFrame&, FrameResult& r) { out.push_back(r.trajectory); });
    return out;
  };
  const auto from_dir = trajectories(*dir_rec), from_mkv = trajectories(*mkv_rec);
  ASSERT_EQ(static_cast<int>(from_dir.size()), n);
  ASSERT_EQ(static_cast<int>(from_mkv.size()), n);
  int valid = 0;
  for (int i = 0; i < n; ++i) {
    const auto& a = from_dir[static_cast<std::size_t>(i)];
    const auto& b = from_mkv[static_cast<std::size_t>(i)];
    ASSERT_EQ(a.valid, b.valid) << i;
    EXPECT_EQ(a.reason, b.reason) << i;
    valid += a.valid;
    ASSERT_EQ(a.poses.size(), b.poses.size());
    for (std::size_t k = 0; k < a.poses.size();
         ++k)  // to rounding: two runs on the same frames differ by 2e-16
      EXPECT_LT((a.poses[k].position_m - b.poses[k].position_m).norm(), 1e-9) << i;
  }
  EXPECT_GT(valid, n / 2);
}

// Colour and depth of a capture share a timecode; a capture the camera sent without colour has none.
TEST(MkvRecording, ColourImagesPairWithTheirCaptures) {
  sonopath::test::K4aMkvContent content;
  const std::vector<int> grey = {40, 90, -1, 200};  // frame 2: no colour image
  for (std::size_t i = 0; i < grey.size(); ++i) {
    content.depth_mm.emplace_back(576, 640, CV_16UC1, cv::Scalar(1000));
    content.timestamps_usec.push_back(2000000 + 33000 * static_cast<std::int64_t>(i));
    std::vector<std::uint8_t> jpeg;
    if (grey[i] >= 0) cv::imencode(".jpg", cv::Mat(720, 1280, CV_8UC3, cv::Scalar::all(grey[i])), jpeg);
    content.colour_jpeg.push_back(jpeg);
  }
  content.calibration_json = sonopath::test::readText(sonopath::test::kCalibrationFile);
  TempDir tmp;
  const auto mkv = (tmp.path() / "colour.mkv").string();
  sonopath::test::writeK4aMkv(mkv, content);
  const auto rec = openRecording(mkv);
  ASSERT_TRUE(rec->colourStream().has_value());
  EXPECT_EQ(toString(rec->colourStream()->mode), "MJPG_720P");
  for (int i : {3, 0, 1, 2}) {
    const cv::Mat img = rec->colourImage(i);
    if (grey[static_cast<std::size_t>(i)] < 0) {
      EXPECT_TRUE(img.empty()) << i;
      continue;
    }
    ASSERT_EQ(img.size(), cv::Size(1280, 720)) << i;
    EXPECT_NEAR(cv::mean(img)[1], grey[static_cast<std::size_t>(i)], 2.0) << i;
  }
}

TEST(MkvRecording, TruncatedAfterSomeFrames) {
  sonopath::test::K4aMkvContent content;
  for (int i = 0; i < 6; ++i) {
    content.depth_mm.emplace_back(576, 640, CV_16UC1, cv::Scalar(1000 + i));
    content.timestamps_usec.push_back(5000000 + 33000 * i);  // whole ms: the test writer's resolution
  }
  content.calibration_json = sonopath::test::readText(sonopath::test::kCalibrationFile);
  TempDir tmp;
  const auto mkv = (tmp.path() / "six.mkv").string();
  sonopath::test::writeK4aMkv(mkv, content);
  const auto rec = openRecording(mkv);
  ASSERT_EQ(rec->frameCount(), 6);
  EXPECT_EQ(rec->frame(5).depth_mm.at<std::uint16_t>(0, 0), 1005);
  EXPECT_EQ(rec->frame(2).timestamp_usec, 5000000 + 2 * 33000);
  // Cut in the fourth frame's block: FFmpeg drops the rest silently, the reader must not.
  const auto bytes = sonopath::test::readText(mkv);
  const auto cut = (tmp.path() / "cut.mkv").string();
  sonopath::test::writeText(cut, bytes.substr(0, bytes.size() * 3 / 5));
  const auto msg = openAndRead(cut);
  EXPECT_MESSAGE(msg,
                 "truncated: the recording lasts 0.165000 s but its last complete depth frame is at 0.0");
}

TEST(DepthPoints, OnePointPerPixelWithAReturn) {
  const auto rec = openRecording(kMkv);
  const auto f = rec->frame(0);
  const RayTable rays(rec->depthIntrinsics());
  const auto cloud = unprojectDepth(f.depth_mm, rays);
  EXPECT_EQ(static_cast<int>(cloud->size()), cv::countNonZero(f.depth_mm));
  for (const auto& p : cloud->points) ASSERT_TRUE(p.z > 0.1f && p.z < 4.0f);
  EXPECT_THROW(unprojectDepth(cv::Mat(288, 320, CV_16UC1, cv::Scalar(1)), rays), InputError);
}
