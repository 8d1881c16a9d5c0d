#pragma once
// Angles between directions: one formula for each, atan2 of sine and cosine terms, which is exact near 0
// and π (acos of a dot product loses half the digits there) and needs no normalised inputs.

#include <Eigen/Core>
#include <cmath>

namespace sonopath::core {

// The unsigned angle between a and b, in [0, π].
inline double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}
inline double angleBetweenDeg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) noexcept {
  return angleBetween(a, b) * (180.0 / M_PI);
}

// The angle that turns a onto b about the unit `axis` (right-handed), in (−π, π]: a and b as seen along the
// axis, i.e. their components normal to it.
inline double signedAngleAbout(const Eigen::Vector3d& axis, const Eigen::Vector3d& a,
                               const Eigen::Vector3d& b) noexcept {
  return std::atan2(a.cross(b).dot(axis), a.dot(b));
}

}  // namespace sonopath::core
