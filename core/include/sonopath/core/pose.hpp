#pragma once
// A rigid pose: a position and a unit quaternion. Named after its frames (docs/conventions.md): a Pose
// `base_from_tcp` is the TCP frame's pose in the base frame, p_base = position_m + orientation · p_tcp.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sonopath::core {

struct Pose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();

  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
    t.linear() = orientation.toRotationMatrix();
    t.translation() = position_m;
    return t;
  }
};

}  // namespace sonopath::core
