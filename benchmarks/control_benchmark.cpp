// The 1 kHz cycle's budget: the Panda's FCI needs the whole callback well under 1 ms. Stages timed separately
// so that a regression shows where it is.
#include <benchmark/benchmark.h>

#include "sonopath/instrumentation/scanning_cycle.hpp"
#include "sonopath/system/control_cycle.hpp"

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
    const bool ok = data.compute(home(), dq, terms);
    benchmark::DoNotOptimize(ok);
    benchmark::DoNotOptimize(terms);
  }
}
BENCHMARK(BM_RobotModelCompute);

// Buffer read, model, navigation (scanning a 100-point trajectory), controller: one full cycle. The counter
// `scanning` = 1 confirms the timed cycles were scanning ones.
void BM_ControlCycle(benchmark::State& state) {
  instrumentation::ScanningCycle cycle(model(), control::ControllerParams{}, navigation::NavigationParams{});
  for (auto _ : state) benchmark::DoNotOptimize(cycle.step());
  state.counters["scanning"] = cycle.scanning();
}
BENCHMARK(BM_ControlCycle);

}  // namespace

BENCHMARK_MAIN();
