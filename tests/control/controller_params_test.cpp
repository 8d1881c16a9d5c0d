#include "sonopath/control/controller_params.hpp"

#include <gtest/gtest.h>

#include "config_rejection.hpp"
#include "sonopath/control/robot_config.hpp"
#include "sonopath/control/robot_model.hpp"
#include "test_paths.hpp"

using namespace sonopath;

TEST(ControllerParams, DefaultConfigIsTheDocumentedOne) {
  const auto tree =
      core::ConfigTree::fromFile(std::string(sonopath::test::kDataDir) + "/config/default.yaml");
  const auto p = control::ControllerParams::fromConfig(tree);
  const control::ControllerParams built_in;
  EXPECT_EQ(p.desired_inertia, built_in.desired_inertia);
  EXPECT_EQ(p.max_stiffness, built_in.max_stiffness);
  EXPECT_EQ(p.damping_floor, built_in.damping_floor);
  EXPECT_DOUBLE_EQ(p.max_stiffness[0], 630.0);
  EXPECT_DOUBLE_EQ(p.max_stiffness[3], 30.0);
  EXPECT_DOUBLE_EQ(p.safety.max_force_N, 30.0);
  EXPECT_DOUBLE_EQ(p.safety.max_torque_rate_Nm_per_s, 1000.0);
  EXPECT_EQ(p.safety.wrench_hold_cycles, 3);
  EXPECT_DOUBLE_EQ(p.safety.wrench_spike_step_N, built_in.safety.wrench_spike_step_N);
  EXPECT_DOUBLE_EQ(p.safety.wrench_spike_step_Nm, built_in.safety.wrench_spike_step_Nm);
  EXPECT_EQ(p.energy_tank.enabled, built_in.energy_tank.enabled);
  EXPECT_DOUBLE_EQ(p.energy_tank.initial_J, built_in.energy_tank.initial_J);
  EXPECT_DOUBLE_EQ(p.energy_tank.max_J, built_in.energy_tank.max_J);
  EXPECT_DOUBLE_EQ(p.energy_tank.min_J, built_in.energy_tank.min_J);
  const auto robot = control::RobotConfig::fromConfig(tree);
  EXPECT_DOUBLE_EQ(robot.tool.mass_kg, control::ToolParams{}.mass_kg);
  EXPECT_EQ(robot.tool.tcp_m, control::ToolParams{}.tcp_m);
  EXPECT_EQ(robot.urdf, "robots/panda.urdf");
  const auto model = control::RobotModel::fromConfig(tree, sonopath::test::kDataDir);
  EXPECT_NEAR(model.movingMass(), 16.062132 + 0.3, 1e-9);
}

TEST(ControllerParams, BadValuesNameTheKey) {
  testsupport::expectEachOverrideRejectedNamingItsKey(
      [](const core::ConfigTree& t) { control::ControllerParams::fromConfig(t); },
      {"control.max_stiffness=[600]", "control.desired_inertia=[3, -1]", "control.safety.max_force_N=0",
       "control.safety.joint_velocity_fraction=1.5", "control.safety.wrench_hold_cycles=-1",
       "control.safety.wrench_hold_cycles=1000", "control.safety.wrench_spike_step_N=0",
       "control.safety.wrench_spike_step_Nm=-1", "control.energy_tank.enabled=maybe",
       "control.energy_tank.min_J=0", "control.energy_tank.initial_J=3", "control.energy_tank.min_J=1.5",
       "control.hard_joint_limits=sometimes", "control.joint_limit_guard_rad=0.01",
       "control.safety.joint_position_margin_rad=0.06", "control.joint_limit_braking_rad_per_s2=0",
       "control.joint_speed_fraction=0", "control.joint_speed_fraction=0.95",
       "control.safety.joint_velocity_fraction=0.7"});
  testsupport::expectEachOverrideRejectedNamingItsKey(
      [](const core::ConfigTree& t) { (void)control::RobotConfig::fromConfig(t); },
      {"robot.tool.inertia_kgm2=[1, 0.1, 0.1]", "robot.tool.mass_kg=-1", "robot.tool.tcp_m=[0, 0.15]"});
}
