#include "sonopath/perception/device_calibration.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/perception_io/calibration_json.hpp"
#include "test_paths.hpp"

using sonopath::InputError;
using namespace sonopath::perception;
using sonopath::test::readText;

TEST(DeviceCalibration, ReadsDepthAndColourCameras) {
  const auto c = readCalibrationJson(sonopath::test::kCalibrationFile);
  EXPECT_EQ(c.depth.sensor_width, 1024);
  EXPECT_EQ(c.depth.sensor_height, 1024);
  ASSERT_TRUE(c.colour.has_value());
  EXPECT_NEAR(c.colour->translation_m.x(), -0.03208, 1e-4);  // metres in the file
  EXPECT_EQ(c.serial, "001514394512");
}

TEST(DeviceCalibration, AcceptsTheAttachmentsTrailingNul) {
  sonopath::test::TempDir dir;
  const auto file = dir.path() / "calibration.json";
  sonopath::test::writeText(file, readText(sonopath::test::kCalibrationFile) + std::string(2, '\0'));
  // What the attachment reads as, field by field, against the file's own numbers parsed here.
  const auto c = readCalibrationJson(file.string());
  const auto doc = nlohmann::json::parse(readText(sonopath::test::kCalibrationFile));
  const auto& depth = doc["CalibrationInformation"]["Cameras"][0];
  ASSERT_EQ(depth["Location"], "CALIBRATION_CameraLocationD0");
  const auto& p = depth["Intrinsics"]["ModelParameters"];
  EXPECT_EQ(c.depth.intrinsics.cx, p[0].get<double>());
  EXPECT_EQ(c.depth.intrinsics.fy, p[3].get<double>());
  EXPECT_EQ(c.depth.intrinsics.k6, p[9].get<double>());
  EXPECT_EQ(c.depth.intrinsics.p1, p[13].get<double>());  // the file stores p2 before p1
  EXPECT_EQ(c.depth.sensor_width, depth["SensorWidth"].get<int>());
  EXPECT_EQ(c.colour->rotation(0, 1),
            doc["CalibrationInformation"]["Cameras"][1]["Rt"]["Rotation"][1].get<double>());
  EXPECT_EQ(c.serial, "001514394512");
}

TEST(DeviceCalibration, BadFilesNameTheField) {
  const std::string good = readText(sonopath::test::kCalibrationFile);
  const auto expectError = [](const std::string& text, const std::string& needle) {
    try {
      parseCalibrationJson(text, "cal.json");
      ADD_FAILURE() << "no error for " << needle;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cal.json"), std::string::npos) << e.what();
    }
  };
  expectError(good.substr(0, good.size() / 2), "malformed JSON");
  expectError("{}", "CalibrationInformation");
  const auto replaced = [&](const std::string& from, const std::string& to) {
    const auto at = good.find(from);
    return good.substr(0, at) + to + good.substr(at + from.size());
  };
  expectError(replaced("CALIBRATION_CameraLocationD0", "CALIBRATION_CameraLocationXX"), "no depth camera");
  expectError(replaced("[0.51296979188919067,", "["), "ModelParameters");
  // Finite but no camera: a principal point at 1e300 overflowed the crop's pixel box (UBSan).
  expectError(replaced("[0.51296979188919067,", "[1e300,"), "ModelParameters[0] (cx) is 1e+300");
  expectError(replaced("0.54793977737426758,", "-5e6,"), "(k1) is -5e+06; it must be within [-1000, 1000]");
}
