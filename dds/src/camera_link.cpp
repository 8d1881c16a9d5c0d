#include "sonopath/dds/camera_link.hpp"

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "geometry_msgs.h"
#include "sensor_msgs.h"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath_msgs.h"
#include "tf2_msgs.h"
#include "wire.hpp"

namespace sonopath::dds {

using ScanTrajectoryMsg = sonopath_msgs_msg_dds__ScanTrajectory_;
using JointStateMsg = sensor_msgs_msg_dds__JointState_;
using PoseArrayMsg = geometry_msgs_msg_dds__PoseArray_;
using TfMsg = tf2_msgs_msg_dds__TFMessage_;

struct CameraLink::Impl {
  // One frame's message as it will be sent (owned: it may wait in the delay queue).
  struct Item {
    navigation::TrajectoryUpdate update;
    std::int64_t stamp_ns = 0, due_ns = 0;
    std::uint8_t reason = 0;
    Eigen::Isometry3d base_from_camera = Eigen::Isometry3d::Identity();
  };

  Impl(const Domain& domain, LinkNames n, double delay_s)
      : names(std::move(n)),
        delay_ns(static_cast<std::int64_t>(delay_s * 1e9)),
        participant(createParticipant(domain)),
        trajectories(participant.get(), kTrajectoryTopic, &sonopath_msgs_msg_dds__ScanTrajectory__desc,
                     Qos::kDefault),
        poses(participant.get(), kProbePosesTopic, &geometry_msgs_msg_dds__PoseArray__desc, Qos::kDefault),
        tf(participant.get(), kTfTopic, &tf2_msgs_msg_dds__TFMessage__desc, Qos::kTf),
        joint_states(participant.get(), kJointStatesTopic, &sensor_msgs_msg_dds__JointState__desc,
                     Qos::kDefault,
                     [this](const JointStateMsg& m, const dds_sample_info_t&) { onJointState(m); }) {
    path.reserve(navigation::TrajectoryUpdate::kMaxPoints);
    hands.reserve(navigation::TrajectoryUpdate::kMaxHands);
    base_poses.reserve(navigation::TrajectoryUpdate::kMaxPoints);
    if (delay_ns > 0) delayer = std::thread([this] { delayLoop(); });
  }
  ~Impl() {
    if (!delayer.joinable()) return;
    {
      std::lock_guard lock(queue_mutex);
      stopping = true;
    }
    queue_ready.notify_all();
    delayer.join();
  }

  // The delay's thread: each item sent when due, in order.
  void delayLoop() {
    std::unique_lock lock(queue_mutex);
    for (;;) {
      queue_ready.wait(lock, [&] { return stopping || !queue.empty(); });
      if (stopping) return;
      const std::int64_t due = queue.front()->due_ns;
      if (control::monotonicNowNs() < due) {
        queue_ready.wait_for(lock, std::chrono::nanoseconds(due - control::monotonicNowNs()));
        continue;
      }
      auto item = std::move(queue.front());
      queue.pop_front();
      lock.unlock();
      send(*item);
      lock.lock();
    }
  }

  void send(const Item& item);

  // Cyclone's listener thread: q in names.joints' order, when every joint is there.
  void onJointState(const JointStateMsg& m) {
    joint_states_received.fetch_add(1);
    if (m.name._length != m.position._length || names.joints.size() != 7) return;
    control::RobotState s;
    for (std::size_t j = 0; j < 7; ++j) {
      std::uint32_t k = 0;
      while (k < m.name._length && names.joints[j] != m.name._buffer[k]) ++k;
      if (k == m.name._length || !std::isfinite(m.position._buffer[k])) return;
      s.q[static_cast<Eigen::Index>(j)] = m.position._buffer[k];
    }
    s.time_s = 1e-9 * static_cast<double>(wire::nanoseconds(m.header.stamp));
    control::RobotState& slot = states.writeSlot();
    slot = s;
    states.publish();
  }

