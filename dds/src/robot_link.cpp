#include "sonopath/dds/robot_link.hpp"

#include <cmath>
#include <string>
#include <thread>
#include <vector>

#include "sensor_msgs.h"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath_msgs.h"
#include "wire.hpp"

namespace sonopath::dds {

using ScanTrajectoryMsg = sonopath_msgs_msg_dds__ScanTrajectory_;
using JointStateMsg = sensor_msgs_msg_dds__JointState_;
using StatusMsg = sonopath_msgs_msg_dds__ControlStatus_;

namespace {

constexpr auto kMaxPoints = static_cast<std::uint32_t>(navigation::TrajectoryUpdate::kMaxPoints);
constexpr auto kMaxHands = static_cast<std::uint32_t>(navigation::TrajectoryUpdate::kMaxHands);

// Why `m` cannot be used, or nullopt.
std::optional<DropReason> check(const ScanTrajectoryMsg& m, const std::string& base_frame) {
  if (!m.header.frame_id || base_frame != m.header.frame_id) return DropReason::kWrongFrame;
  if (!wire::finite(m.frame.position) || !wire::finite(m.frame.orientation)) return DropReason::kNonFinite;
  if (m.frame_valid && !wire::unit(m.frame.orientation)) return DropReason::kNotUnit;
  if (m.path._length > kMaxPoints || m.hands._length > kMaxHands || (m.path_valid && m.path._length < 2))
    return DropReason::kBadSize;
  for (std::uint32_t i = 0; i < m.path._length; ++i) {
    const auto& p = m.path._buffer[i];
    if (!wire::finite(p.position) || !wire::finite(p.orientation)) return DropReason::kNonFinite;
    if (m.path_valid && !wire::unit(p.orientation)) return DropReason::kNotUnit;
  }
  for (std::uint32_t i = 0; i < m.hands._length; ++i)
    if (!wire::finite(m.hands._buffer[i])) return DropReason::kNonFinite;
  return std::nullopt;
}

}  // namespace

struct RobotLink::Impl {
  Impl(const Domain& domain, LinkNames n, system::TrajectoryBuffer& b, std::function<double()> clock,
       const RobotLinkOptions& o)
      : names(std::move(n)),
        options(o),
        buffer(b),
        robot_time_s(std::move(clock)),
        participant(createParticipant(domain)),
        joint_states(participant.get(), kJointStatesTopic, &sensor_msgs_msg_dds__JointState__desc,
                     Qos::kDefault),
        status(participant.get(), kStatusTopic, &sonopath_msgs_msg_dds__ControlStatus__desc, Qos::kDefault),
        trajectories(
            participant.get(), kTrajectoryTopic, &sonopath_msgs_msg_dds__ScanTrajectory__desc, Qos::kDefault,
            [this](const ScanTrajectoryMsg& m, const dds_sample_info_t& info) { onTrajectory(m, info); }) {}

  // Cyclone's listener thread: checked, onto this PC's clocks, into the buffer.
  void onTrajectory(const ScanTrajectoryMsg& m, const dds_sample_info_t& info) {
    const std::int64_t now_rt = control::realtimeNowNs(), now_mono = control::monotonicNowNs();
    const double now_robot = robot_time_s();
    counters.received.fetch_add(1);
    // A new writer (a restarted perceive) counts its frames from 0 again. A number never seen is lost.
    if (info.publication_handle != publication)
      publication = info.publication_handle, last_frame.reset(), newest_seen.reset();
    if (newest_seen && m.frame_number > *newest_seen + 1)
      counters.lost.fetch_add(m.frame_number - *newest_seen - 1);
    if (!newest_seen || m.frame_number > *newest_seen) newest_seen = m.frame_number;
    const auto drop = [&](DropReason r) { counters.dropped[static_cast<std::size_t>(r)].fetch_add(1); };
    if (const auto why = check(m, names.base_frame)) return drop(*why);
    if (last_frame && m.frame_number <= *last_frame) return drop(DropReason::kOutOfOrder);
    const std::int64_t age_ns = now_rt - wire::nanoseconds(m.header.stamp) -
                                static_cast<std::int64_t>(std::llround(options.clock_offset_s * 1e9));
    if (static_cast<double>(age_ns) * 1e-9 < -options.future_tolerance_s)
      return drop(DropReason::kStampInFuture);
    last_frame = m.frame_number;

    navigation::TrajectoryUpdate& u = buffer.writeSlot();
    u.capture_time_s = now_robot - static_cast<double>(age_ns) * 1e-9;
    u.capture_monotonic_ns = now_mono - age_ns;
    u.frame_valid = m.frame_valid;
    u.frame_origin_m = wire::vector(m.frame.position);
    u.frame_orientation = wire::quaternion(m.frame.orientation);
    u.path_valid = m.path_valid;
    u.path_points = static_cast<int>(m.path._length);
    for (std::uint32_t i = 0; i < m.path._length; ++i) {
      u.path_position_m[i] = wire::vector(m.path._buffer[i].position);
      u.path_orientation[i] = wire::quaternion(m.path._buffer[i].orientation);
    }
    u.hands = static_cast<int>(m.hands._length);
    u.hands_truncated = m.hands_truncated;
    for (std::uint32_t i = 0; i < m.hands._length; ++i) u.hands_m[i] = wire::vector(m.hands._buffer[i]);
    buffer.publish();
    counters.accepted.fetch_add(1);
  }

