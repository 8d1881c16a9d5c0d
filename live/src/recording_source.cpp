#include "sonopath/live/recording_source.hpp"

#include <algorithm>

#include "sonopath/control/periodic_clock.hpp"
#include "sonopath/core/error.hpp"

namespace sonopath::live {

RecordingSource::RecordingSource(std::unique_ptr<perception::Recording> recording,
                                 std::function<double()> robot_time_s,
                                 const Eigen::Isometry3d& base_from_camera)
    : recording_(std::move(recording)),
      robot_time_s_(std::move(robot_time_s)),
      intrinsics_(recording_->depthIntrinsics()),
      base_from_camera_(recording_->config().base_from_camera.value_or(base_from_camera)) {
  if (recording_->frameCount() < 1) throw InputError(recording_->path() + ": the recording has no frames");
}

double RecordingSource::lengthS() const {
  const auto first = recording_->frame(0).timestamp_usec;
  const auto last = recording_->frame(recording_->frameCount() - 1).timestamp_usec;
  return static_cast<double>(last - first) * 1e-6;
}

bool RecordingSource::next(system::CapturedFrame& out, const std::atomic<bool>& stop) {
  if (index_ >= recording_->frameCount() || stop.load()) return false;
  const std::int64_t decode_ns = control::monotonicNowNs();
  out.frame = recording_->frame(index_);
  out.camera_ms = static_cast<double>(control::monotonicNowNs() - decode_ns) * 1e-6;
  if (index_ == 0) start_ns_ = decode_ns, first_usec_ = out.frame.timestamp_usec;
  ++index_;
  const std::int64_t release_ns = start_ns_ + (out.frame.timestamp_usec - first_usec_) * 1000;
  while (control::monotonicNowNs() < release_ns && !stop.load())  // wake now and then for stop
    control::sleepUntilNs(std::min(release_ns, control::monotonicNowNs() + 50'000'000));
  if (stop.load()) return false;
  out.robot_time_s = robot_time_s_();
  out.capture_ns = control::monotonicNowNs();
  out.capture_realtime_ns = control::realtimeNowNs();
  return true;
}

}  // namespace sonopath::live
