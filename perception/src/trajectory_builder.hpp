#pragma once
// From the slice polylines to the probe trajectory: keep the +y branch (toward the artery), resample it at N
// evenly spaced x in [x_start, x_end] of the scan frame, take inward unit normals from the MLS normals around
// each skin point, and place the desired probe poses depth_under_skin below the skin.

#include <limits>
#include <vector>

#include "mls_smoother.hpp"
#include "sonopath/core/invalid_reason.hpp"
#include "sonopath/core/probe_pose.hpp"
#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/perception_config.hpp"
#include "surface_slicer.hpp"

namespace sonopath::perception {

struct BuiltTrajectory {
  bool valid = false;
  core::InvalidReason reason = core::InvalidReason::kNone;  // set when invalid
  core::ReasonDetail detail;
  std::vector<Eigen::Vector3d> skin_points_m;
  std::vector<Eigen::Vector3d> normals;
  std::vector<core::Pose> poses;
  // The skin at every abscissa, NaN where it was not measured — also when the trajectory as a whole is
  // invalid (then skin_points_m, normals and poses are empty): the frame anchor's input
  // (scan_frame_anchor.hpp). Empty when nothing was measured.
  std::vector<Eigen::Vector3d> measured_skin_m;

  // Empty again, keeping the vectors' storage (the fast path refills one each frame without allocating).
  void clear() {
    valid = false;
    reason = core::InvalidReason::kNone;
    detail = {};
    skin_points_m.clear();
    normals.clear();
    poses.clear();
    measured_skin_m.clear();
  }
  // Invalid as a whole, before any abscissa was tried.
  void fail(core::InvalidReason why, const core::ReasonDetail& d = {}) {
    clear();
    reason = why;
    detail = d;
  }
  // One trajectory point: the skin, its inward unit normal and the probe pose depth_m under it.
  void add(const Eigen::Vector3d& skin_m, const Eigen::Vector3d& inward_normal,
           const Eigen::Vector3d& neck_axis, double depth_m) {
    measured_skin_m.push_back(skin_m);
    skin_points_m.push_back(skin_m);
    normals.push_back(inward_normal);
    poses.push_back(core::probePoseAt(skin_m, inward_normal, neck_axis, depth_m));
  }
  // An abscissa that could not be measured; the first one missed gives the reason.
  void miss(core::InvalidReason why, const core::ReasonDetail& d) {
    if (reason == core::InvalidReason::kNone) reason = why, detail = d;
    measured_skin_m.push_back(Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN()));
  }
  // After the last abscissa: valid when none was missed, and only then with poses.
  void finish() {
    valid = reason == core::InvalidReason::kNone;
    if (valid) return;
    skin_points_m.clear();
    normals.clear();
    poses.clear();
  }
};

BuiltTrajectory buildTrajectory(const SurfaceSlice& slice, const NormalCloud& smoothed,
                                const core::ScanFrame& frame, const PerceptionConfig& config);

}  // namespace sonopath::perception