  LinkNames names;
  RobotLinkOptions options;
  system::TrajectoryBuffer& buffer;
  std::function<double()> robot_time_s;
  LinkCounters counters;
  dds_instance_handle_t publication = 0;
  std::optional<std::uint32_t> last_frame, newest_seen;  // the last taken, the highest received
  Entity participant;
  Writer<JointStateMsg> joint_states;
  Writer<StatusMsg> status;
  Reader<ScanTrajectoryMsg> trajectories;  // last: its callback uses the members above
};

RobotLink::RobotLink(const Domain& domain, LinkNames names, system::TrajectoryBuffer& buffer,
                     std::function<double()> robot_time_s, const RobotLinkOptions& options)
    : impl_(std::make_unique<Impl>(domain, std::move(names), buffer, std::move(robot_time_s), options)) {}
RobotLink::~RobotLink() = default;

void RobotLink::run(control::LatestValueBuffer<control::RobotState>& states,
                    control::LatestValueBuffer<system::ControlStatus>& status,
                    const std::atomic<bool>& stop) {
  Impl& d = *impl_;
  std::vector<char*> names;
  for (auto& n : d.names.joints) names.push_back(n.data());
  std::vector<double> q(names.size()), dq(names.size());
  const int status_every =
      std::max(1, static_cast<int>(std::lround(d.options.joint_state_rate_hz / d.options.status_rate_hz)));
  control::PeriodicClock clock(static_cast<std::int64_t>(std::llround(1e9 / d.options.joint_state_rate_hz)));
  clock.start();
  std::string mode, reason;
  for (long tick = 0; !stop.load(); ++tick, clock.next()) {
    const auto stamp = wire::stamp(control::realtimeNowNs());
    if (const control::RobotState* s = states.readLatest(); s && names.size() == 7) {
      for (std::size_t j = 0; j < 7; ++j)
        q[j] = s->q[static_cast<Eigen::Index>(j)], dq[j] = s->dq[static_cast<Eigen::Index>(j)];
      JointStateMsg m{};
      m.header.stamp = stamp;
      m.header.frame_id = const_cast<char*>("");
      wire::view(m.name, names.data(), names.size());
      wire::view(m.position, q.data(), q.size());
      wire::view(m.velocity, dq.data(), dq.size());
      d.joint_states.write(m);
    }
    if (tick % status_every != 0) continue;
    if (const system::ControlStatus* c = status.readLatest()) {
      mode = navigation::modeName(c->mode);
      reason = control::stopReasonName(c->stop_reason);
      StatusMsg m{};
      m.header.stamp = stamp;
      m.header.frame_id = d.names.base_frame.data();
      m.mode = mode.data();
      m.a_h = c->a_h, m.a_p = c->a_p, m.a_f = c->a_f;
      m.progress_s = c->progress_s;
      m.progress_complete = c->progress_complete;
      m.trajectory_available = c->trajectory_available;
      m.stopped = c->stopped;
      m.stop_reason = reason.data();
      m.trajectories_received = d.counters.received.load();
      m.trajectories_accepted = d.counters.accepted.load();
      m.trajectories_dropped = d.counters.droppedTotal();
      d.status.write(m);
    }
  }
}

const LinkCounters& RobotLink::counters() const noexcept {
  return impl_->counters;
}
std::uint32_t RobotLink::matchedCameras() const noexcept {
  return impl_->trajectories.matched();
}

}  // namespace sonopath::dds
