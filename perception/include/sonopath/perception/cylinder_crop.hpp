#pragma once
// Cylindrical neck segmentation fixed to the skeleton: a cylinder about the scan frame's x-axis (NECK→HEAD).
// From a depth image the cylinder's bounding box is projected first, and only the pixels inside it are
// unprojected.

#include <opencv2/core/types.hpp>
#include <vector>

#include "sonopath/core/scan_frame.hpp"
#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

struct CylinderCrop {
  core::ScanFrame frame;
  double radius_m = 0.1;
  double x_min_m = -0.03;
  double x_max_m = 0.12;
  // Points within exclusion_radius_m of these (other people's hands) are dropped.
  std::vector<Eigen::Vector3d> exclusions_m;
  double exclusion_radius_m = 0.0;
  std::vector<ExclusionCapsule> robot;  // and points inside these (the probe)

  bool contains(const Eigen::Vector3d& p) const;
  // Pixel rectangle that holds the cylinder's image, clipped to the image; empty if it is out of view.
  cv::Rect imageBounds(const CameraIntrinsics& intrinsics) const;

  Cloud::Ptr apply(const cv::Mat& depth_mm, const RayTable& rays, const CameraIntrinsics& intrinsics) const;
  // The same into `out` (cleared first), reusing its storage: no allocation once it holds a crop's points.
  void apply(const cv::Mat& depth_mm, const RayTable& rays, const CameraIntrinsics& intrinsics,
             Cloud& out) const;
  Cloud::Ptr apply(const Cloud& cloud) const;
  void apply(const Cloud& cloud, Cloud& out) const;
};

}  // namespace sonopath::perception
