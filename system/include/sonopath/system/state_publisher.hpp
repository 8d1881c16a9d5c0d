#pragma once
// Who tells the world what the arm does: on a robot PC alone, the link that publishes joint states (the
// camera PC's self-filter reads them) and the cycle's status. Run on a thread of its own beside the 1 kHz
// one, reading the newest of each from the callback's latest-value buffers (it is their one consumer).

#include <atomic>

#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/system/control_status.hpp"

namespace sonopath::system {

class StatePublisher {
 public:
  virtual ~StatePublisher() = default;
  // Until `stop` turns true.
  virtual void run(control::LatestValueBuffer<control::RobotState>& states,
                   control::LatestValueBuffer<ControlStatus>& status, const std::atomic<bool>& stop) = 0;
};

}  // namespace sonopath::system
