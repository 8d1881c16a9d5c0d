#pragma once
// The depth image as points: every pixel with a return (non-zero) and a valid ray, unprojected into the
// depth-camera frame in metres, row by row.

#include <opencv2/core/mat.hpp>

#include "sonopath/perception/ray_table.hpp"
#include "sonopath/perception/recording.hpp"

namespace sonopath::perception {

// Calls f(u, v, point) for each such pixel of a CV_16UC1 depth image in mm, of the ray table's size, inside
// `roi` (clipped to the image; the whole image by default).
template <typename F>
void forEachDepthPoint(const cv::Mat& depth_mm, const RayTable& rays, F&& f,
                       cv::Rect roi = cv::Rect(0, 0, 1 << 30, 1 << 30)) {
  roi &= cv::Rect(0, 0, depth_mm.cols, depth_mm.rows);
  for (int v = roi.y; v < roi.y + roi.height; ++v) {
    const auto* row = depth_mm.ptr<std::uint16_t>(v);
    for (int u = roi.x; u < roi.x + roi.width; ++u)
      if (row[u] != 0 && rays.valid(u, v)) f(u, v, rays.point(u, v, 1e-3f * static_cast<float>(row[u])));
  }
}

// Throws InputError when the image and the ray table differ in size.
Cloud::Ptr unprojectDepth(const cv::Mat& depth_mm, const RayTable& rays);

}  // namespace sonopath::perception
