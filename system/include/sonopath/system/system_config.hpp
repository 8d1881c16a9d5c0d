#pragma once
// The whole system's config: the schema of every section, the config a command runs on, and every section
// read from it. Set-up code only.

#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/control/robot_config.hpp"
#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"
#include "sonopath/navigation/navigation_params.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "sonopath/system/link_params.hpp"
#include "sonopath/system/simulation_params.hpp"

namespace sonopath::system {

// Every key there is, in default.yaml's order: task, navigation, robot, control, perception, simulation.
const core::ConfigSchema& systemConfigSchema();

// data/config/default.yaml as the schema writes it (tests/system/system_config_test.cpp keeps the two equal).
std::string defaultConfigYaml();

// Every key of `tree` is one the schema has, or ConfigError naming the key, where it came from and the
// nearest known key.
void checkSystemConfigKeys(const core::ConfigTree& tree);

// `config_file` (default: data_dir/config/default.yaml), then each "key=value" override; its keys checked.
core::ConfigTree loadSystemConfig(const std::string& data_dir, const std::optional<std::string>& config_file,
                                  const std::vector<std::string>& overrides);

// Every section, read as the commands read it: each value's type and range, the checks across keys.
struct SystemConfig {
  navigation::NavigationParams navigation;  // sections task and navigation
  control::RobotConfig robot;
  control::ControllerParams control;
  perception::PerceptionConfig perception;
  SimulationParams simulation;
  LinkParams link;
  bool perception_method_given = false;  // perception.method was set: camera-rate runs keep it

  static SystemConfig fromConfig(const core::ConfigTree& tree);  // throws ConfigError for the first fault
};

}  // namespace sonopath::system
