#include "sonopath/navigation/trajectory_update.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace sonopath::navigation {

void fillTrajectoryUpdate(const core::ScanTrajectory& perception, const Eigen::Isometry3d& base_from_camera,
                          double capture_time_s, TrajectoryUpdate& out) {
  const int n = static_cast<int>(perception.poses.size());
  if (n > TrajectoryUpdate::kMaxPoints)
    throw std::invalid_argument("trajectory of frame " + std::to_string(perception.index) + " has " +
                                std::to_string(n) + " poses; a TrajectoryUpdate holds at most " +
                                std::to_string(TrajectoryUpdate::kMaxPoints));
  const Eigen::Matrix3d camera_rotation = base_from_camera.linear();
  const core::ScanFrame& f = perception.frame;
  out.capture_time_s = capture_time_s;
  out.frame_valid = perception.frame_valid;
  out.frame_origin_m = base_from_camera * f.origin_m;
  out.frame_orientation = Eigen::Quaterniond(camera_rotation * f.rotation).normalized();
  out.path_valid = perception.valid && perception.frame_valid && n > 0;
  out.path_points = out.path_valid ? n : 0;
  const Eigen::Quaterniond scan_from_camera(f.rotation.transpose());
  for (int i = 0; i < out.path_points; ++i) {
    const auto& pose = perception.poses[static_cast<std::size_t>(i)];
    out.path_position_m[static_cast<std::size_t>(i)] = f.toLocal(pose.position_m);
    out.path_orientation[static_cast<std::size_t>(i)] = (scan_from_camera * pose.orientation).normalized();
  }
  const int hands = static_cast<int>(perception.hands_m.size());
  out.hands = std::min(hands, TrajectoryUpdate::kMaxHands);
  out.hands_truncated = hands > TrajectoryUpdate::kMaxHands;
  for (int i = 0; i < out.hands; ++i)
    out.hands_m[static_cast<std::size_t>(i)] =
        base_from_camera * perception.hands_m[static_cast<std::size_t>(i)];
}

}  // namespace sonopath::navigation
