#include "sonopath/perception/device_calibration.hpp"

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

CameraIntrinsics DeviceCalibration::colourIntrinsics(ColourResolution resolution) const {
  if (!colour) throw InputError("calibration of device '" + serial + "' has no colour camera");
  return CameraIntrinsics::fromRaw(colour->intrinsics, geometry(resolution));
}

}  // namespace sonopath::perception
