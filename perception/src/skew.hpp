#pragma once
// The cross-product matrix: skew(v)·u = v × u. Shared by the head tracker's linearisation and the face
// filter's bias Jacobian.

#include <Eigen/Core>

namespace sonopath::perception::detail {

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

}  // namespace sonopath::perception::detail
