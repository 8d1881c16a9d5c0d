// The 1 kHz cycle's budget: the Panda's FCI needs the whole callback well under 1 ms. Stages timed separately
// so that a regression shows where it is.
#include <benchmark/benchmark.h>

#include <memory>

#include "sonopath/control/control_cycle.hpp"

using namespace sonopath;

namespace {

const control::RobotModel& model() {
  static const auto m = control::RobotModel::fromUrdf(SONOPATH_ROBOT_URDF, {});
  return m;
}

core::JointVector home() {
  return (core::JointVector() << 0.1, -0.2, 0.1, -1.9, 0.05, 1.7, 0.6).finished();
}

void BM_RobotModelCompute(benchmark::State& state) {
  control::RobotModelData data(model());
  control::RobotTerms terms;
  core::JointVector dq = core::JointVector::Constant(0.1);
  for (auto _ : state) {
    data.compute(home(), dq, terms);
    benchmark::DoNotOptimize(terms);
  }
}
BENCHMARK(BM_RobotModelCompute);

// Buffer read, model, navigation (scanning a 100-point trajectory), controller: one full cycle.
// The counter `scanning` = 1 confirms the timed cycles were scanning ones.
void BM_ControlCycle(benchmark::State& state) {
  auto buffer = std::make_unique<control::TrajectoryBuffer>();
  auto cycle = std::make_unique<control::ControlCycle>(model(), control::ControllerParams{},
                                                       navigation::NavigationParams{}, *buffer);
  const Eigen::Isometry3d tcp = model().tcpPose(home());
  auto u = std::make_unique<navigation::TrajectoryUpdate>();
  u->frame_valid = u->path_valid = true;
  u->frame_origin_m = tcp.translation();
  u->frame_orientation = Eigen::Quaterniond(tcp.linear());
  u->path_points = 100;
  // 1 cm long, starting 4 cm from the (motionless) probe: within ε all along, so the cycle stays in scanning.
  for (int i = 0; i < 100; ++i) u->path_position_m[i] = Eigen::Vector3d(0.04, 0.0001 * i, 0.0);
  control::RobotState s;
  s.q = home();
  long k = 0;
  for (auto _ : state) {
    s.time_s = 1e-3 * static_cast<double>(++k);
    if (k % 33 == 1) {  // the camera: a fresh message every 33 cycles, as at 30 Hz
      u->capture_time_s = s.time_s;
      buffer->writeSlot() = *u;
      buffer->publish();
    }
    benchmark::DoNotOptimize(cycle->step(s));
  }
  state.counters["scanning"] = cycle->output().navigation.mode == navigation::Mode::Scanning;
}
BENCHMARK(BM_ControlCycle);

}  // namespace

BENCHMARK_MAIN();
