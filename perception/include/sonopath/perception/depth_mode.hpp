#pragma once
// Azure Kinect depth modes and how each maps the 1024×1024 calibration image to its output image.

#include <string>
#include <utility>

#include "sonopath/perception/sensor_mode_geometry.hpp"

namespace sonopath::perception {

enum class DepthMode { kNfovUnbinned, kNfov2x2Binned, kWfov2x2Binned, kWfovUnbinned };

SensorModeGeometry geometry(DepthMode mode);
// The mode's specified operating range (hardware specification), metres: {min, max}.
std::pair<double, double> operatingRangeM(DepthMode mode);
std::string toString(DepthMode mode);
// Accepts the k4arecorder / K4A_DEPTH_MODE spelling ("NFOV_UNBINNED", ...). Throws InputError otherwise.
DepthMode depthModeFromString(const std::string& name);

}  // namespace sonopath::perception
