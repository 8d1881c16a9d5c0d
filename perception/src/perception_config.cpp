#include "sonopath/perception/perception_config.hpp"

#include <cmath>

#include "sonopath/core/config_schema.hpp"

namespace sonopath::perception {

namespace {

using C = PerceptionConfig;
using R = core::ConfigRange;

const core::ConfigSection<C>& section() {
  static const auto s =
      core::ConfigSection<C>()
          .heading("perception",
                   "Neck, scan frame and trajectory from skeleton and depth (docs/conventions.md).")
          .choice<PerceptionMethod>(
              "perception.method", &C::method,
              {{"reference", PerceptionMethod::kReference}, {"fast", PerceptionMethod::kFast}},
              "reference: PCL MLS + CGAL slice; fast: scan_line_fit; ~: process reference, "
              "simulate fast",
              true)
          .optionalVector3("perception.scan_region_m", &C::scan_region_m,
                           "camera frame: the patient is the body whose NECK is nearest; ~: the optical axis")
          .number("perception.artery_angle_rad", &C::artery_angle_rad, R::open(-M_PI, M_PI), "α_artery = π/3")
          .heading("perception.scan_frame", "the frame from skeleton and neck cylinder, with its uncertainty")
          .number("perception.scan_frame.joint_noise_m", &C::joint_noise_m, R::positive(),
                  "skeleton joint noise per axis (1σ)")
          .number("perception.scan_frame.origin_accel_m_per_s2", &C::origin_accel_m_per_s2, R::positive(),
                  "RMS acceleration of the origin across the neck's axis")
          .number("perception.scan_frame.origin_axial_accel_m_per_s2", &C::origin_axial_accel_m_per_s2,
                  R::positive(), "… along it")
          .number("perception.scan_frame.axis_accel_rad_per_s2", &C::axis_accel_rad_per_s2, R::positive(),
                  "… of the axis's (and the torso's) turn")
          .number("perception.scan_frame.face_accel_rad_per_s2", &C::face_accel_rad_per_s2, R::positive(),
                  "… of the face's turn (a head turns fast)")
          .number("perception.scan_frame.reset_s", &C::filter_reset_s, R::positive(),
                  "a gap this long restarts the estimate")
          .number("perception.scan_frame.max_origin_sigma_m", &C::max_origin_sigma_m, R::positive(),
                  "a frame is valid once its origin's σ (√trace) is within this")
          .number("perception.scan_frame.max_azimuth_sigma_rad", &C::max_azimuth_sigma_rad, R::positive(),
                  "… and the trajectory's azimuth σ within this (3°)")
          .heading("perception.cylinder", "the neck segmented as a cylinder (docs/conventions.md)")
          .number("perception.cylinder.x_min_m", &C::cylinder_x_min_m, R::any(),
                  "fitted to the crop's points from this scan-frame x")
          .number("perception.cylinder.x_max_m", &C::cylinder_x_max_m, R::any(), "… to this one")
          .integer("perception.cylinder.min_points", &C::cylinder_min_points, R::atLeast(10),
                   "fewer: no cylinder this frame")
          .number("perception.cylinder.radius_min_m", &C::cylinder_radius_min_m, R::positive(),
                  "a neck's plausible radii")
          .number("perception.cylinder.radius_max_m", &C::cylinder_radius_max_m, R::positive(), "")
          .number("perception.cylinder.max_tilt_rad", &C::cylinder_max_tilt_rad, R::positive(),
                  "from the skeleton's axis")
          .number("perception.cylinder.max_rms_m", &C::cylinder_max_rms_m, R::positive(),
                  "a worse fit is not a neck")
          .number("perception.cylinder.ellipticity_sigma", &C::cylinder_ellipticity_sigma, R::positive(),
                  "prior σ of the cross-section's ellipticity")
          .number("perception.cylinder.point_floor_m", &C::cylinder_point_floor_m, R::positive(),
                  "added to the fit's σ: a neck is not exactly a cylinder")
          .number("perception.cylinder.axis_floor_rad", &C::cylinder_axis_floor_rad, R::positive(), "")
          .number("perception.cylinder.depth_offset_sigma_m", &C::cylinder_depth_offset_sigma_m,
                  R::positive(), "the axis's short-arc depth bias: its prior σ,")
          .number("perception.cylinder.depth_offset_walk_m_per_sqrt_s",
                  &C::cylinder_depth_offset_walk_m_per_sqrt_s, R::positive(), "its random walk,")
          .number("perception.cylinder.depth_floor_m", &C::cylinder_depth_floor_m, R::positive(),
                  "a frame's scatter about it beyond the fit's covariance")
          .heading("perception.head", "the head's rotation registered from its surface (docs/conventions.md)")
          .flag("perception.head.tracking", &C::head_tracking, "off: the face from the skeleton alone")
          .number("perception.head.radius_m", &C::head_radius_m, R::positive(),
                  "the head's points: this far from NECK→HEAD,")
          .number("perception.head.below_m", &C::head_below_m, R::nonNegative(), "from this far under HEAD")
          .number("perception.head.above_m", &C::head_above_m, R::positive(), "to this far over it")
          .integer("perception.head.moving_points", &C::head_moving_points, R::atLeast(10),
                   "a frame's points thinned to this many")
          .integer("perception.head.reference_points", &C::head_reference_points, R::atLeast(10),
                   "the reference's")
          .integer("perception.head.min_points", &C::head_min_points, R::atLeast(10),
                   "fewer matched: no measurement")
          .number("perception.head.min_matched_fraction", &C::head_min_matched_fraction, R::closed(0, 1),
                  "… nor with fewer of a frame's points matched")
          .number("perception.head.correspondence_m", &C::head_correspondence_m, R::positive(),
                  "a match is a reference point this close")
          .number("perception.head.residual_scale_m", &C::head_residual_scale_m, R::positive(),
                  "width of the Cauchy weights")
          .integer("perception.head.iterations", &C::head_iterations, R::closed(1, 100), "Gauss–Newton steps")
          .number("perception.head.max_rms_m", &C::head_max_rms_m, R::positive(),
                  "a worse fit: no measurement")
          .integer("perception.head.max_misses", &C::head_max_misses, R::nonNegative(),
                   "more in a row: the head is lost, the next seen a new reference")
          .number("perception.head.renew_rad", &C::head_renew_rad, R::positive(),
                  "turned this far from its reference, the head becomes the next")
          .number("perception.head.rotation_floor_rad", &C::head_rotation_floor_rad, R::positive(),
                  "added to the rotation's σ for what the fit's statistics leave out")
          .number("perception.head.bias_walk_rad_per_sqrt_s", &C::head_bias_walk_rad_per_sqrt_s,
                  R::nonNegative(), "random walk of the reference's facing")
          .heading("perception.rigid_segments",
                   "upper torso and head fitted as rigid bodies (docs/conventions.md)")
          .number("perception.rigid_segments.shape_time_constant_s", &C::segment_shape_time_constant_s,
                  R::nonNegative(), "their shapes are learned over this time; 0: no fit")
          .number("perception.rigid_segments.torso_rotation_time_constant_s",
                  &C::torso_rotation_time_constant_s, R::nonNegative(),
                  "the torso's fitted rotation smoothed")
          .heading("perception.frame_anchor", "the skin on the scan line holds the origin along y")
          .number("perception.frame_anchor.time_constant_s", &C::anchor_time_constant_s, R::nonNegative(),
                  "the skeleton places the origin over this time; 0: skeleton only")
          .heading("perception.crop", "cylinder about NECK→HEAD, scan-frame coordinates")
          .number("perception.crop.radius_m", &C::crop_radius_m, R::positive(), "")
          .number("perception.crop.x_min_m", &C::crop_x_min_m, R::any(), "")
          .number("perception.crop.x_max_m", &C::crop_x_max_m, R::any(), "")
          .number("perception.crop.hand_exclusion_m", &C::hand_exclusion_m, R::nonNegative(),
                  "points this close to a hand joint are not neck")
          .heading("perception.mls", "moving least squares (the reference path)")
          .number("perception.mls.search_radius_m", &C::mls_radius_m, R::positive(), "")
          .integer("perception.mls.polynomial_order", &C::mls_order, R::closed(0, 4), "")
          .heading("perception.trajectory", "extent inside the a_p > a_pt band (docs/conventions.md)")
          .number("perception.trajectory.x_start_m", &C::traj_x_start_m, R::any(), "")
          .number("perception.trajectory.x_end_m", &C::traj_x_end_m, R::any(), "")
          // Beyond 10 000, points are closer than the depth pixels that measure them (0.06 m / 10⁴ = 6 µm).
          .integer("perception.trajectory.points", &C::traj_points, R::closed(2, 10000),
                   "the paper's table task2_params, N")
          .number("perception.trajectory.depth_under_skin_m", &C::depth_under_skin_m, R::any(), "")
          .integer("perception.trajectory.normal_neighbours", &C::normal_neighbours, R::atLeast(3), "")
          .heading("perception.fast", "the fast path's fit window (half-sizes) and limits")
          .number("perception.fast.window_x_m", &C::fast_window_x_m, R::positive(), "along the neck")
          .number("perception.fast.window_s_m", &C::fast_window_s_m, R::positive(),
                  "around it (arc length): bridges the strip the probe hides")
          .number("perception.fast.max_gap_m", &C::fast_max_gap_m, R::positive(),
                  "nearest measured point to a trajectory point")
          .integer("perception.fast.min_points", &C::fast_min_points, R::atLeast(6),
                   "a quadratic has six terms")
          .integer("perception.validity.min_neck_points", &C::min_neck_points, R::atLeast(10), "")
          .number("perception.validity.max_surface_gap_m", &C::max_surface_gap_m, R::positive(),
                  "a skin point farther from any measured point is occluded")
          .number("perception.validity.max_fit_rms_m", &C::max_fit_rms_m, R::positive(),
                  "MLS residual (fast path: the fit's weighted RMS)");
  return s;
}

}  // namespace

core::ConfigSchema PerceptionConfig::configSchema() {
  return section().schema();
}

PerceptionConfig PerceptionConfig::fromConfig(const core::ConfigTree& t) {
  const PerceptionConfig c = section().read(t);
  const std::string p = "perception.";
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
  return c;
}

}  // namespace sonopath::perception
