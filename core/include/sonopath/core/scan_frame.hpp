#pragma once
// The scan reference frame (paper, section "3D Vision"): origin at the NECK joint, x toward HEAD (the
// cervical spine), y toward the carotid artery, z = x × y. Expressed in the frame it was measured in (depth
// camera).

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sonopath::core {

struct ScanFrame {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // columns are the x, y, z axes
  double head_angle_rad = 0.0;                             // α_head: head yaw relative to the torso

  Eigen::Isometry3d pose() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = rotation;
    t.translation() = origin_m;
    return t;
  }
  Eigen::Vector3d toLocal(const Eigen::Vector3d& p) const { return rotation.transpose() * (p - origin_m); }
  Eigen::Vector3d toParent(const Eigen::Vector3d& local) const { return origin_m + rotation * local; }
};

}  // namespace sonopath::core
