#include "sonopath/perception_io/trajectory_json_writer.hpp"

#include <gtest/gtest.h>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/probe_pose.hpp"
#include "sonopath/perception_io/trajectory_json.hpp"

using namespace sonopath;

namespace {

std::vector<core::ScanTrajectory> frames() {
  core::ScanTrajectory valid;
  valid.index = 0;
  valid.timestamp_usec = 1000;
  valid.valid = true;
  valid.frame.origin_m = {0.1, 0.2, 0.9};
  valid.skin_points_m = {{0, 0, 1}};
  valid.normals = {{0, 0, 1}};
  valid.poses = {core::probePoseAt({0, 0, 1}, {0, 0, 1}, {0, -1, 0}, 0.03)};
  core::ScanTrajectory invalid;
  invalid.index = 1;
  invalid.timestamp_usec = 34333;
  invalid.reason = core::InvalidReason::kMeasurementTooFar;
  return {valid, invalid, valid};
}

}  // namespace

// The oracle is the whole-file writer: the streamed file has its bytes, for none, one and several frames,
// and reads back.
TEST(TrajectoryJsonWriter, WritesTheWholeFileWritersBytes) {
  test::TempDir dir;
  const auto all = frames();
  for (std::size_t n = 0; n <= all.size(); ++n) {
    const std::vector<core::ScanTrajectory> some(all.begin(), all.begin() + static_cast<long>(n));
    const auto whole = (dir.path() / "whole.json").string(),
               streamed = (dir.path() / "streamed.json").string();
    perception::writeTrajectoryJson(whole, some);
    perception::TrajectoryJsonWriter w(streamed);
    for (const auto& f : some) w.write(f);
    w.close();
    EXPECT_EQ(test::readText(streamed), test::readText(whole)) << n;
    EXPECT_EQ(perception::readTrajectoryJson(streamed).size(), n);
  }
}

TEST(TrajectoryJsonWriter, AFileThatCannotBeWrittenIsNamed) {
  try {
    perception::TrajectoryJsonWriter w("/nonexistent-dir/trajectory.json");
    FAIL() << "opened";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/trajectory.json"), std::string::npos);
  }
  if (std::filesystem::exists("/dev/full")) {  // every write fails there: the close says so
    perception::TrajectoryJsonWriter w("/dev/full");
    for (int i = 0; i < 200; ++i) w.write(frames()[0]);
    EXPECT_THROW(w.close(), InputError);
  }
}
