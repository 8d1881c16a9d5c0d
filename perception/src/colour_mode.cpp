#include "sonopath/perception/colour_mode.hpp"

#include <array>
#include <utility>

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

namespace {

constexpr std::array<std::pair<ColourFormat, const char*>, 4> kFormats{{{ColourFormat::kMjpg, "MJPG"},
                                                                        {ColourFormat::kNv12, "NV12"},
                                                                        {ColourFormat::kYuy2, "YUY2"},
                                                                        {ColourFormat::kBgra, "BGRA"}}};
constexpr std::array<std::pair<ColourResolution, const char*>, 6> kResolutions{
    {{ColourResolution::k720p, "720P"},
     {ColourResolution::k1080p, "1080P"},
     {ColourResolution::k1440p, "1440P"},
     {ColourResolution::k1536p, "1536P"},
     {ColourResolution::k2160p, "2160P"},
     {ColourResolution::k3072p, "3072P"}}};

}  // namespace

SensorModeGeometry geometry(ColourResolution resolution) {
  switch (resolution) {
    case ColourResolution::k720p:
      return {1280, 960, 0, 120, 1280, 720};
    case ColourResolution::k1080p:
      return {1920, 1440, 0, 180, 1920, 1080};
    case ColourResolution::k1440p:
      return {2560, 1920, 0, 240, 2560, 1440};
    case ColourResolution::k1536p:
      return {2048, 1536, 0, 0, 2048, 1536};
    case ColourResolution::k2160p:
      return {3840, 2880, 0, 360, 3840, 2160};
    case ColourResolution::k3072p:
      return {4096, 3072, 0, 0, 4096, 3072};
  }
  return {1280, 960, 0, 120, 1280, 720};
}

std::string toString(const ColourMode& mode) {
  std::string out;
  for (const auto& [f, name] : kFormats)
    if (f == mode.format) out = name;
  for (const auto& [r, name] : kResolutions)
    if (r == mode.resolution) out += std::string("_") + name;
  return out;
}

ColourMode colourModeFromString(const std::string& tag) {
  for (const auto& [f, fname] : kFormats)
    for (const auto& [r, rname] : kResolutions)
      if (tag == std::string(fname) + "_" + rname) return {f, r};
  throw InputError("unknown colour mode '" + tag +
                   "' (expected FORMAT_RESOLUTION, FORMAT one of MJPG, NV12, " +
                   "YUY2, BGRA and RESOLUTION one of 720P, 1080P, 1440P, 1536P, 2160P, 3072P)");
}

}  // namespace sonopath::perception
