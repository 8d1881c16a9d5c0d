#include "sonopath/system/system_config.hpp"

namespace sonopath::system {

const core::ConfigSchema& systemConfigSchema() {
  static const core::ConfigSchema schema = [] {
    core::ConfigSchema s = navigation::NavigationParams::configSchema();
    s += control::RobotConfig::configSchema();
    s += control::ControllerParams::configSchema();
    s += perception::PerceptionConfig::configSchema();
    s += SimulationParams::configSchema();
    s += LinkParams::configSchema();
    return s;
  }();
  return schema;
}

std::string defaultConfigYaml() {
  return systemConfigSchema().yaml(
      "# sonopath: one configuration for the whole system, SI units. Written from the config schema: each\n"
      "# key at its default, its description and (range) beside it; `sonopath config --schema` lists them.\n"
      "# A --config file needs only the keys it changes; override one from the command line with\n"
      "#   sonopath process REC --out DIR --set perception.mls.search_radius_m=0.015\n");
}

void checkSystemConfigKeys(const core::ConfigTree& tree) {
  static const core::ConfigTree known =
      core::ConfigTree::fromString(defaultConfigYaml(), "the config schema");
  tree.checkKeysAgainst(known);
}

core::ConfigTree loadSystemConfig(const std::string& data_dir, const std::optional<std::string>& config_file,
                                  const std::vector<std::string>& overrides) {
  auto tree = core::ConfigTree::fromFile(config_file.value_or(data_dir + "/config/default.yaml"));
  for (const auto& assignment : overrides) tree.applyOverride(assignment);
  checkSystemConfigKeys(tree);
  return tree;
}

SystemConfig SystemConfig::fromConfig(const core::ConfigTree& tree) {
  return {navigation::NavigationParams::fromConfig(tree),
          control::RobotConfig::fromConfig(tree),
          control::ControllerParams::fromConfig(tree),
          perception::PerceptionConfig::fromConfig(tree),
          SimulationParams::fromConfig(tree),
          LinkParams::fromConfig(tree),
          tree.has("perception.method")};
}

}  // namespace sonopath::system
