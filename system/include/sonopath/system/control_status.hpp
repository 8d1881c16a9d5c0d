#pragma once
// The control cycle's state as a robot PC reports it (the status topic, a UI): written by the 1 kHz callback
// into a latest-value buffer each cycle, read by whoever publishes it.

#include "sonopath/control/control_output.hpp"
#include "sonopath/navigation/mode.hpp"

namespace sonopath::system {

struct ControlStatus {
  double time_s = 0.0;  // the robot's clock
  navigation::Mode mode = navigation::Mode::kWaiting;
  double a_h = 0.0, a_p = 0.0, a_f = 0.0;
  double progress_s = 0.0;
  bool progress_complete = false;
  bool trajectory_available = false;
  bool stopped = false;
  control::StopReason stop_reason = control::StopReason::kNone;
};

}  // namespace sonopath::system
