#pragma once
// Rotation vectors (axis · angle) and unit quaternions: the log and exp maps of SO(3). The one definition of
// orientation error in the project: navigation's blending and the controller's x̃ both use it.
// noexcept and allocation-free.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace sonopath::core {

// log: the rotation vector of q, angle in [0, π] (the shorter way round).
inline Eigen::Vector3d rotationVector(const Eigen::Quaterniond& q) noexcept {
  const Eigen::Quaterniond u = q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
  const double s = u.vec().norm();
  if (s < 1e-12) return 2.0 * u.vec();  // first order: exact to 1e-24 rad
  return (2.0 * std::atan2(s, u.w()) / s) * u.vec();
}

// exp: the unit quaternion rotating by |v| about v.
inline Eigen::Quaterniond quaternionFromRotationVector(const Eigen::Vector3d& v) noexcept {
  const double angle = v.norm();
  if (angle < 1e-12) return Eigen::Quaterniond(1.0, 0.5 * v.x(), 0.5 * v.y(), 0.5 * v.z()).normalized();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle));
}

// The cross-product matrix: skew(v)·u = v × u (the tangent of exp at the identity).
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) noexcept {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

// The rotation vector e with a = exp(e)·b: the orientation error of a relative to b, in the parent frame.
inline Eigen::Vector3d orientationError(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) noexcept {
  return rotationVector(a * b.conjugate());
}

}  // namespace sonopath::core
