#include "sonopath/dds/driver_source.hpp"

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <map>
#include <mutex>
#include <optional>

#include "sensor_msgs.h"
#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/dds/endpoint.hpp"
#include "sonopath/perception/joint_id.hpp"
#include "visualization_msgs.h"
#include "wire.hpp"

namespace sonopath::dds {

namespace {

using ImageMsg = sensor_msgs_msg_dds__Image_;
using InfoMsg = sensor_msgs_msg_dds__CameraInfo_;
using MarkersMsg = visualization_msgs_msg_dds__MarkerArray_;

std::optional<perception::DepthMode> modeOfSize(std::uint32_t width, std::uint32_t height) {
  for (const auto m : {perception::DepthMode::kNfovUnbinned, perception::DepthMode::kNfov2x2Binned,
                       perception::DepthMode::kWfovUnbinned, perception::DepthMode::kWfov2x2Binned}) {
    const auto g = perception::geometry(m);
    if (static_cast<std::uint32_t>(g.width) == width && static_cast<std::uint32_t>(g.height) == height)
      return m;
  }
  return std::nullopt;
}

}  // namespace

struct DriverSource::Impl {
  struct Pending {
    cv::Mat depth_mm;
    std::vector<perception::Body> bodies;
    bool image = false, markers = false;
  };

  explicit Impl(const Domain& domain, const DriverSourceOptions& o)
      : options(o),
        participant(createParticipant(domain)),
        info(participant.get(), (o.topic_prefix + "depth/camera_info").c_str(),
             &sensor_msgs_msg_dds__CameraInfo__desc, Qos::kSensorData,
             [this](const InfoMsg& m, const dds_sample_info_t&) { onInfo(m); }),
        images(participant.get(), (o.topic_prefix + "depth/image_raw").c_str(),
               &sensor_msgs_msg_dds__Image__desc, Qos::kSensorData,
               [this](const ImageMsg& m, const dds_sample_info_t&) { onImage(m); }),
        markers(participant.get(), (o.topic_prefix + "body_tracking_data").c_str(),
                &visualization_msgs_msg_dds__MarkerArray__desc, Qos::kSensorData,
                [this](const MarkersMsg& m, const dds_sample_info_t&) { onMarkers(m); }) {}

  void onInfo(const InfoMsg& m) {
    std::lock_guard lock(mutex);
    ++counts.camera_infos;
    if (intrinsics || m.d._length != 8 || !m.distortion_model ||
        std::strcmp(m.distortion_model, "rational_polynomial") != 0)
      return;
    const auto mode = modeOfSize(m.width, m.height);
    if (!mode) return;
    std::array<double, 8> d{};
    for (std::size_t i = 0; i < 8; ++i) d[i] = m.d._buffer[i];
    intrinsics = perception::CameraIntrinsics::fromPixels(
        static_cast<int>(m.width), static_cast<int>(m.height), m.k[0], m.k[4], m.k[2], m.k[5], d);
    config = options.recording;
    config.depth_mode = *mode;
    ready.notify_all();
  }

  void onImage(const ImageMsg& m) {
    std::lock_guard lock(mutex);
    ++counts.images;
    const bool fits = intrinsics && m.width == static_cast<std::uint32_t>(intrinsics->width()) &&
                      m.height == static_cast<std::uint32_t>(intrinsics->height());
    if (!fits || !m.encoding || std::strcmp(m.encoding, "16UC1") != 0 || m.is_bigendian != 0 ||
        m.step != 2 * m.width || m.data._length != static_cast<std::uint64_t>(m.step) * m.height) {
      ++counts.rejected_images;
      return;
    }
    Pending& p = pending[wire::nanoseconds(m.header.stamp)];
    p.depth_mm = cv::Mat(static_cast<int>(m.height), static_cast<int>(m.width), CV_16UC1);
    std::memcpy(p.depth_mm.data, m.data._buffer, m.data._length);
    p.image = true;
    release(wire::nanoseconds(m.header.stamp));
  }

