#pragma once
// The factory calibration k4arecorder stores in every recording (its calibration.json attachment; the
// Azure Kinect SDK's k4a_device_get_raw_calibration gives the same JSON).

#include <string>

#include "sonopath/perception/device_calibration.hpp"

namespace sonopath::perception {

// Throw InputError naming the source and the field.
DeviceCalibration readCalibrationJson(const std::string& path);
DeviceCalibration parseCalibrationJson(const std::string& text, const std::string& source_name);

}  // namespace sonopath::perception
