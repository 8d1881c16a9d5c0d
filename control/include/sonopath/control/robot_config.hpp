#pragma once
// Which arm and tool the system runs: section robot of the system config (data/robots/README.md).

#include <string>

#include "sonopath/control/robot_description.hpp"
#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"

namespace sonopath::control {

struct RobotConfig {
  std::string urdf = "robots/panda.urdf";  // relative to the data directory unless absolute
  std::string base_link = "panda_link0";
  std::string flange_link = "panda_link8";
  ToolParams tool;

  static RobotConfig fromConfig(const core::ConfigTree& tree);  // throws ConfigError
  static core::ConfigSchema configSchema();
};

}  // namespace sonopath::control
