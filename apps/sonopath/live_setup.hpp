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

#include "cli.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/joint_vector.hpp"
#include "sonopath/live/live_runner.hpp"
#include "sonopath/perception/recording.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/live_world.hpp"
#include "sonopath/system/kinematic_backend.hpp"
#include "sonopath/system/sensor_faults.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::apps {

// Counts SIGINT/SIGTERM while an InterruptHandler lives: the first winds the run down (the arm to rest, the
// summary written), the second exits at once with 130.
const std::atomic<int>& interrupts();

class InterruptHandler {
 public:
  // Installs the handler, then says so on stderr ("sonopath <command>: running; …"): a signal sent after that
  // line is counted, one sent before it takes the default action.
  explicit InterruptHandler(const std::string& command);
  ~InterruptHandler();
  InterruptHandler(const InterruptHandler&) = delete;
  InterruptHandler& operator=(const InterruptHandler&) = delete;

 private:
  struct sigaction old_int_ = {}, old_term_ = {};  // restored on exit
};

// The fault windows of a wall-clock run, "S:D[,S:D…]" each.
struct FaultOptions {
  std::string camera_blackout, perception_stall, skeleton_loss;
  void addTo(CLI::App& app);
  system::SensorFaults faults() const;  // throws UsageError naming the option
};

// The robot's half of a run, owned by its command: the cycle between perception's buffer and the arm, and the
// arm — the MuJoCo Panda with `scenario`'s people (its world also renders frames), or the stand-in.
struct RobotHalf {
  std::unique_ptr<system::TrajectoryBuffer> buffer;
  std::unique_ptr<system::ControlCycle> cycle;
  std::unique_ptr<sim::LiveWorld> world;          // with a scenario
  std::unique_ptr<system::KinematicBackend> arm;  // without
};
// Builds it and fills `parts`' robot side, and with a scenario `o`'s scenario name; the run's length is the
// command's to choose.
RobotHalf buildRobotHalf(const system::SystemConfig& config, const control::RobotModel& model,
                         const std::optional<sim::ClosedLoopScenario>& scenario,
                         const std::string& calibration, live::LiveOptions& o, live::LiveParts& parts);

// The Panda's ready pose: the stand-in arm starts there when replaying a recording.
core::JointVector readyPose();

// A recording named by --source (with --bodies for an MKV); throws InputError when there is none.
std::unique_ptr<perception::Recording> openSourceRecording(const std::string& source,
                                                           const std::string& bodies);

// Where the simulator's camera stands relative to the arm: the camera of a recording without extrinsics.
Eigen::Isometry3d simulatorCameraPlacement(const control::RobotModel& model,
                                           const perception::Recording& recording, std::uint64_t seed);

}  // namespace sonopath::apps
