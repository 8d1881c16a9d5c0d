// Corrupted files — truncated anywhere, or with bytes overwritten — give InputError or a read that is right,
// never another exception, a crash or a silently wrong result. What reads back is looked at: a truncation
// that reads must read what the whole file does (it may only have lost bytes that carry nothing), and an
// overwrite that reads must give finite values (a changed digit may change a value, never into NaN) — or,
// for formats that checksum their data (PNG), exactly the original. A seeded sweep, not a fuzzer.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <random>
#include <tuple>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception/device_calibration.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/perception_io/body_tracking_json.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "sonopath/perception_io/open_recording.hpp"
#include "test_paths.hpp"

using namespace sonopath;
using test::readText;
using test::TempDir;
using test::writeText;

namespace {

// Variants of `original`: truncations at many lengths (the first kTruncations), and copies with a few bytes
// overwritten.
constexpr std::size_t kTruncations = 40;

std::vector<std::string> corruptions(const std::string& original, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < kTruncations; ++i)
    out.push_back(
        original.substr(0, std::uniform_int_distribution<std::size_t>(0, original.size() - 1)(rng)));
  using namespace std::string_literals;
  const std::string junk = "\0\xff{}[],:\"-.eE9nN"s;  // the NUL is part of it
  for (int i = 0; i < 60; ++i) {
    std::string s = original;
    for (int k = 0; k < 3; ++k)
      s[std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng)] =
          junk[std::uniform_int_distribution<std::size_t>(0, junk.size() - 1)(rng)];
    out.push_back(s);
  }
  return out;
}

// What a read gave, as text: every value to the last bit, and whether all of them are finite.
struct Reading {
  std::string values;
  bool finite = true;
  void add(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%a ", v);  // hexadecimal: every bit
    values += text;
    finite = finite && std::isfinite(v);
  }
};

enum class Overwrites { kFinite, kUnchanged };  // what an overwritten variant that reads back must give

// `read` returns the Reading of a variant; `original` is the whole file.
template <typename Read>
void expectCleanFailures(const std::string& what, const std::string& original, std::uint64_t seed,
                         Overwrites overwrites, const Read& read) {
  const Reading whole = read(original);
  ASSERT_TRUE(whole.finite) << what;
  const auto variants = corruptions(original, seed);
  int errors = 0, read_back = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    try {
      const Reading r = read(variants[i]);
      ++read_back;
      if (i < kTruncations || overwrites == Overwrites::kUnchanged) {
        EXPECT_EQ(r.values, whole.values) << what << " variant " << i << " read back something else";
      } else {
        EXPECT_TRUE(r.finite) << what << " variant " << i << " read back a non-finite value";
      }
    } catch (const InputError&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << " variant " << i << " threw a non-InputError: " << e.what();
    }
  }
  EXPECT_GT(errors, static_cast<int>(variants.size()) / 3) << what;  // most corruptions are detected
  ::testing::Test::RecordProperty(what + "_read_back", read_back);
}

Reading ofCalibration(const perception::DeviceCalibration& c) {
  Reading r;
  const auto& k = c.depth.intrinsics;
  for (double v : {k.cx, k.cy, k.fx, k.fy, k.k1, k.k2, k.k3, k.k4, k.k5, k.k6, k.codx, k.cody, k.p2, k.p1,
                   k.metric_radius})
    r.add(v);
  r.add(c.depth.sensor_width), r.add(c.depth.sensor_height);
  if (c.colour) {
    for (int i = 0; i < 9; ++i) r.add(c.colour->rotation(i));
    for (int i = 0; i < 3; ++i) r.add(c.colour->translation_m[i]);
  }
  return r;
}

Reading ofFrame(const perception::RecordingFrame& f) {
  Reading r;
  r.add(static_cast<double>(f.timestamp_usec));
  if (!f.depth_mm.empty()) {
    r.add(f.depth_mm.rows), r.add(f.depth_mm.cols);
    for (int y = 0; y < f.depth_mm.rows; ++y)
      for (int x = 0; x < f.depth_mm.cols; ++x) r.add(f.depth_mm.at<std::uint16_t>(y, x));
  }
  if (f.cloud_m)
    for (const auto& p : *f.cloud_m) r.add(p.x), r.add(p.y), r.add(p.z);
  for (const auto& b : f.bodies)
    for (const auto& j : b.joints_m) r.add(j.x()), r.add(j.y()), r.add(j.z());
  return r;
}

}  // namespace

TEST(CorruptedInput, CalibrationJson) {
  expectCleanFailures("calibration", readText(test::kCalibrationFile), 1, Overwrites::kFinite,
                      [](const std::string& text) {
                        return ofCalibration(perception::parseCalibrationJson(text, "cal.json"));
                      });
}

TEST(CorruptedInput, BodyTrackingJson) {
  TempDir dir;
  test::writeMinimalRecording(dir.path(), 3);
  const auto file = dir.path() / "body_tracking.json";
  expectCleanFailures("body_tracking", readText(file), 2, Overwrites::kFinite, [&](const std::string& text) {
    writeText(file, text);
    Reading r;
    for (const auto& f : perception::readBodyTrackingJson(file.string())) {
      r.add(f.frame_id), r.add(static_cast<double>(f.timestamp_usec));
      for (const auto& b : f.bodies)
        for (const auto& j : b.joints_m) r.add(j.x()), r.add(j.y()), r.add(j.z());
    }
    return r;
  });
}

// PNG checksums its chunks (CRC) and its image data (zlib's Adler-32): an overwrite reads back unchanged or
// not at all.
TEST(CorruptedInput, DepthPng) {
  TempDir dir;
  test::writeMinimalRecording(dir.path(), 1);
  const auto file = dir.path() / "depth" / "000000.png";
  expectCleanFailures("depth_png", readText(file), 3, Overwrites::kUnchanged, [&](const std::string& bytes) {
    writeText(file, bytes);
    return ofFrame(perception::openRecording(dir.path().string())->frame(0));
  });
}

TEST(CorruptedInput, PointClouds) {
  TempDir dir;
  test::writeMinimalRecording(dir.path(), 1);
  std::filesystem::remove_all(dir.path() / "depth");
  std::filesystem::create_directories(dir.path() / "clouds");
  std::string points;  // 16 points, binary float x y z
  for (int i = 0; i < 16; ++i)
    for (const float v : {0.01f * static_cast<float>(i), 0.02f, 0.9f})
      points.append(reinterpret_cast<const char*>(&v), sizeof v);
  const std::string pcd =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 16\nHEIGHT 1\n"
      "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS 16\nDATA binary\n" +
      points;
  const std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 16\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n" +
      points;
  for (const auto& [name, original, seed] :
       {std::tuple{"000000.pcd", pcd, 4}, std::tuple{"000000.ply", ply, 5}}) {
    const auto file = dir.path() / "clouds" / name;
    expectCleanFailures(name, original, static_cast<std::uint64_t>(seed), Overwrites::kFinite,
                        [&](const std::string& bytes) {
                          writeText(file, bytes);
                          return ofFrame(perception::openRecording(dir.path().string())->frame(0));
                        });
    std::filesystem::remove(file);
  }
}