  LinkNames names;
  std::int64_t delay_ns = 0;
  Entity participant;
  Writer<ScanTrajectoryMsg> trajectories;
  Writer<PoseArrayMsg> poses;
  Writer<TfMsg> tf;
  control::LatestValueBuffer<control::RobotState> states;
  LinkCounters counters;
  std::atomic<long> joint_states_received{0};
  std::uint32_t frame_number = 0;
  Item item;  // the undelayed path's, reused
  std::mutex queue_mutex;
  std::condition_variable queue_ready;
  std::deque<std::unique_ptr<Item>> queue;
  bool stopping = false;
  std::thread delayer;
  std::vector<geometry_msgs_msg_dds__Pose_> path, base_poses;
  std::vector<geometry_msgs_msg_dds__Point_> hands;
  Reader<JointStateMsg> joint_states;  // last: its callback uses the members above
};

CameraLink::CameraLink(const Domain& domain, LinkNames names, double publish_delay_s)
    : impl_(std::make_unique<Impl>(domain, std::move(names), publish_delay_s)) {}
CameraLink::~CameraLink() = default;

void CameraLink::publish(const core::ScanTrajectory& trajectory, const system::CapturedFrame& frame,
                         const Eigen::Isometry3d& base_from_camera) {
  Impl& d = *impl_;
  const auto fill = [&](Impl::Item& item) {
    navigation::fillTrajectoryUpdate(trajectory, base_from_camera, frame.robot_time_s, item.update);
    item.stamp_ns = frame.capture_realtime_ns;
    item.reason = static_cast<std::uint8_t>(trajectory.reason);
    item.base_from_camera = base_from_camera;
  };
  if (d.delay_ns <= 0) {
    fill(d.item);
    d.send(d.item);
    return;
  }
  auto item = std::make_unique<Impl::Item>();
  fill(*item);
  item->due_ns = control::monotonicNowNs() + d.delay_ns;
  {
    std::lock_guard lock(d.queue_mutex);
    d.queue.push_back(std::move(item));
  }
  d.queue_ready.notify_all();
}

void CameraLink::Impl::send(const Item& item) {
  Impl& d = *this;
  const navigation::TrajectoryUpdate& u = item.update;
  const Eigen::Isometry3d& base_from_camera = item.base_from_camera;
  const auto stamp = wire::stamp(item.stamp_ns);
  char* base_frame = d.names.base_frame.data();

  ScanTrajectoryMsg m{};
  m.header.stamp = stamp;
  m.header.frame_id = base_frame;
  m.frame_number = d.frame_number++;
  m.frame_valid = u.frame_valid;
  m.frame = wire::pose(u.frame_origin_m, u.frame_orientation);
  m.path_valid = u.path_valid;
  m.invalid_reason = item.reason;
  d.path.clear();
  for (int i = 0; i < u.path_points; ++i) {
    const auto k = static_cast<std::size_t>(i);
    d.path.push_back(wire::pose(u.path_position_m[k], u.path_orientation[k]));
  }
  wire::view(m.path, d.path.data(), d.path.size());
  m.hands_truncated = u.hands_truncated;
  d.hands.clear();
  for (int i = 0; i < u.hands; ++i) d.hands.push_back(wire::point(u.hands_m[static_cast<std::size_t>(i)]));
  wire::view(m.hands, d.hands.data(), d.hands.size());
  (d.trajectories.write(m) ? d.counters.published : d.counters.publish_failed).fetch_add(1);

  // rviz2's views: where the camera and the scan frame are, and the probe poses in the base frame.
  geometry_msgs_msg_dds__TransformStamped_ transforms[2]{};
  const Eigen::Quaterniond camera_q(base_from_camera.linear());
  transforms[0].header.stamp = stamp;
  transforms[0].header.frame_id = base_frame;
  transforms[0].child_frame_id = d.names.camera_frame.data();
  transforms[0].transform.translation = {base_from_camera.translation().x(),
                                         base_from_camera.translation().y(),
                                         base_from_camera.translation().z()};
  transforms[0].transform.rotation = wire::quaternion(camera_q);
  std::size_t n = 1;
  if (u.frame_valid) {
    transforms[1].header.stamp = stamp;
    transforms[1].header.frame_id = base_frame;
    transforms[1].child_frame_id = d.names.scan_frame.data();
    transforms[1].transform.translation = {u.frame_origin_m.x(), u.frame_origin_m.y(), u.frame_origin_m.z()};
    transforms[1].transform.rotation = wire::quaternion(u.frame_orientation);
    n = 2;
  }
  TfMsg tf{};
  wire::view(tf.transforms, transforms, n);
  d.tf.write(tf);
  d.base_poses.clear();
  if (u.frame_valid && u.path_valid)
    for (int i = 0; i < u.path_points; ++i) {
      const auto k = static_cast<std::size_t>(i);
      d.base_poses.push_back(wire::pose(u.frame_origin_m + u.frame_orientation * u.path_position_m[k],
                                        u.frame_orientation * u.path_orientation[k]));
    }
  PoseArrayMsg poses{};
  poses.header.stamp = stamp;
  poses.header.frame_id = base_frame;
  wire::view(poses.poses, d.base_poses.data(), d.base_poses.size());
  d.poses.write(poses);
}

control::LatestValueBuffer<control::RobotState>& CameraLink::robotStates() noexcept {
  return impl_->states;
}
const LinkCounters& CameraLink::counters() const noexcept {
  return impl_->counters;
}
long CameraLink::jointStatesReceived() const noexcept {
  return impl_->joint_states_received.load();
}
std::uint32_t CameraLink::matchedControllers() const noexcept {
  return impl_->trajectories.matched();
}

}  // namespace sonopath::dds
