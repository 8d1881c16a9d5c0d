#pragma once
// Azure Kinect colour camera modes as k4arecorder tags them (K4A_COLOR_MODE, e.g. "MJPG_720P"), and how each
// resolution maps the 4096×3072 calibration image to its output image.

#include <string>

#include "sonopath/perception/sensor_mode_geometry.hpp"

namespace sonopath::perception {

enum class ColourFormat { kMjpg, kNv12, kYuy2, kBgra };
enum class ColourResolution { k720p, k1080p, k1440p, k1536p, k2160p, k3072p };

struct ColourMode {
  ColourFormat format = ColourFormat::kMjpg;
  ColourResolution resolution = ColourResolution::k720p;
};

SensorModeGeometry geometry(ColourResolution resolution);
std::string toString(const ColourMode& mode);
// "MJPG_720P", "NV12_720P", ...; throws InputError naming the tag otherwise.
ColourMode colourModeFromString(const std::string& tag);

}  // namespace sonopath::perception
