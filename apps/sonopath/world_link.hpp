#pragma once
// The simulator across the link (`control --backend sim` + `perceive --source sim`): the control node
// publishes the world's snapshots (the arm's q, the people's pose, the robot's clock) on a sim-only topic,
// and the camera node renders its own copy of the world from the newest one it received — what one process
// does through sim::SimRobotBackend's snapshot buffer.

#include <atomic>
#include <memory>

#include "sonopath/control/latest_value_buffer.hpp"
#include "sonopath/dds/domain.hpp"
#include "sonopath/sim/sim_robot_backend.hpp"

namespace sonopath::apps {

class WorldPublisher {
 public:
  // Publishes the newest of `snapshots` (its one consumer) 100 times a second on its own thread.
  WorldPublisher(const dds::Domain& domain, control::LatestValueBuffer<sim::WorldSnapshot>& snapshots);
  ~WorldPublisher();  // stops the thread

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

class WorldSubscriber {
 public:
  // Fills `snapshots` (its one producer) from what arrives.
  WorldSubscriber(const dds::Domain& domain, control::LatestValueBuffer<sim::WorldSnapshot>& snapshots);
  ~WorldSubscriber();
  long received() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sonopath::apps
