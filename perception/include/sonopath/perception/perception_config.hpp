#pragma once
// Perception settings: section "perception" of data/config/default.yaml (its comments say what each does).

#include <Eigen/Core>
#include <optional>

#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"

namespace sonopath::perception {

// Reference: the paper's pipeline, PCL MLS over the whole neck, CGAL reconstruction and slicing (offline,
// ≈ 0.6 s a frame NFOV unbinned on a 2-core machine). Fast: the scan line fitted directly
// (scan_line_fit.hpp), ≈ 1 ms a frame, and it bridges the strip the probe hides; what the live loop and the
// simulator run.
enum class PerceptionMethod { kReference, kFast };

struct PerceptionConfig {
  PerceptionMethod method = PerceptionMethod::kReference;

  // Patient choice when recording.yaml names none: the body whose NECK is nearest scan_region_m (camera
  // frame), or, without one, nearest the optical axis.
  std::optional<Eigen::Vector3d> scan_region_m;

  // Scan frame: y points at alpha_artery from the facing direction (paper: π/3).
  double artery_angle_rad = 1.0471975511965976;
  // Scan-frame estimate (scan_frame_estimator.hpp): the skeleton's joints' noise per axis (1σ), what each
  // skeleton measurement's standard deviation is made of; the RMS accelerations the filters allow (the
  // origin across the neck's axis and along it, the axis's and the torso's turn, the face's turn: a head
  // turns fast); a gap this long restarts the estimate. A frame is trusted once the standard deviations of
  // its origin and of the trajectory's azimuth are within the limits.
  double joint_noise_m = 0.010;
  double origin_accel_m_per_s2 = 0.03;
  double origin_axial_accel_m_per_s2 = 0.02;
  double axis_accel_rad_per_s2 = 1.0;
  double face_accel_rad_per_s2 = 1.5;
  double filter_reset_s = 0.5;
  double max_origin_sigma_m = 0.005;
  double max_azimuth_sigma_rad = 0.05235987755982988;  // 3°
  // Rigid segments (rigid_segment.hpp), fitted before the joint filter: their shapes are learned over this
  // time (0 turns the fit off), and the upper torso's rotation is smoothed over the second.
  double segment_shape_time_constant_s = 5.0;
  double torso_rotation_time_constant_s = 0.5;
  // Frame anchor (scan_frame_anchor.hpp): over this time the skeleton places the origin along y, faster the
  // skin measured on the scan line; 0 keeps the skeleton's origin.
  double anchor_time_constant_s = 2.0;

  // Neck cylinder (neck_cylinder.hpp), fitted to the crop's points with scan-frame x in [x_min, x_max] (the
  // neck between the shoulders and the jaw). A fit with fewer points, a radius outside the limits, an axis
  // tilted further from the skeleton's or a larger residual is no measurement. The ellipse's eccentricity
  // terms have a prior of this σ; the floors are added to the fit's
  // own covariance for the neck's departure from a cylinder, which the residuals do not show as noise.
  double cylinder_x_min_m = 0.0;
  double cylinder_x_max_m = 0.08;
  int cylinder_min_points = 300;
  double cylinder_radius_min_m = 0.03;
  double cylinder_radius_max_m = 0.10;
  double cylinder_max_tilt_rad = 0.35;
  double cylinder_max_rms_m = 0.004;
  double cylinder_ellipticity_sigma = 0.08;
  double cylinder_point_floor_m = 0.001;
  double cylinder_axis_floor_rad = 0.01;
  // The fitted axis's depth is offset from the true one by the short-arc bias (neck_cylinder.hpp), learned
  // against the skeleton as a random walk: its σ before any measurement, its walk (m/√s), and the scatter of
  // one frame's depth about it beyond the fit's own covariance.
  double cylinder_depth_offset_sigma_m = 0.02;
  double cylinder_depth_offset_walk_m_per_sqrt_s = 0.005;
  double cylinder_depth_floor_m = 0.002;

  // Head rotation (head_tracker.hpp): the head's points, a cylinder of this radius about NECK→HEAD from
  // below_m under HEAD to above_m over it, thinned to so many points (the reference to more), registered
  // (correspondences within correspondence_m, Cauchy weights of width residual_scale_m, so many Gauss–Newton
  // steps). A registration with fewer points, fewer of them matched or a larger residual is no measurement;
  // after max_misses of those in a row the head is lost. Turned renew_rad from its reference, the head
  // becomes the next. The floor is added to the rotation's σ for what the fit's statistics leave out (a head
  // that is not quite rigid, the crop's edge moving with the joints): with it the σ covers the error
  // measured against the truth (docs/conventions.md). The estimate's reference facing walks at bias_walk
  // (rad/√s). Off: the face from the skeleton alone.
  bool head_tracking = true;
  double head_radius_m = 0.12;
  double head_below_m = 0.05;
  double head_above_m = 0.15;
  int head_moving_points = 800;
  int head_reference_points = 2000;
  int head_min_points = 300;
  double head_min_matched_fraction = 0.6;
  double head_correspondence_m = 0.01;
  double head_residual_scale_m = 0.002;
  int head_iterations = 10;
  double head_max_rms_m = 0.004;
  int head_max_misses = 5;
  double head_renew_rad = 0.26;
  double head_rotation_floor_rad = 0.01;
  double head_bias_walk_rad_per_sqrt_s = 0.005;

  // Cylinder fixed to the skeleton, in scan-frame coordinates (x along NECK→HEAD).
  double crop_radius_m = 0.10;
  double crop_x_min_m = -0.03;
  double crop_x_max_m = 0.12;
  double hand_exclusion_m = 0.07;  // points this close to a hand joint are not neck

  // PCL MovingLeastSquares.
  double mls_radius_m = 0.02;
  int mls_order = 2;

  // Trajectory (docs/sources.md: its own extent, inside the a_p > a_pt band).
  double traj_x_start_m = 0.01;  // a_p ≥ 0.985 along the whole trajectory (docs/conventions.md)
  double traj_x_end_m = 0.07;
  int traj_points = 100;
  double depth_under_skin_m = 0.03;
  int normal_neighbours = 30;

  // Fast path (scan_line_fit.hpp): half-sizes of the fit window along the neck and around it (arc length),
  // how far the nearest measured point may lie from a trajectory point, and the fewest points a fit takes.
  double fast_window_x_m = 0.02;
  double fast_window_s_m = 0.06;
  double fast_max_gap_m = 0.025;
  int fast_min_points = 30;

  // Validity.
  int min_neck_points = 400;
  double max_surface_gap_m = 0.006;  // skin point farther than this from any measured point → occluded
  double max_fit_rms_m = 0.004;      // MLS projection residual (fast path: the fit's weighted RMS)

  // Scan-frame abscissa of trajectory point i: traj_points evenly spaced over [traj_x_start, traj_x_end].
  double trajectoryX(int i) const {
    return traj_x_start_m + (traj_x_end_m - traj_x_start_m) * i / (traj_points - 1);
  }

  static PerceptionConfig fromConfig(const core::ConfigTree& tree);  // throws ConfigError
  static core::ConfigSchema configSchema();                          // section perception
};

}  // namespace sonopath::perception
