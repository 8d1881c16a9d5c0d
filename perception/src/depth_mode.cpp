#include "sonopath/perception/depth_mode.hpp"

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

SensorModeGeometry geometry(DepthMode mode) {
  switch (mode) {
    case DepthMode::kNfovUnbinned:
      return {1024, 1024, 192, 180, 640, 576};
    case DepthMode::kNfov2x2Binned:
      return {512, 512, 96, 90, 320, 288};
    case DepthMode::kWfov2x2Binned:
      return {512, 512, 0, 0, 512, 512};
    case DepthMode::kWfovUnbinned:
      return {1024, 1024, 0, 0, 1024, 1024};
  }
  return {1024, 1024, 192, 180, 640, 576};
}

std::pair<double, double> operatingRangeM(DepthMode mode) {
  switch (mode) {
    case DepthMode::kNfovUnbinned:
      return {0.5, 3.86};
    case DepthMode::kNfov2x2Binned:
      return {0.5, 5.46};
    case DepthMode::kWfov2x2Binned:
      return {0.25, 2.88};
    case DepthMode::kWfovUnbinned:
      return {0.25, 2.21};
  }
  return {0.5, 3.86};
}

std::string toString(DepthMode mode) {
  switch (mode) {
    case DepthMode::kNfovUnbinned:
      return "NFOV_UNBINNED";
    case DepthMode::kNfov2x2Binned:
      return "NFOV_2X2BINNED";
    case DepthMode::kWfov2x2Binned:
      return "WFOV_2X2BINNED";
    case DepthMode::kWfovUnbinned:
      return "WFOV_UNBINNED";
  }
  return "NFOV_UNBINNED";
}

DepthMode depthModeFromString(const std::string& name) {
  for (auto m : {DepthMode::kNfovUnbinned, DepthMode::kNfov2x2Binned, DepthMode::kWfov2x2Binned,
                 DepthMode::kWfovUnbinned})
    if (toString(m) == name) return m;
  throw InputError("unknown depth mode '" + name +
                   "' (expected NFOV_UNBINNED, NFOV_2X2BINNED, WFOV_2X2BINNED or WFOV_UNBINNED)");
}

}  // namespace sonopath::perception
