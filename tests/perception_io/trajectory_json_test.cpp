#include "sonopath/perception_io/trajectory_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/probe_pose.hpp"

using namespace sonopath;

TEST(TrajectoryJson, SchemaAndRoundTrip) {
  test::TempDir dir;
  core::ScanTrajectory valid;
  valid.index = 0;
  valid.timestamp_usec = 1000;
  valid.valid = true;
  valid.frame.origin_m = {0.1, 0.2, 0.9};
  valid.frame.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  valid.skin_points_m = {{0, 0, 1}, {0, 0.01, 1}};
  valid.normals = {{0, 0, 1}, {0, 0, 1}};
  valid.poses = {core::probePoseAt({0, 0, 1}, {0, 0, 1}, {0, -1, 0}, 0.03),
                 core::probePoseAt({0, 0.01, 1}, {0, 0, 1}, {0, -1, 0}, 0.03)};
  core::ScanTrajectory invalid;
  invalid.index = 1;
  invalid.timestamp_usec = 34333;
  invalid.reason = core::InvalidReason::kMeasurementTooFar;
  invalid.reason_detail = {.x_m = 0.012, .value = 0.0261, .limit = 0.025};
  invalid.hands_m = {{0.3, 0.1, 1.1}};
  const auto file = (dir.path() / "trajectory.json").string();
  perception::writeTrajectoryJson(file, {valid, invalid});

  const auto doc = nlohmann::json::parse(test::readText(file));
  EXPECT_EQ(doc["units"], "m");
  EXPECT_EQ(doc["frame"], "depth_camera");
  const auto& f0 = doc["frames"][0];
  for (const char* key :
       {"index", "timestamp_usec", "valid", "reason", "scan_frame", "skin_points", "normals", "poses"})
    EXPECT_TRUE(f0.contains(key)) << key;
  EXPECT_EQ(f0["scan_frame"]["rotation"].size(), 9u);
  // Row-major, columns are the axes: element [1] is row 0, column 1.
  EXPECT_DOUBLE_EQ(f0["scan_frame"]["rotation"][1].get<double>(), valid.frame.rotation(0, 1));
  EXPECT_EQ(f0["poses"][0]["quaternion"].size(), 4u);
  EXPECT_EQ(doc["frames"][0]["reason"], "none");
  EXPECT_FALSE(doc["frames"][0].contains("reason_text"));
  EXPECT_EQ(doc["frames"][1]["reason"], "measurement_too_far");
  EXPECT_EQ(
      doc["frames"][1]["reason_text"],
      "artery side not measured at x = 12.0 mm: nearest measurement 26.1 mm away, limit 25.0 mm (occluded)");
  EXPECT_TRUE(doc["frames"][1]["reason_detail"].is_object());

  const auto back = perception::readTrajectoryJson(file);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_TRUE(back[0].frame.rotation.isApprox(valid.frame.rotation, 1e-12));
  EXPECT_TRUE(back[0].poses[1].orientation.isApprox(valid.poses[1].orientation, 1e-12));
  EXPECT_FALSE(back[1].valid);
  EXPECT_EQ(back[1].reason, core::InvalidReason::kMeasurementTooFar);
  EXPECT_DOUBLE_EQ(back[1].reason_detail.value, 0.0261);
  EXPECT_TRUE(std::isnan(back[0].reason_detail.x_m));
  ASSERT_EQ(back[1].hands_m.size(), 1u);
  EXPECT_DOUBLE_EQ(back[1].hands_m[0].z(), 1.1);
  EXPECT_THROW(perception::readTrajectoryJson((dir.path() / "missing.json").string()), InputError);
  // Reasons another tool (or an older sonopath) wrote are read as "other"; a valid frame with a reason is
  // contradictory input.
  auto edited = doc;
  edited["frames"][1]["reason"] = "true plane misses the neck";
  edited["frames"][0]["reason"] = "";
  test::writeText(file, edited.dump());
  const auto legacy = perception::readTrajectoryJson(file);
  EXPECT_EQ(legacy[0].reason, core::InvalidReason::kNone);
  EXPECT_EQ(legacy[1].reason, core::InvalidReason::kOther);
  edited["frames"][0]["reason"] = "no_patient";
  test::writeText(file, edited.dump());
  EXPECT_THROW(perception::readTrajectoryJson(file), InputError);
}
