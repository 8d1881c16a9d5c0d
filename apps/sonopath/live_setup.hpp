#pragma once
// What `live`, `perceive` and `control` build alike: the interrupt handling of a wall-clock run, the fault
// options, the stand-in arm's start, a recording's camera placement, the recording source, the sim camera's
// options.

#include <signal.h>

#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/joint_vector.hpp"
#include "sonopath/live/fault_schedule.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::apps {

// Counts SIGINT/SIGTERM while an InterruptHandler lives: the first winds the run down (the arm to rest, the
// summary written), the second exits at once with 130.
const std::atomic<int>& interrupts();

class InterruptHandler {
 public:
  InterruptHandler();
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};  // restored on exit
};

// "S:D[,S:D…]" for one fault option; throws UsageError naming `option`.
void addFaults(const std::string& text, const std::string& option, live::FaultKind kind,
               live::FaultSchedule& out);

// The Panda's ready pose: the stand-in arm starts there when replaying a recording.
core::JointVector readyPose();

// A recording named by --source (with --bodies for an MKV); throws InputError when there is none.
std::unique_ptr<perception::Recording> openSourceRecording(const std::string& source,
                                                           const std::string& bodies);

// Where the simulator's camera stands relative to the arm: the camera of a recording without extrinsics.
Eigen::Isometry3d simulatorCameraPlacement(const control::RobotModel& model,
                                           const perception::Recording& recording, std::uint64_t seed);

}  // namespace sonopath::apps
