#pragma once
// How one camera mode maps its calibration image to the output image (the SDK's mode-specific calibration):
// scale the calibration image, then crop.

namespace sonopath::perception {

struct SensorModeGeometry {
  int scaled_width;  // calibration image scaled to this size ...
  int scaled_height;
  int crop_x;  // ... then cropped by this offset ...
  int crop_y;
  int width;  // ... to the output image
  int height;
};

}  // namespace sonopath::perception
