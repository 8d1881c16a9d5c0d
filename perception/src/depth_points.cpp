#include "sonopath/perception/depth_points.hpp"

#include "sonopath/core/error.hpp"

namespace sonopath::perception {

Cloud::Ptr unprojectDepth(const cv::Mat& depth_mm, const RayTable& rays) {
  if (depth_mm.type() != CV_16UC1 || depth_mm.cols != rays.width() || depth_mm.rows != rays.height())
    throw InputError("depth image is " + std::to_string(depth_mm.cols) + "x" + std::to_string(depth_mm.rows) +
                     " but the camera is " + std::to_string(rays.width()) + "x" +
                     std::to_string(rays.height()));
  auto cloud = std::make_shared<Cloud>();
  forEachDepthPoint(depth_mm, rays,
                    [&](int, int, const Eigen::Vector3f& p) { cloud->emplace_back(p.x(), p.y(), p.z()); });
  return cloud;
}

}  // namespace sonopath::perception
