#pragma once
// The camera PC's end of the link (`sonopath perceive`): each frame's trajectory published on the trajectory
// topic (reliable, as ROS 2's default QoS), with rviz2's views of it — tf base → scan frame and base →
// camera, the probe poses as a PoseArray in the base frame — and the arm's joint states received for the
// probe's self-filter.

#include <Eigen/Geometry>
#include <memory>

#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/dds/domain.hpp"
#include "sonopath/dds/link_counters.hpp"
#include "sonopath/dds/link_names.hpp"
#include "sonopath/system/trajectory_sink.hpp"

namespace sonopath::dds {

class CameraLink : public system::TrajectorySink {
 public:
  // Throws std::runtime_error when DDS cannot start (no network interface, a bad domain). A
  // `publish_delay_s` > 0 holds every trajectory that long before it is written (a test's injected delay:
  // this kernel has no netem).
  CameraLink(const Domain& domain, LinkNames names, double publish_delay_s = 0.0);
  ~CameraLink() override;
  CameraLink(const CameraLink&) = delete;
  CameraLink& operator=(const CameraLink&) = delete;

  // Perception thread: stamped with the frame's CLOCK_REALTIME capture.
  void publish(const core::ScanTrajectory& trajectory, const system::CapturedFrame& frame,
               const Eigen::Isometry3d& base_from_camera) override;
  // The arm's newest joint state (q in names.joints' order; its one consumer is the perception thread).
  control::LatestValueBuffer<control::RobotState>& robotStates() noexcept;
  const LinkCounters& counters() const noexcept;  // the trajectories published
  long jointStatesReceived() const noexcept;
  std::uint32_t matchedControllers() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::dds
