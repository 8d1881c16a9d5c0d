// Corrupted files — truncated anywhere, or with bytes overwritten — give InputError or a valid read, never
// another exception or a crash. A seeded sweep, not a fuzzer: the fault campaign of a later issue goes
// further.

#include <gtest/gtest.h>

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

// Variants of `original`: truncations at many lengths, and copies with a few bytes overwritten.
std::vector<std::string> corruptions(const std::string& original, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::string> out;
  for (int i = 0; i < 40; ++i)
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

template <typename Read>
void expectCleanFailures(const std::string& what, const std::vector<std::string>& variants,
                         const Read& read) {
  int errors = 0;
  for (std::size_t i = 0; i < variants.size(); ++i) {
    try {
      read(variants[i]);
    } catch (const InputError&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << " variant " << i << " threw a non-InputError: " << e.what();
    }
  }
  EXPECT_GT(errors, static_cast<int>(variants.size()) / 3) << what;  // most corruptions are detected
}

}  // namespace

TEST(CorruptedInput, CalibrationJson) {
  expectCleanFailures("calibration", corruptions(readText(test::kCalibrationFile), 1),
                      [](const std::string& text) { perception::parseCalibrationJson(text, "cal.json"); });
}

TEST(CorruptedInput, BodyTrackingJson) {
  TempDir dir;
  test::writeMinimalRecording(dir.path(), 3);
  const auto file = dir.path() / "body_tracking.json";
  expectCleanFailures("body tracking", corruptions(readText(file), 2), [&](const std::string& text) {
    writeText(file, text);
    perception::readBodyTrackingJson(file.string());
  });
}

TEST(CorruptedInput, DepthPng) {
  TempDir dir;
  test::writeMinimalRecording(dir.path(), 1);
  const auto file = dir.path() / "depth" / "000000.png";
  const auto original = readText(file);
  expectCleanFailures("depth png", corruptions(original, 3), [&](const std::string& bytes) {
    writeText(file, bytes);
    perception::openRecording(dir.path().string())->frame(0);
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
    expectCleanFailures(name, corruptions(original, static_cast<std::uint64_t>(seed)),
                        [&](const std::string& bytes) {
                          writeText(file, bytes);
                          perception::openRecording(dir.path().string())->frame(0);
                        });
    std::filesystem::remove(file);
  }
}
