#include "sonopath/perception_io/body_tracking_json.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"

using sonopath::InputError;
using namespace sonopath::perception;
using sonopath::test::TempDir;
using sonopath::test::writeText;

namespace {

std::string jointsJson(int count, const std::string& first = "[1.0, 2.0, 1000.0]") {
  std::string s = "[" + first;
  for (int i = 1; i < count; ++i) s += ", [1.0, 2.0, 1000.0]";
  return s + "]";
}

std::string frameJson(const std::string& joints, int id = 0, long ts = 1000) {
  return R"({"bodies":[{"body_id":1,"joint_positions":)" + joints + R"(}],"frame_id":)" + std::to_string(id) +
         R"(,"num_bodies":1,"timestamp_usec":)" + std::to_string(ts) + "}";
}

void expectError(const std::string& text, const std::string& needle) {
  TempDir dir;
  const auto file = (dir.path() / "body_tracking.json").string();
  writeText(file, text);
  try {
    readBodyTrackingJson(file);
    ADD_FAILURE() << "no error, expected: " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(BodyTrackingJson, RoundTripInMetres) {
  TempDir dir;
  BodyFrame f;
  f.frame_id = 4;
  f.timestamp_usec = 123456;
  Body b;
  b.id = 7;
  for (int j = 0; j < kJointCount; ++j) b.joints_m[static_cast<std::size_t>(j)] = {0.001 * j, -0.5, 1.25};
  f.bodies = {b, b};
  const auto file = (dir.path() / "b.json").string();
  writeBodyTrackingJson(file, {f}, "rec.mkv");
  const auto back = readBodyTrackingJson(file);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_EQ(back[0].frame_id, 4);
  EXPECT_EQ(back[0].timestamp_usec, 123456);
  ASSERT_EQ(back[0].bodies.size(), 2u);
  EXPECT_EQ(back[0].bodies[0].id, 7);
  EXPECT_NEAR(back[0].bodies[1].joint(JointId::kEarRight).x(), 0.031, 1e-12);
}

TEST(BodyTrackingJson, ReadsTheOfflineProcessorLayoutWithOrientations) {
  TempDir dir;
  const auto file = (dir.path() / "b.json").string();
  std::string orient = "[[1,0,0,0]";
  for (int i = 1; i < 32; ++i) orient += ",[1,0,0,0]";
  orient += "]";
  writeText(
      file,
      R"({"bone_list":[],"frames":[{"bodies":[{"body_id":3,"joint_orientations":)" + orient +
          R"(,"joint_positions":)" + jointsJson(32) +
          R"(}],"frame_id":0,"num_bodies":1,"timestamp_usec":5}],"joint_names":)" +
          R"(["PELVIS","SPINE_NAVEL","SPINE_CHEST","NECK","CLAVICLE_LEFT","SHOULDER_LEFT","ELBOW_LEFT",)" +
          R"("WRIST_LEFT","HAND_LEFT","HANDTIP_LEFT","THUMB_LEFT","CLAVICLE_RIGHT","SHOULDER_RIGHT",)" +
          R"("ELBOW_RIGHT","WRIST_RIGHT","HAND_RIGHT","HANDTIP_RIGHT","THUMB_RIGHT","HIP_LEFT","KNEE_LEFT",)" +
          R"("ANKLE_LEFT","FOOT_LEFT","HIP_RIGHT","KNEE_RIGHT","ANKLE_RIGHT","FOOT_RIGHT","HEAD","NOSE",)" +
          R"("EYE_LEFT","EAR_LEFT","EYE_RIGHT","EAR_RIGHT"],"k4abt_sdk_version":"1.1.2","source_file":"x.mkv"})");
  const auto frames = readBodyTrackingJson(file);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_NEAR(frames[0].bodies[0].joint(JointId::kPelvis).z(), 1.0, 1e-12);  // mm → m
}

TEST(BodyTrackingJson, EmptyFile) {
  expectError("", "malformed JSON");
}
TEST(BodyTrackingJson, MissingFile) {
  try {
    readBodyTrackingJson("/nonexistent/body_tracking.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/body_tracking.json: cannot open"), std::string::npos);
  }
}
TEST(BodyTrackingJson, MalformedJson) {
  expectError("{\"frames\": [", "malformed JSON");
}
TEST(BodyTrackingJson, TruncatedJson) {
  const std::string full = R"({"frames":[)" + frameJson(jointsJson(32)) + "]}";
  expectError(full.substr(0, full.size() / 2), "malformed JSON");
}
TEST(BodyTrackingJson, WrongJointCount) {
  expectError(R"({"frames":[)" + frameJson(jointsJson(31)) + "]}", "must hold 32 joints, has 31");
}
TEST(BodyTrackingJson, NullCoordinateIsNotANumber) {
  expectError(R"({"frames":[)" + frameJson(jointsJson(32, "[null, 2.0, 1000.0]")) + "]}", "PELVIS");
  expectError(R"({"frames":[)" + frameJson(jointsJson(32, "[null, 2.0, 1000.0]")) + "]}", "not a number");
}
TEST(BodyTrackingJson, NanTokenIsRejected) {
  expectError(R"({"frames":[)" + frameJson(jointsJson(32, "[NaN, 2.0, 1000.0]")) + "]}", "malformed JSON");
}
TEST(BodyTrackingJson, InfiniteCoordinate) {
  expectError(R"({"frames":[)" + frameJson(jointsJson(32, "[1e999, 2.0, 1000.0]")) + "]}", "malformed JSON");
}
TEST(BodyTrackingJson, MissingFields) {
  expectError(R"({"frame":[]})", "missing field \"frames\"");
  expectError(R"({"frames":[{"bodies":[],"frame_id":0}]})", "timestamp_usec");
}
TEST(BodyTrackingJson, NumBodiesMismatch) {
  std::string f = frameJson(jointsJson(32));
  f.replace(f.find("\"num_bodies\":1"), 14, "\"num_bodies\":2");
  expectError(R"({"frames":[)" + f + "]}", "num_bodies");
}
TEST(BodyTrackingJson, TimestampOutOfRange) {  // −2⁶³ overflowed the nearest-capture search (UBSan)
  expectError(
      R"({"frames":[)" + frameJson(jointsJson(32), 0, std::numeric_limits<std::int64_t>::min()) + "]}",
      "timestamp_usec is -9223372036854775808; it must be within [0, 2^53]");
}
TEST(BodyTrackingJson, TimestampsGoingBackwards) {
  expectError(
      R"({"frames":[)" + frameJson(jointsJson(32), 0, 2000) + "," + frameJson(jointsJson(32), 1, 1000) + "]}",
      "backwards");
}
