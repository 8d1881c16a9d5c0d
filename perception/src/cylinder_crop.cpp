#include "sonopath/perception/cylinder_crop.hpp"

#include <algorithm>
#include <cmath>

#include "sonopath/perception/depth_points.hpp"

namespace sonopath::perception {

bool CylinderCrop::contains(const Eigen::Vector3d& p) const {
  const Eigen::Vector3d l = frame.toLocal(p);
  // Written so that a non-finite point (a PCD's invalid pixels) is outside.
  if (!(l.x() >= x_min_m && l.x() <= x_max_m && l.y() * l.y() + l.z() * l.z() <= radius_m * radius_m))
    return false;
  for (const auto& e : exclusions_m)
    if ((p - e).squaredNorm() < exclusion_radius_m * exclusion_radius_m) return false;
  for (const auto& c : robot)
    if (c.contains(p)) return false;
  return true;
}

cv::Rect CylinderCrop::imageBounds(const CameraIntrinsics& intr) const {
  // The box around the cylinder, sampled densely enough that distortion cannot bend its image past the
  // samples.
  constexpr int kSteps = 6;
  double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
  bool any = false, clipped = false;
  for (int i = 0; i <= kSteps; ++i)
    for (int j = 0; j <= kSteps; ++j)
      for (int k = 0; k <= kSteps; ++k) {
        const Eigen::Vector3d local(x_min_m + (x_max_m - x_min_m) * i / kSteps,
                                    radius_m * (2.0 * j / kSteps - 1), radius_m * (2.0 * k / kSteps - 1));
        const auto px = intr.project(frame.toParent(local));
        if (!px) {
          clipped = true;
          continue;
        }
        any = true;
        u0 = std::min(u0, px->x()), v0 = std::min(v0, px->y());
        u1 = std::max(u1, px->x()), v1 = std::max(v1, px->y());
      }
  const cv::Rect image(0, 0, intr.width(), intr.height());
  if (!any) return {};
  if (clipped) return image;  // part of the box is behind the camera or off the lens model: search everything
  constexpr int kMargin = 2;
  // Clamped to a band around the image before the integer box: a projection far off it (or not finite) is
  // no pixel, and would overflow an int.
  const auto pixel = [](double v, int size) {
    return std::isfinite(v) ? std::clamp(v, -1.0 * size, 2.0 * size) : (v > 0 ? 2.0 * size : -1.0 * size);
  };
  u0 = pixel(u0, intr.width()), u1 = pixel(u1, intr.width());
  v0 = pixel(v0, intr.height()), v1 = pixel(v1, intr.height());
  const int x0 = static_cast<int>(std::floor(u0)) - kMargin, y0 = static_cast<int>(std::floor(v0)) - kMargin;
  const int x1 = static_cast<int>(std::ceil(u1)) + kMargin, y1 = static_cast<int>(std::ceil(v1)) + kMargin;
  return cv::Rect(x0, y0, x1 - x0 + 1, y1 - y0 + 1) & image;
}

Cloud::Ptr CylinderCrop::apply(const cv::Mat& depth_mm, const RayTable& rays,
                               const CameraIntrinsics& intr) const {
  auto out = std::make_shared<Cloud>();
  apply(depth_mm, rays, intr, *out);
  return out;
}

void CylinderCrop::apply(const cv::Mat& depth_mm, const RayTable& rays, const CameraIntrinsics& intr,
                         Cloud& out) const {
  out.clear();
  forEachDepthPoint(
      depth_mm, rays,
      [&](int, int, const Eigen::Vector3f& p) {
        if (contains(p.cast<double>())) out.transient_emplace_back(p.x(), p.y(), p.z());
      },
      imageBounds(intr));
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
}

Cloud::Ptr CylinderCrop::apply(const Cloud& cloud) const {
  auto out = std::make_shared<Cloud>();
  apply(cloud, *out);
  return out;
}

void CylinderCrop::apply(const Cloud& cloud, Cloud& out) const {
  out.clear();
  for (const auto& p : cloud.points)
    if (contains(Eigen::Vector3d(p.x, p.y, p.z))) out.transient_push_back(p);
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
}

}  // namespace sonopath::perception
