#pragma once
// Per-pixel normalised rays (x, y, 1) of one camera, computed once: unprojecting a depth pixel is then one
// multiply, and the virtual camera casts exactly the rays the real lens sees.

#include <Eigen/Core>
#include <vector>

#include "sonopath/perception/camera_intrinsics.hpp"

namespace sonopath::perception {

class RayTable {
 public:
  explicit RayTable(const CameraIntrinsics& intrinsics);

  int width() const { return width_; }
  int height() const { return height_; }
  bool valid(int u, int v) const { return valid_[index(u, v)] != 0; }
  // Normalised ray with z = 1; only meaningful where valid().
  const Eigen::Vector2f& ray(int u, int v) const { return rays_[index(u, v)]; }
  Eigen::Vector3f point(int u, int v, float depth_m) const {
    const auto& r = rays_[index(u, v)];
    return {r.x() * depth_m, r.y() * depth_m, depth_m};
  }
  int validCount() const;

 private:
  std::size_t index(int u, int v) const { return static_cast<std::size_t>(v) * width_ + u; }
  int width_, height_;
  std::vector<Eigen::Vector2f> rays_;
  std::vector<unsigned char> valid_;
};

}  // namespace sonopath::perception
