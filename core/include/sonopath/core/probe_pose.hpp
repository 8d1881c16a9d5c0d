#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace sonopath::core {

// A desired probe-tip pose. Probe frame convention (docs/conventions.md): z along the inward skin normal (the
// beam direction), x along the neck (the artery's direction), y = z × x along the transducer array, so the
// ultrasound image plane (y–z) is a cross-section of the artery.
struct ProbePose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
};

// The pose `depth_m` under `skin_m` along the unit inward normal, with x along `neck_axis` made orthogonal
// to the normal. neck_axis must not be parallel to the normal.
inline ProbePose probePoseAt(const Eigen::Vector3d& skin_m, const Eigen::Vector3d& inward_normal,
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
