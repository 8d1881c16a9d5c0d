#include "sonopath/sim/camera_placement.hpp"

#include <cmath>

#include "sonopath/sim/virtual_kinect.hpp"

namespace sonopath::sim {

Eigen::Isometry3d CameraPlacement::worldFromCamera(const Eigen::Vector3d& rest_neck_m,
                                                   perception::ArterySide side) const {
  // The patient's right is −y.
  const double az = side == perception::ArterySide::kRight ? -azimuth_rad : azimuth_rad;
  const Eigen::Vector3d eye =
      rest_neck_m + Eigen::Vector3d(distance_m * std::cos(az), distance_m * std::sin(az), height_m);
  return VirtualKinect::lookAt(eye, rest_neck_m + Eigen::Vector3d(0, 0, aim_above_neck_m));
}

}  // namespace sonopath::sim
