#include "mls_smoother.hpp"

#include <gtest/gtest.h>

#include <random>

using namespace sonopath::perception;

TEST(MlsSmoother, SmoothsANoisyCylinderOntoItsSurface) {
  // Half a cylinder of radius 5 cm about the y-axis, 1 mm depth-like noise along z.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n(0, 0.001);
  Cloud cloud;
  for (double a = -1.2; a <= 1.2; a += 0.025)
    for (double y = -0.05; y <= 0.05; y += 0.002) {
      const double e = n(rng);
      cloud.emplace_back(0.05 * std::sin(a), y, 1.0 - 0.05 * std::cos(a) + e);
    }
  const auto out = MlsSmoother(0.015, 2).smooth(cloud);
  ASSERT_GT(out.cloud->size(), cloud.size() * 9 / 10);
  double err2 = 0;
  std::size_t inner = 0;
  for (const auto& p : out.cloud->points) {
    if (std::abs(p.y) > 0.035 || std::abs(p.x) > 0.04) continue;  // away from the borders
    const double r = std::hypot(p.x, p.z - 1.0);
    err2 += (r - 0.05) * (r - 0.05);
    ++inner;
    // The normal is radial (either sign).
    const Eigen::Vector3d radial = Eigen::Vector3d(p.x, 0, p.z - 1.0).normalized();
    EXPECT_GT(std::abs(radial.dot(p.getNormalVector3fMap().cast<double>())), 0.98);
  }
  ASSERT_GT(inner, 500u);
  const double rms = std::sqrt(err2 / static_cast<double>(inner));
  EXPECT_LT(rms, 0.4e-3);  // from 1 mm of noise
  EXPECT_GT(out.residual_rms_m, 0.5e-3);
  EXPECT_LT(out.residual_rms_m, 1.5e-3);  // ≈ the noise it removed
}

TEST(MlsSmoother, EmptyInput) {
  EXPECT_TRUE(MlsSmoother(0.02, 2).smooth(Cloud{}).cloud->empty());
}
