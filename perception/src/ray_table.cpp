#include "sonopath/perception/ray_table.hpp"

#include <algorithm>

namespace sonopath::perception {

RayTable::RayTable(const CameraIntrinsics& intr)
    : width_(intr.width()),
      height_(intr.height()),
      rays_(static_cast<std::size_t>(width_) * height_, Eigen::Vector2f::Zero()),
      valid_(static_cast<std::size_t>(width_) * height_, 0) {
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u)
      if (const auto r = intr.unprojectToRay({u, v})) {
        rays_[index(u, v)] = r->cast<float>();
        valid_[index(u, v)] = 1;
      }
}

int RayTable::validCount() const {
  return static_cast<int>(std::count(valid_.begin(), valid_.end(), 1));
}

}  // namespace sonopath::perception
