#include "sonopath/system/trajectory_sink.hpp"

namespace sonopath::system {

void BufferSink::publish(const core::ScanTrajectory& trajectory, const CapturedFrame& frame,
                         const Eigen::Isometry3d& base_from_camera) {
  navigation::TrajectoryUpdate& u = buffer_.writeSlot();
  navigation::fillTrajectoryUpdate(trajectory, base_from_camera, frame.robot_time_s, u);
  u.capture_monotonic_ns = frame.capture_ns;
  buffer_.publish();
}

}  // namespace sonopath::system
