#pragma once
// The probe's pose on the skin. Probe frame convention (docs/conventions.md): z along the inward skin normal
// (the beam direction), x along the neck (the artery's direction), y = z × x along the transducer array, so
// the ultrasound image plane (y–z) is a cross-section of the artery.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sonopath/core/pose.hpp"

namespace sonopath::core {

// The probe-tip pose `depth_m` under `skin_m` along the unit inward normal, with x along `neck_axis` made
// orthogonal to the normal. neck_axis must not be parallel to the normal.
inline Pose probePoseAt(const Eigen::Vector3d& skin_m, const Eigen::Vector3d& inward_normal,
                        const Eigen::Vector3d& neck_axis, double depth_m) {
  const Eigen::Vector3d z = inward_normal.normalized();
  const Eigen::Vector3d x = (neck_axis - neck_axis.dot(z) * z).normalized();
  Eigen::Matrix3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return {skin_m + depth_m * z, Eigen::Quaterniond(r).normalized()};
}

}  // namespace sonopath::core
