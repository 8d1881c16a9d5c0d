#include "world_link.hpp"

#include <cmath>
#include <thread>

#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath/dds/link_names.hpp"
#include "sonopath_msgs.h"

namespace sonopath::apps {

namespace {

using WorldMsg = sonopath_msgs_msg_dds__WorldSnapshot_;

std::int64_t nanoseconds(const builtin_interfaces_msg_dds__Time_& t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + t.nanosec;
}

}  // namespace

struct WorldPublisher::Impl {
  Impl(const dds::Domain& domain, control::LatestValueBuffer<sim::WorldSnapshot>& s)
      : snapshots(s),
        participant(dds::createParticipant(domain)),
        writer(participant.get(), dds::kWorldTopic, &sonopath_msgs_msg_dds__WorldSnapshot__desc,
               dds::Qos::kLatest),
        thread([this] { loop(); }) {}
  ~Impl() {
    stop.store(true);
    thread.join();
  }
  void loop() {
    control::PeriodicClock clock(10'000'000);
    clock.start();
    char empty[] = "";
    while (!stop.load()) {
      if (const sim::WorldSnapshot* s = snapshots.readLatest()) {
        WorldMsg m{};
        m.header.stamp.sec = static_cast<std::int32_t>(s->realtime_ns / 1'000'000'000);
        m.header.stamp.nanosec = static_cast<std::uint32_t>(s->realtime_ns % 1'000'000'000);
        m.header.frame_id = empty;
        m.robot_time_s = s->time_s;
        for (int j = 0; j < 7; ++j) m.q[j] = s->q[j];
        const auto& p = s->people;
        m.patient_present = p.patient_present;
        m.patient_offset_m = {p.patient_offset_m.x(), p.patient_offset_m.y(), p.patient_offset_m.z()};
        m.lean_forward_rad = p.lean_forward_rad, m.lean_side_rad = p.lean_side_rad;
        m.neck_tilt_rad = p.neck_tilt_rad, m.head_yaw_rad = p.head_yaw_rad, m.head_nod_rad = p.head_nod_rad;
        m.doctor_present = p.doctor_present;
        m.doctor_hand_m = {p.doctor_hand_m.x(), p.doctor_hand_m.y(), p.doctor_hand_m.z()};
        writer.write(m);
      }
      clock.next();
    }
  }
  control::LatestValueBuffer<sim::WorldSnapshot>& snapshots;
  std::atomic<bool> stop{false};
  dds::Entity participant;
  dds::Writer<WorldMsg> writer;
  std::thread thread;  // last: it uses the members above
};

WorldPublisher::WorldPublisher(const dds::Domain& domain,
                               control::LatestValueBuffer<sim::WorldSnapshot>& snapshots)
    : impl_(std::make_unique<Impl>(domain, snapshots)) {}
WorldPublisher::~WorldPublisher() = default;

struct WorldSubscriber::Impl {
  Impl(const dds::Domain& domain, control::LatestValueBuffer<sim::WorldSnapshot>& s)
      : snapshots(s),
        participant(dds::createParticipant(domain)),
        reader(participant.get(), dds::kWorldTopic, &sonopath_msgs_msg_dds__WorldSnapshot__desc,
               dds::Qos::kLatest, [this](const WorldMsg& m, const dds_sample_info_t&) { onWorld(m); }) {}
  void onWorld(const WorldMsg& m) {
    sim::WorldSnapshot& s = snapshots.writeSlot();
    s.time_s = m.robot_time_s;
    s.realtime_ns = nanoseconds(m.header.stamp);
    for (int j = 0; j < 7; ++j) s.q[j] = m.q[j];
    auto& p = s.people;
    p.patient_present = m.patient_present;
    p.patient_offset_m = {m.patient_offset_m.x, m.patient_offset_m.y, m.patient_offset_m.z};
    p.lean_forward_rad = m.lean_forward_rad, p.lean_side_rad = m.lean_side_rad;
    p.neck_tilt_rad = m.neck_tilt_rad, p.head_yaw_rad = m.head_yaw_rad, p.head_nod_rad = m.head_nod_rad;
    p.doctor_present = m.doctor_present;
    p.doctor_hand_m = {m.doctor_hand_m.x, m.doctor_hand_m.y, m.doctor_hand_m.z};
    snapshots.publish();
    received.fetch_add(1);
  }
  control::LatestValueBuffer<sim::WorldSnapshot>& snapshots;
  std::atomic<long> received{0};
  dds::Entity participant;
  dds::Reader<WorldMsg> reader;  // last: its callback uses the members above
};

WorldSubscriber::WorldSubscriber(const dds::Domain& domain,
                                 control::LatestValueBuffer<sim::WorldSnapshot>& snapshots)
    : impl_(std::make_unique<Impl>(domain, snapshots)) {}
WorldSubscriber::~WorldSubscriber() = default;
long WorldSubscriber::received() const noexcept {
  return impl_->received.load();
}

}  // namespace sonopath::apps
