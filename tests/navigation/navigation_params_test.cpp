#include "sonopath/navigation/navigation_params.hpp"

#include <gtest/gtest.h>

#include "config_rejection.hpp"
#include "test_paths.hpp"

using namespace sonopath;

TEST(NavigationParams, DefaultConfigHoldsThePapersTable) {
  const auto tree =
      core::ConfigTree::fromFile(std::string(sonopath::test::kDataDir) + "/config/default.yaml");
  const auto p = navigation::NavigationParams::fromConfig(tree);
  EXPECT_DOUBLE_EQ(p.weights.r_h_m, 0.2);  // table task2_params
  EXPECT_DOUBLE_EQ(p.weights.r_p_m, 0.15);
  EXPECT_DOUBLE_EQ(p.weights.x_top_m, 0.1);
  EXPECT_DOUBLE_EQ(p.weights.x_bottom_m, -0.02);
  EXPECT_DOUBLE_EQ(p.weights.f0_N, 12.5);
  EXPECT_DOUBLE_EQ(p.epsilon_m, 0.05);
  EXPECT_DOUBLE_EQ(p.task_duration_s, 30.0);
  EXPECT_DOUBLE_EQ(p.recovery_duration_s, 8.0);
  EXPECT_DOUBLE_EQ(p.a_ht, 0.8);
  EXPECT_DOUBLE_EQ(p.a_ft, 0.5);
  EXPECT_DOUBLE_EQ(p.a_pt, 0.9);
  EXPECT_EQ(p.recovery_qdn_period_cycles, 100);
  EXPECT_GT(p.frame.stale_after_s, p.frame.horizon_s);
  // The jitter filters the closed loop needs (docs/navigation.md), from the config as in the code.
  EXPECT_DOUBLE_EQ(p.force_filter_s, navigation::NavigationParams{}.force_filter_s);
  EXPECT_DOUBLE_EQ(p.path_smoothing_s, navigation::NavigationParams{}.path_smoothing_s);
  EXPECT_DOUBLE_EQ(p.frame.velocity_time_constant_s,
                   navigation::NavigationParams{}.frame.velocity_time_constant_s);
  EXPECT_DOUBLE_EQ(p.update_blend_s, navigation::NavigationParams{}.update_blend_s);
  EXPECT_EQ(p.trajectory_source, navigation::TrajectorySource::kPerFrame);
  auto prescan = tree;
  prescan.applyOverride("navigation.trajectory_source=prescan");
  EXPECT_EQ(navigation::NavigationParams::fromConfig(prescan).trajectory_source,
            navigation::TrajectorySource::kPrescan);
}

TEST(NavigationParams, BadValuesNameTheKey) {
  testsupport::expectEachOverrideRejectedNamingItsKey(
      [](const core::ConfigTree& t) { navigation::NavigationParams::fromConfig(t); },
      {"task.a_ht=1.5", "task.T_rec_s=0", "navigation.stale_after_s=-1",
       "navigation.recovery_qdn_period_cycles=0", "task.x_bottom_m=0.2", "navigation.switch_debounce_s=-0.1",
       "navigation.force_filter_s=-1", "navigation.path_smoothing_s=-1",
       "navigation.blend.max_speed_m_per_s=0", "navigation.blend.max_turn_rate_rad_per_s=-1",
       "navigation.trajectory_source=once"});
}
