#pragma once
// Azure Kinect depth modes and how each maps the 1024×1024 calibration image to its output image
// (the SDK's mode-specific calibration: scale, then crop).

#include <string>
#include <utility>

namespace sonopath::perception {

enum class DepthMode { kNfovUnbinned, kNfov2x2Binned, kWfov2x2Binned, kWfovUnbinned };

struct DepthModeGeometry {
  int scaled_width;  // calibration image scaled to this size ...
  int scaled_height;
  int crop_x;  // ... then cropped by this offset ...
  int crop_y;
  int width;  // ... to the output image
  int height;
};

DepthModeGeometry geometry(DepthMode mode);
// The mode's specified operating range (hardware specification), metres: {min, max}.
std::pair<double, double> operatingRangeM(DepthMode mode);
std::string toString(DepthMode mode);
// Accepts the k4arecorder / K4A_DEPTH_MODE spelling ("NFOV_UNBINNED", ...). Throws InputError otherwise.
DepthMode depthModeFromString(const std::string& name);

}  // namespace sonopath::perception
