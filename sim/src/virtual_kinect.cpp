#include "sonopath/sim/virtual_kinect.hpp"

#include <algorithm>
#include <cmath>
#include <thread>
#include <vector>

namespace sonopath::sim {

VirtualKinect::VirtualKinect(const perception::CameraIntrinsics& intrinsics, perception::DepthMode mode,
                             const Eigen::Isometry3d& world_from_camera, const DepthNoise& noise)
    : intrinsics_(intrinsics),
      rays_(intrinsics),
      world_from_camera_(world_from_camera),
      noise_(noise),
      range_m_(perception::operatingRangeM(mode)) {}

Eigen::Isometry3d VirtualKinect::lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear().col(0) = x;
  t.linear().col(1) = y;
  t.linear().col(2) = z;
  t.translation() = eye;
  return t;
}

cv::Mat VirtualKinect::render(const ClinicScene& scene, std::mt19937_64& rng, bool noise_free) const {
  const int w = rays_.width(), h = rays_.height();
  cv::Mat z_m(h, w, CV_32F, cv::Scalar(0));
  const Eigen::Vector3d eye = world_from_camera_.translation();
  const Eigen::Matrix3d r = world_from_camera_.linear();
  const auto direction = [&](int u, int v) -> Eigen::Vector3d {
    const auto& ray = rays_.ray(u, v);
    return r * Eigen::Vector3d(ray.x(), ray.y(), 1.0);
  };
  // Tiles of pixels are independent: split their rows over the cores (mj_ray's parts only read the model
  // and data). Each tile casts only among the geoms its cone of rays can reach.
  constexpr int kTile = 16;
  const auto tile_rows = [&](int row0, int row1) {
    std::vector<Eigen::Vector3d> dirs;
    for (int v0 = row0 * kTile; v0 < std::min(h, row1 * kTile); v0 += kTile)
      for (int u0 = 0; u0 < w; u0 += kTile) {
        const int v1 = std::min(h, v0 + kTile), u1 = std::min(w, u0 + kTile);
        Eigen::Vector3d axis = Eigen::Vector3d::Zero();
        for (int v = v0; v < v1; ++v)
          for (int u = u0; u < u1; ++u)
            if (rays_.valid(u, v)) axis += direction(u, v).normalized();
        if (axis.squaredNorm() == 0) continue;
        axis.normalize();
        double min_cos = 1;
        for (int v = v0; v < v1; ++v)
          for (int u = u0; u < u1; ++u)
            if (rays_.valid(u, v)) min_cos = std::min(min_cos, axis.dot(direction(u, v).normalized()));
        const std::vector<int> geoms =
            scene.geomsInCone(eye, axis, std::acos(std::clamp(min_cos, -1.0, 1.0)));
        for (int v = v0; v < v1; ++v)
          for (int u = u0; u < u1; ++u) {
            if (!rays_.valid(u, v)) continue;
            // With the ray's camera z = 1, the distance in units of |dir| is the depth Z itself.
            const double depth = scene.castRay(eye, direction(u, v), geoms, nullptr);
            if (depth > 0) z_m.at<float>(v, u) = static_cast<float>(depth);
          }
      }
  };
  const int threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  const int tiles_down = (h + kTile - 1) / kTile;
  for (int i = 0; i < threads; ++i)
    pool.emplace_back(tile_rows, tiles_down * i / threads, tiles_down * (i + 1) / threads);
  for (auto& t : pool) t.join();

  cv::Mat out(h, w, CV_16U, cv::Scalar(0));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float zf = z_m.at<float>(v, u);
      if (zf <= 0) continue;
      double z = zf;
      if (!noise_free) {
        if (z < range_m_.first || z > range_m_.second) continue;
        // Incidence from the clean depth's local surface normal (central differences of 3-D points).
        if (u > 0 && v > 0 && u + 1 < w && v + 1 < h) {
          const float zl = z_m.at<float>(v, u - 1), zr = z_m.at<float>(v, u + 1);
          const float zu = z_m.at<float>(v - 1, u), zd = z_m.at<float>(v + 1, u);
          if (zl > 0 && zr > 0 && zu > 0 && zd > 0) {
            const Eigen::Vector3f dx = rays_.point(u + 1, v, zr) - rays_.point(u - 1, v, zl);
            const Eigen::Vector3f dy = rays_.point(u, v + 1, zd) - rays_.point(u, v - 1, zu);
            const Eigen::Vector3f n = dx.cross(dy).normalized();
            const Eigen::Vector3f view = rays_.point(u, v, zf).normalized();
            const double c = std::abs(n.dot(view));
            const double keep =
                (c - noise_.grazing_cos_drop) / (noise_.grazing_cos_keep - noise_.grazing_cos_drop);
            if (!(uniform(rng) < keep)) continue;
          }
        }
        z += noise_.sigma_at_1m_m * z * z * gauss(rng);
      }
      const long mm = std::lround(z * 1000.0);
      if (mm > 0 && mm < 65536) out.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(mm);
    }
  return out;
}

bool VirtualKinect::measures(const ClinicScene& scene, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                             double tol) const {
  const Eigen::Vector3d eye = world_from_camera_.translation();
  const Eigen::Vector3d dir = p - eye;
  if (std::abs(n.normalized().dot(dir.normalized())) < noise_.grazing_cos_keep) return false;
  const double t = scene.castRay(eye, dir, nullptr);  // in units of |dir|: 1 means the point itself
  return t > 0 && std::abs(t - 1.0) * dir.norm() < tol;
}

}  // namespace sonopath::sim
