#include "sonopath/perception/perception_config.hpp"

#include <cmath>

namespace sonopath::perception {

PerceptionConfig PerceptionConfig::fromConfig(const core::ConfigTree& t) {
  PerceptionConfig c;
  const std::string p = "perception.";
  if (const auto region = t.getDoubles(p + "scan_region_m")) {
    if (region->size() != 3)
      throw ConfigError(t.sourceOf("perception.scan_region_m") +
                        ": perception.scan_region_m must hold 3 numbers");
    c.scan_region_m = Eigen::Vector3d((*region)[0], (*region)[1], (*region)[2]);
  }
  const std::string method = t.getString(p + "method", "reference");
  if (method == "fast")
    c.method = PerceptionMethod::Fast;
  else if (method != "reference")
    throw ConfigError(t.sourceOf("perception.method") + ": perception.method is '" + method +
                      "'; it must be 'reference' or 'fast'");
  c.artery_angle_rad = t.getDouble(p + "artery_angle_rad", c.artery_angle_rad);
  const std::string f = p + "scan_frame.";
  c.joint_noise_m = t.getPositive(f + "joint_noise_m", c.joint_noise_m);
  c.origin_accel_mps2 = t.getPositive(f + "origin_accel_mps2", c.origin_accel_mps2);
  c.origin_axial_accel_mps2 = t.getPositive(f + "origin_axial_accel_mps2", c.origin_axial_accel_mps2);
  c.axis_accel_radps2 = t.getPositive(f + "axis_accel_radps2", c.axis_accel_radps2);
  c.face_accel_radps2 = t.getPositive(f + "face_accel_radps2", c.face_accel_radps2);
  c.filter_reset_s = t.getPositive(f + "reset_s", c.filter_reset_s);
  c.max_origin_sigma_m = t.getPositive(f + "max_origin_sigma_m", c.max_origin_sigma_m);
  c.max_azimuth_sigma_rad = t.getPositive(f + "max_azimuth_sigma_rad", c.max_azimuth_sigma_rad);
  const std::string cyl = p + "cylinder.";
  c.cylinder_x_min_m = t.getDouble(cyl + "x_min_m", c.cylinder_x_min_m);
  c.cylinder_x_max_m = t.getDouble(cyl + "x_max_m", c.cylinder_x_max_m);
  c.cylinder_min_points = t.getInt(cyl + "min_points", c.cylinder_min_points);
  c.cylinder_radius_min_m = t.getPositive(cyl + "radius_min_m", c.cylinder_radius_min_m);
  c.cylinder_radius_max_m = t.getPositive(cyl + "radius_max_m", c.cylinder_radius_max_m);
  c.cylinder_max_tilt_rad = t.getPositive(cyl + "max_tilt_rad", c.cylinder_max_tilt_rad);
  c.cylinder_max_rms_m = t.getPositive(cyl + "max_rms_m", c.cylinder_max_rms_m);
  c.cylinder_ellipticity_sigma = t.getPositive(cyl + "ellipticity_sigma", c.cylinder_ellipticity_sigma);
  c.cylinder_point_floor_m = t.getPositive(cyl + "point_floor_m", c.cylinder_point_floor_m);
  c.cylinder_axis_floor_rad = t.getPositive(cyl + "axis_floor_rad", c.cylinder_axis_floor_rad);
  c.cylinder_depth_offset_sigma_m =
      t.getPositive(cyl + "depth_offset_sigma_m", c.cylinder_depth_offset_sigma_m);
  c.cylinder_depth_offset_walk_m_per_sqrt_s =
      t.getPositive(cyl + "depth_offset_walk_m_per_sqrt_s", c.cylinder_depth_offset_walk_m_per_sqrt_s);
  c.cylinder_depth_floor_m = t.getPositive(cyl + "depth_floor_m", c.cylinder_depth_floor_m);
  c.segment_shape_time_constant_s =
      t.getNonNegative(p + "rigid_segments.shape_time_constant_s", c.segment_shape_time_constant_s);
  c.torso_rotation_time_constant_s =
      t.getNonNegative(p + "rigid_segments.torso_rotation_time_constant_s", c.torso_rotation_time_constant_s);
  c.anchor_time_constant_s = t.getNonNegative(p + "frame_anchor.time_constant_s", c.anchor_time_constant_s);
  c.crop_radius_m = t.getPositive(p + "crop.radius_m", c.crop_radius_m);
  c.crop_x_min_m = t.getDouble(p + "crop.x_min_m", c.crop_x_min_m);
  c.crop_x_max_m = t.getDouble(p + "crop.x_max_m", c.crop_x_max_m);
  c.hand_exclusion_m = t.getDouble(p + "crop.hand_exclusion_m", c.hand_exclusion_m);
  c.mls_radius_m = t.getPositive(p + "mls.search_radius_m", c.mls_radius_m);
  c.mls_order = t.getInt(p + "mls.polynomial_order", c.mls_order);
  c.traj_x_start_m = t.getDouble(p + "trajectory.x_start_m", c.traj_x_start_m);
  c.traj_x_end_m = t.getDouble(p + "trajectory.x_end_m", c.traj_x_end_m);
  c.traj_points = t.getInt(p + "trajectory.points", c.traj_points);
  c.depth_under_skin_m = t.getDouble(p + "trajectory.depth_under_skin_m", c.depth_under_skin_m);
  c.normal_neighbours = t.getInt(p + "trajectory.normal_neighbours", c.normal_neighbours);
  c.fast_window_x_m = t.getPositive(p + "fast.window_x_m", c.fast_window_x_m);
  c.fast_window_s_m = t.getPositive(p + "fast.window_s_m", c.fast_window_s_m);
  c.fast_max_gap_m = t.getPositive(p + "fast.max_gap_m", c.fast_max_gap_m);
  c.fast_min_points = t.getInt(p + "fast.min_points", c.fast_min_points);
  c.min_neck_points = t.getInt(p + "validity.min_neck_points", c.min_neck_points);
  c.max_surface_gap_m = t.getPositive(p + "validity.max_surface_gap_m", c.max_surface_gap_m);
  c.max_fit_rms_m = t.getPositive(p + "validity.max_fit_rms_m", c.max_fit_rms_m);

  // A check on these keys (relative to "perception."): the error names the override that set one, else the
  // file.
  const auto bad = [&](std::vector<std::string> keys, const std::string& what) {
    for (auto& k : keys) k = p + k;
    throw ConfigError(t.sourceOfAny(keys) + ": perception: " + what);
  };
  if (!(c.crop_x_min_m < c.crop_x_max_m))
    bad({"crop.x_min_m", "crop.x_max_m"}, "crop.x_min_m must be below crop.x_max_m");
  if (!(c.traj_x_start_m < c.traj_x_end_m))
    bad({"trajectory.x_start_m", "trajectory.x_end_m"},
        "trajectory.x_start_m must be below trajectory.x_end_m");
  if (c.traj_x_start_m < c.crop_x_min_m || c.traj_x_end_m > c.crop_x_max_m)
    bad({"trajectory.x_start_m", "trajectory.x_end_m", "crop.x_min_m", "crop.x_max_m"},
        "the trajectory extent must lie inside the crop cylinder's extent");
  if (!(c.cylinder_x_min_m < c.cylinder_x_max_m))
    bad({"cylinder.x_min_m", "cylinder.x_max_m"}, "cylinder.x_min_m must be below cylinder.x_max_m");
  if (!(c.cylinder_radius_min_m < c.cylinder_radius_max_m))
    bad({"cylinder.radius_min_m", "cylinder.radius_max_m"},
        "cylinder.radius_min_m must be below cylinder.radius_max_m");
  if (c.cylinder_min_points < 10) bad({"cylinder.min_points"}, "cylinder.min_points must be at least 10");
  // Beyond 10 000 a path's points are closer than the depth pixels that measure them (0.06 m / 10⁴ = 6 µm).
  if (c.traj_points < 2 || c.traj_points > 10000)
    bad({"trajectory.points"},
        "trajectory.points is " + std::to_string(c.traj_points) + "; it must be in [2, 10000]");
  if (c.mls_order < 0 || c.mls_order > 4) bad({"mls.polynomial_order"}, "mls.polynomial_order must be 0..4");
  if (c.normal_neighbours < 3)
    bad({"trajectory.normal_neighbours"}, "trajectory.normal_neighbours must be at least 3");
  if (c.fast_min_points < 6)
    bad({"fast.min_points"}, "fast.min_points must be at least 6 (a quadratic has six terms)");
  if (c.min_neck_points < 10)
    bad({"validity.min_neck_points"}, "validity.min_neck_points must be at least 10");
  if (!(std::abs(c.artery_angle_rad) < M_PI))
    bad({"artery_angle_rad"}, "artery_angle_rad must be within (-pi, pi)");
  return c;
}

}  // namespace sonopath::perception
