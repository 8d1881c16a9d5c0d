// sonopath-bench: the timing commands, an executable of its own because it interposes malloc to count the
// heap allocations of the 1 kHz cycle (instrumentation/); `sonopath bench …` runs it.
//   sonopath bench controller [--steps N] [--json FILE] [--config FILE] [--set key=value]...

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cli.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"
#include "sonopath/instrumentation/scanning_cycle.hpp"
#include "sonopath/navigation/navigation_params.hpp"

namespace sonopath::apps {

namespace {

constexpr const char* kUsage =
    "usage: sonopath bench controller [--steps N] [--json FILE] [--config FILE] [--set key=value]...\n";

int benchCommand(int argc, char** argv) {
  const Args args(argc, argv, 1, {"steps", "json", "config", "set"});
  if (args.positional.size() != 1 || args.positional[0] != "controller")
    throw UsageError("bench takes one subject: controller");
  const long steps = args.has("steps") ? toInteger(args.need("steps"), "--steps") : 200000;
  if (steps < 1000) throw UsageError("--steps must be at least 1000");
  const auto tree = loadConfig(args);
  const auto model = control::RobotModel::fromConfig(tree, dataDir());
  instrumentation::ScanningCycle cycle(model, control::ControllerParams::fromConfig(tree),
                                       navigation::NavigationParams::fromConfig(tree));

  // Warm up (caches, the approach into scanning), then time every step on its own.
  for (int k = 0; k < 2000; ++k) cycle.step();
  std::vector<double> us(static_cast<std::size_t>(steps));
  long scanning = 0, stopped = 0;
  std::int64_t allocations = 0;
  {
    instrumentation::CountAllocations count;
    for (auto& t : us) {
      const auto start = std::chrono::steady_clock::now();
      const auto& out = cycle.step();
      const auto end = std::chrono::steady_clock::now();
      t = std::chrono::duration<double, std::micro>(end - start).count();
      scanning += cycle.scanning();
      stopped += out.control.stopped;
    }
    allocations = count.count();
  }
  std::sort(us.begin(), us.end());
  const auto at = [&](double f) {
    return us[std::min(us.size() - 1, static_cast<std::size_t>(f * us.size()))];
  };
  const nlohmann::json j = {
      {"controller_step_us",
       {{"median", at(0.5)}, {"p99", at(0.99)}, {"p999", at(0.999)}, {"max", us.back()}}},
      {"allocations_per_step", static_cast<double>(allocations) / static_cast<double>(steps)},
      {"steps", steps},
      {"scanning_fraction", static_cast<double>(scanning) / static_cast<double>(steps)},
      {"stopped_steps", stopped}};
  std::cout << std::fixed << std::setprecision(2) << "controller step over " << steps
            << " cycles (buffer read, model, navigation, controller): median " << at(0.5) << " µs, p99 "
            << at(0.99) << " µs, p99.9 " << at(0.999) << " µs, max " << us.back() << " µs; " << allocations
            << " heap allocations; " << 100.0 * j["scanning_fraction"].get<double>()
            << " % of cycles scanning\n";
  if (auto file = args.get("json")) writeText(*file, j.dump(2));
  return stopped == 0 ? 0 : 1;
}

}  // namespace

}  // namespace sonopath::apps

int main(int argc, char** argv) {
  using namespace sonopath::apps;
  return guarded([&] { return benchCommand(argc, argv); }, [](std::ostream& out) { out << kUsage; });
}
