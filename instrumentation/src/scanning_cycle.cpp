#include "sonopath/instrumentation/scanning_cycle.hpp"

#include <cmath>

namespace sonopath::instrumentation {

navigation::TrajectoryUpdate scanningUpdate(const control::RobotModel& model, const core::JointVector& q) {
  const Eigen::Isometry3d tcp = model.tcpPose(q);
  navigation::TrajectoryUpdate u;
  u.frame_valid = u.path_valid = true;
  u.frame_origin_m = tcp.translation();
  u.frame_orientation = Eigen::Quaterniond(tcp.linear());
  u.path_points = 100;
  for (int i = 0; i < u.path_points; ++i)
    u.path_position_m[static_cast<std::size_t>(i)] = Eigen::Vector3d(0.04, 0.0001 * i, 0.0);
  return u;
}

ScanningCycle::ScanningCycle(const control::RobotModel& model, const control::ControllerParams& control,
                             const navigation::NavigationParams& navigation)
    : buffer_(std::make_unique<system::TrajectoryBuffer>()),
      cycle_(std::make_unique<system::ControlCycle>(model, control, navigation, *buffer_)),
      update_(std::make_unique<navigation::TrajectoryUpdate>()),
      home_((core::JointVector() << 0.1, -0.2, 0.1, -1.9, 0.05, 1.7, 0.6).finished()) {
  *update_ = scanningUpdate(model, home_);
  state_.q = home_;
}

control::StopReason ScanningCycle::step() noexcept {
  ++cycles_;
  const double t = 1e-3 * static_cast<double>(cycles_);
  state_.time_s = t;
  const double sway = 0.003 * std::sin(2.0 * M_PI * t);  // rad, 1 Hz
  state_.q = home_.array() + sway;
  state_.dq.setConstant(0.003 * 2.0 * M_PI * std::cos(2.0 * M_PI * t));
  if (cycles_ % 33 == 1) {
    update_->capture_time_s = t;
    buffer_->writeSlot() = *update_;
    buffer_->publish();
  }
  return cycle_->step(state_);
}

}  // namespace sonopath::instrumentation
