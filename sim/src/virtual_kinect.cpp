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
      range_m_(perception::operatingRangeM(mode)) {
  // The rays in the world and, per 16×16 tile, the cone that holds them: fixed with the camera.
  constexpr int kTile = 16;
  const int w = rays_.width(), h = rays_.height();
  directions_.resize(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), Eigen::Vector3d::Zero());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      if (rays_.valid(u, v)) {
        const auto& ray = rays_.ray(u, v);
        directions_[static_cast<std::size_t>(v * w + u)] =
            world_from_camera_.linear() * Eigen::Vector3d(ray.x(), ray.y(), 1.0);
      }
  for (int v0 = 0; v0 < h; v0 += kTile)
    for (int u0 = 0; u0 < w; u0 += kTile) {
      Tile tile{u0, v0, std::min(w, u0 + kTile), std::min(h, v0 + kTile)};
      const auto each = [&](const auto& f) {
        for (int v = tile.v0; v < tile.v1; ++v)
          for (int u = tile.u0; u < tile.u1; ++u)
            if (rays_.valid(u, v)) f(directions_[static_cast<std::size_t>(v * w + u)].normalized());
      };
      each([&](const Eigen::Vector3d& d) { tile.axis += d; });
      if (tile.axis.squaredNorm() == 0) continue;
      tile.axis.normalize();
      double min_cos = 1;
      each([&](const Eigen::Vector3d& d) { min_cos = std::min(min_cos, tile.axis.dot(d)); });
      tile.half_angle_rad = std::acos(std::clamp(min_cos, -1.0, 1.0));
      tiles_.push_back(tile);
    }
}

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
  const NeckSurface neck = scene.neckSurface();
  // Tiles of pixels are independent: split them over the cores (mj_ray's parts only read the model and
  // data). Each tile casts only among the geoms its cone of rays can reach.
  const auto cast = [&](std::size_t t0, std::size_t t1) {
    for (std::size_t t = t0; t < t1; ++t) {
      const Tile& tile = tiles_[t];
      const std::vector<int> geoms = scene.geomsInCone(eye, tile.axis, tile.half_angle_rad);
      for (int v = tile.v0; v < tile.v1; ++v)
        for (int u = tile.u0; u < tile.u1; ++u) {
          if (!rays_.valid(u, v)) continue;
          // With the ray's camera z = 1, the distance in units of |dir| is the depth Z itself.
          const double depth =
              scene.castRay(eye, directions_[static_cast<std::size_t>(v * w + u)], geoms, neck, nullptr);
          if (depth > 0) z_m.at<float>(v, u) = static_cast<float>(depth);
        }
    }
  };
  const int threads = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (int i = 0; i < threads; ++i)
    pool.emplace_back(cast, tiles_.size() * i / threads, tiles_.size() * (i + 1) / threads);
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
