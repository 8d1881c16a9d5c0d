// The two ends of the link in one process, on a domain of their own: what the camera node publishes arrives
// in the control node's buffer as fillTrajectoryUpdate made it (moved onto the robot's clock), and every bad
// message is dropped with its reason before it reaches the buffer. Waits are bounded (a few seconds at most).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "driver_writers.hpp"
#include "sensor_msgs.h"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/probe_pose.hpp"
#include "sonopath/dds/camera_link.hpp"
#include "sonopath/dds/driver_source.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath/dds/robot_link.hpp"
#include "sonopath_msgs.h"
#include "visualization_msgs.h"

using namespace sonopath;

namespace {

int domainFor(int test) {
  return 100 + (static_cast<int>(getpid()) * 7 + test) % 100;
}

dds::LinkNames names() {
  dds::LinkNames n;
  n.joints = {"j1", "j2", "j3", "j4", "j5", "j6", "j7"};
  return n;
}

// Polls `done` every 10 ms for at most `limit_s`.
template <typename F>
bool within(double limit_s, F done) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

// A valid trajectory in the camera frame: a straight line of poses 3 cm under a skin along x.
core::ScanTrajectory trajectory() {
  core::ScanTrajectory t;
  t.valid = true;
  t.frame.origin_m = {0.05, -0.02, 0.9};
  t.frame.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (int i = 0; i < 20; ++i) {
    const Eigen::Vector3d skin = t.frame.toParent({0.002 * i, 0.05, 0.0});
    t.poses.push_back(core::probePoseAt(skin, -t.frame.rotation.col(1), t.frame.rotation.col(0), 0.03));
  }
  return t;
}

}  // namespace

TEST(Link, ATrajectoryArrivesAsFillTrajectoryUpdateMadeIt) {
  const int domain = domainFor(1);
  system::TrajectoryBuffer buffer;
  const double robot_now_s = 42.0;  // the robot's clock, frozen for the test
  dds::RobotLink robot(domain, names(), buffer, [&] { return robot_now_s; });
  dds::CameraLink camera(domain, names());
  ASSERT_TRUE(within(5.0, [&] { return camera.matchedControllers() == 1 && robot.matchedCameras() == 1; }));

  Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  base_from_camera.linear() =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  base_from_camera.translation() = Eigen::Vector3d(0.4, -0.8, 1.1);
  system::CapturedFrame frame;
  frame.robot_time_s = 3.0;
  frame.capture_realtime_ns = control::realtimeNowNs() - 40'000'000;  // captured 40 ms ago
  const auto t = trajectory();
  camera.publish(t, frame, base_from_camera);
  ASSERT_TRUE(within(5.0, [&] { return robot.counters().accepted.load() == 1; }));

  navigation::TrajectoryUpdate want;
  navigation::fillTrajectoryUpdate(t, base_from_camera, 0.0, want);
  bool fresh = false;
  const navigation::TrajectoryUpdate* got = buffer.readLatest(&fresh);
  ASSERT_NE(got, nullptr);
  EXPECT_TRUE(fresh);
  // On the robot's clock: now minus the age, ≥ 40 ms (the message took its own time on top).
  EXPECT_LT(got->capture_time_s, robot_now_s - 0.040);
  EXPECT_GT(got->capture_time_s, robot_now_s - 1.0);
  EXPECT_EQ(got->frame_valid, want.frame_valid);
  EXPECT_LT((got->frame_origin_m - want.frame_origin_m).norm(), 1e-12);
  EXPECT_LT(got->frame_orientation.angularDistance(want.frame_orientation), 1e-12);
  EXPECT_EQ(got->path_valid, want.path_valid);
  ASSERT_EQ(got->path_points, want.path_points);
  for (int i = 0; i < want.path_points; ++i) {
    const auto k = static_cast<std::size_t>(i);
    EXPECT_LT((got->path_position_m[k] - want.path_position_m[k]).norm(), 1e-12) << i;
    EXPECT_LT(got->path_orientation[k].angularDistance(want.path_orientation[k]), 1e-12) << i;
  }
  EXPECT_EQ(camera.counters().published.load(), 1u);
}

