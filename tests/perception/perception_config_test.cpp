#include "sonopath/perception/perception_config.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"

using namespace sonopath;

TEST(PerceptionConfig, ShippedDefaultsMatchTheBuiltInOnesAndThePaper) {
  const auto tree = core::ConfigTree::fromFile(std::string(test::kDataDir) + "/config/default.yaml");
  const auto c = perception::PerceptionConfig::fromConfig(tree);
  const perception::PerceptionConfig builtin;
  EXPECT_DOUBLE_EQ(c.artery_angle_rad, M_PI / 3);  // α_artery
  EXPECT_EQ(c.traj_points, 100);                   // the table task2_params' N
  EXPECT_DOUBLE_EQ(c.depth_under_skin_m, 0.03);    // x_d 3 cm under the skin
  // The trajectory lies inside the a_p > a_pt band (docs/sources.md), inside [x_bottom, x_top].
  EXPECT_GE(c.traj_x_start_m, tree.getDouble("task.x_bottom_m", 1));
  EXPECT_LE(c.traj_x_end_m, tree.getDouble("task.x_top_m", -1));
  EXPECT_DOUBLE_EQ(c.traj_x_start_m, 0.01);
  EXPECT_DOUBLE_EQ(c.traj_x_end_m, 0.07);
  EXPECT_DOUBLE_EQ(c.mls_radius_m, builtin.mls_radius_m);
  EXPECT_DOUBLE_EQ(c.joint_noise_m, builtin.joint_noise_m);
  EXPECT_DOUBLE_EQ(c.origin_accel_m_per_s2, builtin.origin_accel_m_per_s2);
  EXPECT_DOUBLE_EQ(c.origin_axial_accel_m_per_s2, builtin.origin_axial_accel_m_per_s2);
  EXPECT_DOUBLE_EQ(c.axis_accel_rad_per_s2, builtin.axis_accel_rad_per_s2);
  EXPECT_DOUBLE_EQ(c.face_accel_rad_per_s2, builtin.face_accel_rad_per_s2);
  EXPECT_DOUBLE_EQ(c.max_origin_sigma_m, builtin.max_origin_sigma_m);
  EXPECT_DOUBLE_EQ(c.max_azimuth_sigma_rad, builtin.max_azimuth_sigma_rad);
  EXPECT_DOUBLE_EQ(c.cylinder_x_max_m, builtin.cylinder_x_max_m);
  EXPECT_DOUBLE_EQ(c.cylinder_point_floor_m, builtin.cylinder_point_floor_m);
  EXPECT_DOUBLE_EQ(c.cylinder_axis_floor_rad, builtin.cylinder_axis_floor_rad);
  EXPECT_DOUBLE_EQ(c.cylinder_depth_offset_sigma_m, builtin.cylinder_depth_offset_sigma_m);
  EXPECT_DOUBLE_EQ(c.cylinder_depth_offset_walk_m_per_sqrt_s,
                   builtin.cylinder_depth_offset_walk_m_per_sqrt_s);
  EXPECT_DOUBLE_EQ(c.cylinder_depth_floor_m, builtin.cylinder_depth_floor_m);
  EXPECT_EQ(c.cylinder_min_points, builtin.cylinder_min_points);
  EXPECT_EQ(c.method, perception::PerceptionMethod::kReference);  // `process` runs the paper's pipeline
  EXPECT_DOUBLE_EQ(c.fast_window_s_m, builtin.fast_window_s_m);
  EXPECT_DOUBLE_EQ(c.fast_max_gap_m, builtin.fast_max_gap_m);
  EXPECT_DOUBLE_EQ(c.anchor_time_constant_s, builtin.anchor_time_constant_s);
  EXPECT_DOUBLE_EQ(c.segment_shape_time_constant_s, builtin.segment_shape_time_constant_s);
  EXPECT_DOUBLE_EQ(c.torso_rotation_time_constant_s, builtin.torso_rotation_time_constant_s);
}

TEST(PerceptionConfig, RejectsInconsistentSettings) {
  auto t = core::ConfigTree::fromString("perception:\n  trajectory:\n    x_start_m: 0.09\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  mls:\n    search_radius_m: 0\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  trajectory:\n    x_end_m: 0.5\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);  // beyond the crop
  t = core::ConfigTree::fromString("perception:\n  scan_region_m: [1, 2]\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  cylinder:\n    radius_min_m: 0.2\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  scan_frame:\n    max_origin_sigma_m: 0\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  fast:\n    min_points: 5\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  frame_anchor:\n    time_constant_s: -1\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  frame_anchor:\n    time_constant_s: 0\n", "ok.yaml");
  EXPECT_EQ(perception::PerceptionConfig::fromConfig(t).anchor_time_constant_s, 0.0);  // the skeleton's frame
  t = core::ConfigTree::fromString("perception:\n  rigid_segments:\n    shape_time_constant_s: -1\n",
                                   "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString(
      "perception:\n  rigid_segments:\n    torso_rotation_time_constant_s: -0.5\n", "bad.yaml");
  EXPECT_THROW(perception::PerceptionConfig::fromConfig(t), ConfigError);
  t = core::ConfigTree::fromString("perception:\n  rigid_segments:\n    shape_time_constant_s: 0\n",
                                   "ok.yaml");
  EXPECT_EQ(perception::PerceptionConfig::fromConfig(t).segment_shape_time_constant_s, 0.0);  // no fit
  t = core::ConfigTree::fromString("perception:\n  method: quick\n", "bad.yaml");
  try {
    perception::PerceptionConfig::fromConfig(t);
    ADD_FAILURE() << "an unknown method must be refused";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("perception.method is 'quick'"), std::string::npos) << e.what();
  }
  t = core::ConfigTree::fromString("perception:\n  method: fast\n", "ok.yaml");
  EXPECT_EQ(perception::PerceptionConfig::fromConfig(t).method, perception::PerceptionMethod::kFast);
}