  void onMarkers(const MarkersMsg& m) {
    std::lock_guard lock(mutex);
    ++counts.marker_arrays;
    if (m.markers._length == 0) return;
    const std::int64_t stamp = wire::nanoseconds(m.markers._buffer[0].header.stamp);
    Pending& p = pending[stamp];
    for (std::uint32_t i = 0; i < m.markers._length; ++i) {
      const auto& mk = m.markers._buffer[i];
      const int body_id = mk.id / 100, joint = mk.id % 100;
      if (mk.id < 0 || joint >= perception::kJointCount || !wire::finite(mk.pose.position)) continue;
      auto it =
          std::find_if(p.bodies.begin(), p.bodies.end(), [&](const auto& b) { return b.id == body_id; });
      if (it == p.bodies.end()) {
        p.bodies.emplace_back();
        p.bodies.back().id = body_id;
        it = std::prev(p.bodies.end());
      }
      it->joints_m[static_cast<std::size_t>(joint)] = wire::vector(mk.pose.position);
    }
    p.markers = true;
    release(stamp);
  }

  // Under the lock: frames go to `frames` in stamp order — each once complete, or once its markers are
  // overdue (`newest` is the latest stamp seen); markers whose image never came are dropped when overdue.
  void release(std::int64_t newest) {
    const auto wait_ns = static_cast<std::int64_t>(options.markers_wait_s * 1e9);
    while (!pending.empty()) {
      const auto it = pending.begin();
      const bool complete = it->second.image && it->second.markers;
      const bool overdue = newest - it->first > wait_ns;
      if (!complete && !overdue) break;  // a later frame waits for this one
      if (it->second.image) {
        frames.push_back({it->first, std::move(it->second)});
        counts.frames += 1, counts.frames_without_bodies += !complete;
      }
      pending.erase(it);
    }
    if (!frames.empty()) ready.notify_all();
  }

  DriverSourceOptions options;
  mutable std::mutex mutex;
  std::condition_variable ready;
  std::optional<perception::CameraIntrinsics> intrinsics;
  perception::RecordingConfig config;
  std::map<std::int64_t, Pending> pending;  // by stamp
  std::deque<std::pair<std::int64_t, Pending>> frames;
  DriverCounts counts;
  int index = 0;
  std::optional<std::int64_t> first_stamp;
  Eigen::Isometry3d default_base_from_camera = Eigen::Isometry3d::Identity();
  Entity participant;
  Reader<InfoMsg> info;  // the readers last: their callbacks use the members above
  Reader<ImageMsg> images;
  Reader<MarkersMsg> markers;
};

DriverSource::DriverSource(const Domain& domain, const DriverSourceOptions& options)
    : impl_(std::make_unique<Impl>(domain, options)) {
  std::unique_lock lock(impl_->mutex);
  if (!impl_->ready.wait_for(lock, std::chrono::duration<double>(options.wait_for_driver_s),
                             [&] { return impl_->intrinsics.has_value(); }))
    throw InputError(options.topic_prefix +
                     "depth/camera_info: no rational_polynomial camera_info on domain " +
                     std::to_string(domain.id) + " within " + std::to_string(options.wait_for_driver_s) +
                     " s (is the Azure Kinect driver running?)");
}

DriverSource::~DriverSource() = default;

bool DriverSource::next(system::CapturedFrame& out, const std::atomic<bool>& stop) {
  Impl& d = *impl_;
  std::unique_lock lock(d.mutex);
  while (d.frames.empty()) {
    if (stop.load()) return false;
    d.ready.wait_for(lock, std::chrono::milliseconds(50));
  }
  auto [stamp, p] = std::move(d.frames.front());
  d.frames.pop_front();
  if (!d.first_stamp) d.first_stamp = stamp;
  lock.unlock();
  out.frame = {};
  out.frame.index = d.index++;
  out.frame.timestamp_usec = (stamp - *d.first_stamp) / 1000;  // from the first frame, as a recording's
  out.frame.depth_mm = std::move(p.depth_mm);
  out.frame.bodies = std::move(p.bodies);
  out.capture_realtime_ns = stamp;
  out.capture_ns = control::monotonicNowNs() - (control::realtimeNowNs() - stamp);
  out.robot_time_s = d.options.robot_time_s ? d.options.robot_time_s() : 0.0;
  out.camera_ms = 0.0;
  return true;
}

const perception::CameraIntrinsics& DriverSource::depthIntrinsics() const {
  return *impl_->intrinsics;
}
const perception::RecordingConfig& DriverSource::recordingConfig() const {
  return impl_->config;
}
Eigen::Isometry3d DriverSource::baseFromCamera() const {
  return impl_->config.base_from_camera.value_or(impl_->default_base_from_camera);
}
void DriverSource::setDefaultBaseFromCamera(const Eigen::Isometry3d& base_from_camera) {
  impl_->default_base_from_camera = base_from_camera;
}
DriverCounts DriverSource::counts() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->counts;
}

}  // namespace sonopath::dds
