#include "sonopath/navigation/navigation_params.hpp"

#include <gtest/gtest.h>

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
}

TEST(NavigationParams, BadValuesNameTheKey) {
  for (const char* bad : {"task.a_ht=1.5", "task.T_rec_s=0", "navigation.stale_after_s=-1",
                          "navigation.recovery_qdn_period_cycles=0", "task.x_bottom_m=0.2"}) {
    auto tree = core::ConfigTree::fromString("task: {}\n", "test.yaml");
    tree.applyOverride(bad);
    try {
      navigation::NavigationParams::fromConfig(tree);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const core::ConfigError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}