TEST(Link, EveryBadMessageIsDroppedWithItsReason) {
  const int domain = domainFor(2);
  system::TrajectoryBuffer buffer;
  dds::RobotLink robot(domain, names(), buffer, [] { return 10.0; });
  const dds::Entity participant = dds::createParticipant(domain);
  dds::Writer<sonopath_msgs_msg_dds__ScanTrajectory_> rogue(participant.get(), dds::kTrajectoryTopic,
                                                            &sonopath_msgs_msg_dds__ScanTrajectory__desc,
                                                            dds::Qos::kDefault);
  ASSERT_TRUE(within(5.0, [&] { return rogue.matched() == 1; }));

  std::vector<geometry_msgs_msg_dds__Pose_> path(10);
  for (std::size_t i = 0; i < path.size(); ++i)
    path[i] = {{0.01 * static_cast<double>(i), 0, 0}, {0, 0, 0, 1}};
  char base[] = "panda_link0", other[] = "camera";
  std::uint32_t number = 0;
  const auto message = [&] {
    sonopath_msgs_msg_dds__ScanTrajectory_ m{};
    const std::int64_t now = control::realtimeNowNs();
    m.header.stamp = {static_cast<std::int32_t>(now / 1'000'000'000),
                      static_cast<std::uint32_t>(now % 1'000'000'000)};
    m.header.frame_id = base;
    m.frame_number = number++;
    m.frame_valid = true;
    m.frame = {{0.5, 0, 0.3}, {0, 0, 0, 1}};
    m.path_valid = true;
    m.path._buffer = path.data();
    m.path._length = m.path._maximum = static_cast<std::uint32_t>(path.size());
    return m;
  };
  using dds::DropReason;
  const auto sendExpecting = [&](sonopath_msgs_msg_dds__ScanTrajectory_ m, std::optional<DropReason> why) {
    const auto accepted = robot.counters().accepted.load();
    const auto dropped = why ? robot.counters().dropped[static_cast<std::size_t>(*why)].load() : 0;
    ASSERT_TRUE(rogue.write(m));
    if (why)
      EXPECT_TRUE(within(5.0, [&] {
        return robot.counters().dropped[static_cast<std::size_t>(*why)].load() > dropped;
      })) << dds::dropReasonName(*why);
    else
      EXPECT_TRUE(within(5.0, [&] { return robot.counters().accepted.load() > accepted; }));
  };

  sendExpecting(message(), std::nullopt);
  auto m = message();
  m.frame.position.x = std::numeric_limits<double>::quiet_NaN();
  sendExpecting(m, DropReason::kNonFinite);
  m = message();
  path[3].position.y = std::numeric_limits<double>::infinity();
  sendExpecting(m, DropReason::kNonFinite);
  path[3].position.y = 0.0;
  m = message();
  m.frame.orientation.w = 0.5;
  sendExpecting(m, DropReason::kNotUnit);
  m = message();
  m.header.frame_id = other;
  sendExpecting(m, DropReason::kWrongFrame);
  m = message();
  m.header.stamp.sec += 10;  // ten seconds from now
  sendExpecting(m, DropReason::kStampInFuture);
  m = message();
  m.path._length = 1;  // a valid path of one pose
  sendExpecting(m, DropReason::kBadSize);
  m = message();
  m.frame_number = 0;  // older than the last accepted
  sendExpecting(m, DropReason::kOutOfOrder);
  // Then a good one again, two numbers on: 7 (overwritten above), 8 and 9 never arrived.
  number += 2;
  sendExpecting(message(), std::nullopt);
  EXPECT_EQ(robot.counters().accepted.load(), 2u);
  EXPECT_EQ(robot.counters().droppedTotal(), 7u);
  EXPECT_EQ(robot.counters().lost.load(), 3u);
  const navigation::TrajectoryUpdate* last = buffer.readLatest();
  ASSERT_NE(last, nullptr);
  EXPECT_TRUE(last->frame_origin_m.allFinite());
  EXPECT_EQ(last->path_points, 10);
}

// The driver's topics: an image of another encoding or size is counted and dropped; a good image and its
// markers make one frame with the skeleton where the markers put it.
TEST(Link, TheDriverSourceTakesWhatItCanReadAndCountsTheRest) {
  const int domain = domainFor(3);
  test::DriverWriters driver(domain);
  auto& info = driver.info;
  auto& image = driver.image;
  auto& markers = driver.markers;
  char model[] = "rational_polynomial", frame[] = "depth_camera_link", mono16[] = "16UC1", mono8[] = "8UC1",
       empty[] = "";
  std::vector<double> d = {0.5, -0.1, 1e-4, -2e-4, 0.01, 0.8, -0.05, 0.02};
  std::atomic<bool> constructed{false};
  std::thread announcer([&] {  // camera_info until the source has it, as the driver sends it with each image
    while (!constructed.load()) {
      sensor_msgs_msg_dds__CameraInfo_ ci{};
      ci.header.frame_id = frame;
      ci.width = 320, ci.height = 288;
      ci.distortion_model = model;
      ci.d = {8, 8, d.data(), false};
      const double k[9] = {252.3, 0, 163.0, 0, 252.4, 167.5, 0, 0, 1};
      std::copy(k, k + 9, ci.k);
      info.write(ci);
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  });
  dds::DriverSourceOptions options;
  options.wait_for_driver_s = 5.0;
  dds::DriverSource source(domain, options);
  constructed.store(true);
  announcer.join();
  EXPECT_EQ(source.recordingConfig().depth_mode, perception::DepthMode::kNfov2x2Binned);
  EXPECT_DOUBLE_EQ(source.depthIntrinsics().fx(), 252.3);
  EXPECT_DOUBLE_EQ(source.depthIntrinsics().opencvDistortion()[5], 0.8);  // k4
  ASSERT_TRUE(within(5.0, [&] { return image.matched() == 1 && markers.matched() == 1; }));

  std::vector<std::uint16_t> pixels(320 * 288, 900);
  const auto send = [&](char* encoding, std::uint32_t width, std::uint32_t height, std::int32_t sec) {
    sensor_msgs_msg_dds__Image_ im{};
    im.header.stamp = {sec, 0};
    im.header.frame_id = frame;
    im.width = width, im.height = height, im.step = 2 * width;
    im.encoding = encoding;
    const auto bytes = 2 * width * height;
    im.data = {bytes, bytes, reinterpret_cast<std::uint8_t*>(pixels.data()), false};
    ASSERT_TRUE(image.write(im));
  };
  send(mono8, 320, 288, 100);   // another encoding
  send(mono16, 160, 144, 101);  // another size than the camera_info's
  send(mono16, 320, 288, 102);
  visualization_msgs_msg_dds__Marker_ m{};
  m.header.stamp = {102, 0};
  m.header.frame_id = frame;
  m.ns = empty, m.text = empty, m.mesh_resource = empty;
  m.id = 3 * 100 + static_cast<int>(perception::JointId::kNeck);
  m.pose.position = {0.1, -0.05, 0.9};
  m.pose.orientation.w = 1;
  visualization_msgs_msg_dds__MarkerArray_ array{};
  array.markers = {1, 1, &m, false};
  ASSERT_TRUE(markers.write(array));

  std::atomic<bool> stop{false}, done{false};
  std::thread timeout([&] {  // next() waits for a frame: give up after 5 s
    within(5.0, [&] { return done.load(); });
    stop.store(true);
  });
  system::CapturedFrame f;
  const bool got = source.next(f, stop);
  done.store(true);
  timeout.join();
  ASSERT_TRUE(got);
  EXPECT_EQ(f.frame.depth_mm.cols, 320);
  EXPECT_EQ(f.frame.depth_mm.at<std::uint16_t>(10, 10), 900);
  EXPECT_EQ(f.capture_realtime_ns, 102'000'000'000);
  ASSERT_EQ(f.frame.bodies.size(), 1u);
  EXPECT_EQ(f.frame.bodies[0].id, 3);
  EXPECT_LT((f.frame.bodies[0].joint(perception::JointId::kNeck) - Eigen::Vector3d(0.1, -0.05, 0.9)).norm(),
            1e-12);
  EXPECT_EQ(source.counts().rejected_images, 2);
  EXPECT_EQ(source.counts().frames, 1);
}
