#include "live_cycle_fixture.hpp"

#include "sonopath/instrumentation/scanning_cycle.hpp"
#include "test_paths.hpp"

namespace sonopath::test {

LiveCycleFixture::LiveCycleFixture(double duration_s, std::size_t ring_capacity)
    : model(control::RobotModel::fromUrdf(std::string(kDataDir) + "/robots/panda.urdf", {})),
      buffer(std::make_unique<system::TrajectoryBuffer>()),
      cycle(std::make_unique<system::ControlCycle>(model, control::ControllerParams{},
                                                   navigation::NavigationParams{}, *buffer)),
      ring(ring_capacity),
      controller(
          std::make_unique<live::LiveController>(*cycle, ring, duration_s, interrupts, abort, nullptr)),
      update(std::make_unique<navigation::TrajectoryUpdate>()) {
  state.q = (core::JointVector() << 0.1, -0.2, 0.1, -1.9, 0.05, 1.7, 0.6).finished();
  *update = instrumentation::scanningUpdate(model, state.q);
}

void LiveCycleFixture::publish(double time_s, std::int64_t capture_ns) {
  update->capture_time_s = time_s;
  update->capture_monotonic_ns = capture_ns;
  buffer->writeSlot() = *update;
  buffer->publish();
}

control::TorqueCommand LiveCycleFixture::step(double time_s) {
  state.time_s = time_s;
  control::CycleTiming timing;
  timing.period_s = 1e-3;
  return (*controller)(state, timing);
}

}  // namespace sonopath::test
