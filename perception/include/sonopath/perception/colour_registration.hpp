#pragma once
// The colour image resampled onto the depth image (colour-to-depth registration, what the SDK's
// k4a_transformation_color_image_to_depth_camera does): each depth point is moved into the colour camera with
// the calibration's extrinsics, projected with its Brown–Conrady model and takes the colour there.

#include <opencv2/core/mat.hpp>

#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

struct RegisteredColour {
  cv::Mat bgr;   // CV_8UC3, depth-image size; black where not seen
  cv::Mat seen;  // CV_8UC1, 255 where the colour camera sees the depth pixel's point
};

// A depth point is not seen when it projects outside the colour image or behind a surface nearer to the
// colour camera (the cameras are 3 cm apart: near object edges, each sees what the other cannot).
RegisteredColour registerColourToDepth(const cv::Mat& depth_mm, const RayTable& depth_rays,
                                       const ColourStream& colour, const cv::Mat& colour_bgr);

}  // namespace sonopath::perception
