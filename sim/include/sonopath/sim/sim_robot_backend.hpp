#pragma once
// The MuJoCo Panda as a robot backend (control/robot_backend.hpp) for live mode: one 1 ms physics step per
// cycle on absolute wall-clock deadlines. Each cycle the scenario poses the people, the callback gets the
// robot's state (q, q̇, the wrist sensor's f_e), its torques get the model's g(q) added as the Panda adds its
// own, and MuJoCo steps. After the step the backend publishes what the camera needs to render that instant
// (WorldSnapshot) through a wait-free buffer: the camera thread renders its own copy of the world and shares
// nothing else with this one.

#include <atomic>

#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/control/robot_backend.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "sonopath/sim/world_truth.hpp"
#include "sonopath/system/truth_annotator.hpp"

namespace sonopath::sim {

struct WorldSnapshot {
  double time_s = 0.0;           // the robot's clock
  std::int64_t realtime_ns = 0;  // CLOCK_REALTIME at the step: the capture stamp of a frame rendered from it
  core::JointVector q = core::JointVector::Zero();
  PeoplePose people;
};

class SimRobotBackend : public control::RobotBackend, public system::TruthAnnotator {
 public:
  // `world` is reset at q0 with the scenario's people at t = 0.
  SimRobotBackend(ScanWorld& world, ClosedLoopScenario scenario, const control::RobotModel& model,
                  const core::JointVector& q0);

  [[nodiscard]] control::BackendResult control(control::TorqueCallback& callback) override;
  double timeS() const noexcept override { return time_s_.load(std::memory_order_relaxed); }

  // Consumer: the camera thread.
  control::LatestValueBuffer<WorldSnapshot>& snapshots() noexcept { return snapshots_; }
  // The truth of the world as the callback sees it (the last step's): for the log, on the control thread.
  void annotate(system::CycleLog& log) const noexcept override { addTruth(log, world_, disturbance_); }

 private:
  ScanWorld& world_;
  ClosedLoopScript script_;
  control::RobotModelData model_data_;
  control::RobotTerms terms_;
  PeoplePose people_;
  ProbeDisturbance disturbance_;
  control::LatestValueBuffer<WorldSnapshot> snapshots_;
  std::atomic<double> time_s_{0.0};
};

}  // namespace sonopath::sim
