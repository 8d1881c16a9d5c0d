#include "sonopath/control/robot_config.hpp"

namespace sonopath::control {

namespace {

using C = RobotConfig;
using R = core::ConfigRange;

const core::ConfigSection<C>& section() {
  static const auto s =
      core::ConfigSection<C>()
          .heading("robot", "The arm and its tool (data/robots/README.md).")
          .text("robot.urdf", &C::urdf, "relative to the data directory unless absolute")
          .text("robot.base_link", &C::base_link, "")
          .text("robot.flange_link", &C::flange_link, "")
          .heading("robot.tool", "the probe and its holder, flange frame")
          .number(
              "robot.tool.mass_kg", [](C& c) -> double& { return c.tool.mass_kg; }, R::nonNegative(), "")
          .vector3(
              "robot.tool.com_m", [](C& c) -> Eigen::Vector3d& { return c.tool.com_m; }, R::any(), "")
          .vector3(
              "robot.tool.inertia_kgm2", [](C& c) -> Eigen::Vector3d& { return c.tool.inertia_kgm2; },
              R::nonNegative(), "principal, about the CoM: a 0.15 m × 0.04 m cylinder")
          .vector3(
              "robot.tool.tcp_m", [](C& c) -> Eigen::Vector3d& { return c.tool.tcp_m; }, R::any(),
              "the probe tip: x of the controller");
  return s;
}

}  // namespace

core::ConfigSchema RobotConfig::configSchema() {
  return section().schema();
}

RobotConfig RobotConfig::fromConfig(const core::ConfigTree& t) {
  const RobotConfig c = section().read(t);
  const Eigen::Vector3d& i = c.tool.inertia_kgm2;
  if (i.x() + i.y() < i.z() || i.y() + i.z() < i.x() || i.z() + i.x() < i.y())
    throw ConfigError(t.sourceOf("robot.tool.inertia_kgm2") +
                      ": robot.tool.inertia_kgm2 must be principal moments obeying the triangle inequality");
  return c;
}

}  // namespace sonopath::control
