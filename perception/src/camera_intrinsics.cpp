#include "sonopath/perception/camera_intrinsics.hpp"

#include <Eigen/LU>
#include <cmath>

namespace sonopath::perception {

CameraIntrinsics CameraIntrinsics::fromRaw(const RawBrownConrady& raw, const SensorModeGeometry& g) {
  CameraIntrinsics c;
  c.d_ = raw;
  c.width_ = g.width;
  c.height_ = g.height;
  c.fx_ = raw.fx * g.scaled_width;
  c.fy_ = raw.fy * g.scaled_height;
  c.cx_ = raw.cx * g.scaled_width - g.crop_x - 0.5;
  c.cy_ = raw.cy * g.scaled_height - g.crop_y - 0.5;
  return c;
}

CameraIntrinsics CameraIntrinsics::fromPixels(int width, int height, double fx, double fy, double cx,
                                              double cy, const std::array<double, 8>& d) {
  CameraIntrinsics c;
  c.d_.k1 = d[0], c.d_.k2 = d[1], c.d_.p1 = d[2], c.d_.p2 = d[3];
  c.d_.k3 = d[4], c.d_.k4 = d[5], c.d_.k5 = d[6], c.d_.k6 = d[7];
  c.width_ = width, c.height_ = height;
  c.fx_ = fx, c.fy_ = fy, c.cx_ = cx, c.cy_ = cy;
  return c;
}

std::array<double, 8> CameraIntrinsics::opencvDistortion() const {
  return {d_.k1, d_.k2, d_.p1, d_.p2, d_.k3, d_.k4, d_.k5, d_.k6};
}

Eigen::Vector2d CameraIntrinsics::distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* jac) const {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y, r4 = r2 * r2, r6 = r4 * r2;
  const double num = 1 + d_.k1 * r2 + d_.k2 * r4 + d_.k3 * r6;
  const double den = 1 + d_.k4 * r2 + d_.k5 * r4 + d_.k6 * r6;
  const double s = num / den;
  const Eigen::Vector2d out(x * s + (r2 + 2 * x * x) * d_.p2 + 2 * x * y * d_.p1,
                            y * s + (r2 + 2 * y * y) * d_.p1 + 2 * x * y * d_.p2);
  if (jac) {
    const double dnum = d_.k1 + 2 * d_.k2 * r2 + 3 * d_.k3 * r4;  // d num / d r2
    const double dden = d_.k4 + 2 * d_.k5 * r2 + 3 * d_.k6 * r4;
    const double ds = (dnum * den - num * dden) / (den * den);  // d s / d r2
    // d r2/dx = 2x, d r2/dy = 2y
    (*jac)(0, 0) = s + x * ds * 2 * x + 6 * x * d_.p2 + 2 * y * d_.p1;
    (*jac)(0, 1) = x * ds * 2 * y + 2 * y * d_.p2 + 2 * x * d_.p1;
    (*jac)(1, 0) = y * ds * 2 * x + 2 * x * d_.p1 + 2 * y * d_.p2;
    (*jac)(1, 1) = s + y * ds * 2 * y + 6 * y * d_.p1 + 2 * x * d_.p2;
  }
  return out;
}

std::optional<Eigen::Vector2d> CameraIntrinsics::project(const Eigen::Vector3d& p) const {
  if (!(p.z() > 0)) return std::nullopt;
  const Eigen::Vector2d xy(p.x() / p.z(), p.y() / p.z());
  if (outsideMetricRadius(xy)) return std::nullopt;
  const Eigen::Vector2d xd = distort(xy, nullptr);
  return Eigen::Vector2d(fx_ * xd.x() + cx_, fy_ * xd.y() + cy_);
}

std::optional<Eigen::Vector2d> CameraIntrinsics::unprojectToRay(const Eigen::Vector2d& pixel) const {
  const Eigen::Vector2d target((pixel.x() - cx_) / fx_, (pixel.y() - cy_) / fy_);
  Eigen::Vector2d xy = target;  // pinhole start; distortion is mild near the centre
  constexpr int kMaxIterations = 30;
  constexpr double kTolerance = 1e-12;  // normalised units, ~5e-10 px
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::Matrix2d jac;
    const Eigen::Vector2d residual = distort(xy, &jac) - target;
    if (residual.squaredNorm() < kTolerance * kTolerance) break;
    const double det = jac.determinant();
    if (!(det > 1e-9)) return std::nullopt;  // past the fold of the model: no unique inverse
    xy -= jac.inverse() * residual;
    if (!xy.allFinite()) return std::nullopt;
  }
  Eigen::Matrix2d jac;
  if ((distort(xy, &jac) - target).norm() > 1e-9 || !(jac.determinant() > 1e-9)) return std::nullopt;
  if (outsideMetricRadius(xy)) return std::nullopt;
  return xy;
}

std::optional<Eigen::Vector3d> CameraIntrinsics::unproject(const Eigen::Vector2d& pixel, double depth) const {
  if (!(depth > 0) || !std::isfinite(depth)) return std::nullopt;
  const auto ray = unprojectToRay(pixel);
  if (!ray) return std::nullopt;
  return Eigen::Vector3d(ray->x() * depth, ray->y() * depth, depth);
}

}  // namespace sonopath::perception
