#pragma once
// Where the virtual Kinect stands in the clinic: in front of the seated patient, turned toward the scanned
// side of the neck and a little above it, looking at the neck. Synthetic recordings and the closed loop put
// it in the same place.

#include <Eigen/Geometry>

#include "sonopath/perception/recording_config.hpp"

namespace sonopath::sim {

struct CameraPlacement {
  double distance_m = 0.85;   // from the neck
  double azimuth_rad = 0.61;  // toward the scanned side, from straight ahead
  double height_m = 0.12;     // above the neck
  double aim_above_neck_m = 0.04;

  // The camera's pose in the world for a patient whose neck rests at `rest_neck_m` (world, the patient
  // facing +x with their left at +y).
  Eigen::Isometry3d worldFromCamera(const Eigen::Vector3d& rest_neck_m, perception::ArterySide side) const;
};

}  // namespace sonopath::sim
