#pragma once
// The factory calibration k4arecorder stores in every recording (calibration.json attachment).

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

  // Throw InputError naming the source and the field.
  static DeviceCalibration fromFile(const std::string& path);
  static DeviceCalibration fromJson(const std::string& text, const std::string& source_name);
};

}  // namespace sonopath::perception
