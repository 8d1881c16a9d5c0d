#pragma once
// A device's factory calibration: its cameras' intrinsics and extrinsics (read by perception_io's
// calibration_json.hpp).

#include <Eigen/Core>
#include <optional>
#include <string>

#include "sonopath/perception/camera_intrinsics.hpp"
#include "sonopath/perception/colour_mode.hpp"

namespace sonopath::perception {

struct CameraCalibration {
  RawBrownConrady intrinsics;
  int sensor_width = 0;
  int sensor_height = 0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // depth camera → this camera
  Eigen::Vector3d translation_m = Eigen::Vector3d::Zero();
};

struct DeviceCalibration {
  CameraCalibration depth;
  std::optional<CameraCalibration> colour;
  std::string serial;

  CameraIntrinsics depthIntrinsics(DepthMode mode) const {
    return CameraIntrinsics::fromRaw(depth.intrinsics, mode);
  }
  // Throws InputError when the calibration has no colour camera.
  CameraIntrinsics colourIntrinsics(ColourResolution resolution) const;
};

}  // namespace sonopath::perception
