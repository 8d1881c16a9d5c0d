#pragma once

#include <Eigen/Core>
#include <algorithm>

namespace sonopath::perception {

// A volume of the scene known not to be the patient without looking — the robot's probe, from its joints:
// the points within radius_m of the segment a–b (a ball when a = b).
struct ExclusionCapsule {
  Eigen::Vector3d a_m = Eigen::Vector3d::Zero(), b_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;

  bool contains(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d ab = b_m - a_m;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a_m).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return (a_m + s * ab - p).squaredNorm() < radius_m * radius_m;
  }
};

}  // namespace sonopath::perception
