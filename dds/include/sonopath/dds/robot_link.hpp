#pragma once
// The robot PC's end of the link (`sonopath control`): trajectories taken on Cyclone's listener thread,
// checked, mapped onto the controller's clock and written into the cycle's wait-free buffer — never from the
// 1 kHz thread; joint states (100 Hz) and the status (10 Hz) published from a thread of their own.
//
// Clocks: a stamp is CLOCK_REALTIME on the camera PC. With the two clocks synchronised (chrony or PTP,
// docs/deployment.md) and `clock_offset_s` = camera clock − robot PC clock as measured, a capture's age is
// (now − stamp) − offset; the capture on the robot's clock is its time now minus that age, and on this host's
// CLOCK_MONOTONIC the same. Navigation's staleness test then works on the robot's clock as in one process.

#include <functional>
#include <memory>

#include "sonopath/dds/domain.hpp"
#include "sonopath/dds/link_counters.hpp"
#include "sonopath/dds/link_names.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "sonopath/system/state_publisher.hpp"

namespace sonopath::dds {

struct RobotLinkOptions {
  double clock_offset_s = 0.0;       // camera PC's CLOCK_REALTIME minus this PC's
  double future_tolerance_s = 0.05;  // a stamp later than now by more than this is dropped
  double joint_state_rate_hz = 100.0;
  double status_rate_hz = 10.0;
};

class RobotLink : public system::StatePublisher {
 public:
  // `robot_time_s`: the backend's clock, any thread. Throws std::runtime_error when DDS cannot start.
  RobotLink(const Domain& domain, LinkNames names, system::TrajectoryBuffer& buffer,
            std::function<double()> robot_time_s, const RobotLinkOptions& options = {});
  ~RobotLink() override;
  RobotLink(const RobotLink&) = delete;
  RobotLink& operator=(const RobotLink&) = delete;

  void run(control::LatestValueBuffer<control::RobotState>& states,
           control::LatestValueBuffer<system::ControlStatus>& status, const std::atomic<bool>& stop) override;
  const LinkCounters& counters() const noexcept;  // received/accepted/dropped/lost: trajectories
  std::uint32_t matchedCameras() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::dds
