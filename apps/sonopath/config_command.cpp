#include "config_command.hpp"

#include <algorithm>
#include <iostream>

#include "cli.hpp"
#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/sim/scan_world.hpp"

namespace sonopath::apps {

int configCommand(int argc, char** argv) {
  const Args args(argc, argv, 2, {"config", "set"}, {"dump"});
  if (!args.has("dump") || !args.positional.empty()) throw UsageError("config takes --dump");
  const auto tree = loadConfig(args);  // every key known to default.yaml
  // Every section's reader checks its values' types and ranges, as the commands that use them would.
  perception::PerceptionConfig::fromConfig(tree);
  navigation::NavigationParams::fromConfig(tree);
  control::ControllerParams::fromConfig(tree);
  control::RobotModel::fromConfig(tree, dataDir());
  sim::ScanWorldParams::fromConfig(tree);

  const auto leaves = tree.leaves();
  std::size_t width = 0;
  for (const auto& [key, value] : leaves) width = std::max(width, key.size() + value.size() + 2);
  for (const auto& [key, value] : leaves) {
    const std::string line = key + ": " + value;
    std::cout << line << std::string(width - line.size() + 2, ' ') << "# " << tree.sourceOf(key) << '\n';
  }
  return 0;
}

}  // namespace sonopath::apps
