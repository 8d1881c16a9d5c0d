#pragma once
// A LiveController on a ControlCycle over the Panda, with instrumentation's steady-scan message for the test
// to publish as perception would, and the robot at rest at a fixed pose.

#include <atomic>
#include <memory>

#include "sonopath/control/spsc_ring.hpp"
#include "sonopath/live/live_controller.hpp"
#include "sonopath/system/control_cycle.hpp"

namespace sonopath::test {

struct LiveCycleFixture {
  explicit LiveCycleFixture(double duration_s, std::size_t ring_capacity = 1 << 14);

  // Publishes the path as captured at time_s (capture_monotonic_ns = capture_ns).
  void publish(double time_s, std::int64_t capture_ns);
  // One callback at time_s, the arm at rest.
  control::TorqueCommand step(double time_s);

  control::RobotModel model;
  std::unique_ptr<system::TrajectoryBuffer> buffer;
  std::unique_ptr<system::ControlCycle> cycle;
  control::SpscRing<live::LiveCycleRecord> ring;
  std::atomic<int> interrupts{0};
  std::atomic<bool> abort{false};
  std::unique_ptr<live::LiveController> controller;
  std::unique_ptr<navigation::TrajectoryUpdate> update;
  control::RobotState state;
};

}  // namespace sonopath::test
