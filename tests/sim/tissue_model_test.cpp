#include "sonopath/sim/tissue_model.hpp"

#include <gtest/gtest.h>

using namespace sonopath::sim;

namespace {

NeckSurface neck() {
  NeckSurface n;
  n.semi_ap_m = 0.05;
  n.semi_lateral_m = 0.06;
  n.z_min_m = -0.05;
  n.z_max_m = 0.13;
  return n;
}

}  // namespace

TEST(TissueModel, StiffensToAboutOneNewtonPerMillimetreAtTenNewtons) {
  const sonopath::system::TissueParams p;
  EXPECT_NEAR((tissueNormalForce(1e-4, p) - tissueNormalForce(0.0, p)) / 1e-4, 300.0,
              10.0);                                               // 0.3 N/mm first
  EXPECT_NEAR(tissueNormalForce(0.010, p), 10.0, 1e-9);            // 10 N at 10 mm
  EXPECT_NEAR(tissueNormalForce(0.010, p) / 0.010, 1000.0, 1e-6);  // secant 1 N/mm
  // In series with the controller's 630 N/m × (1 − a_f) and x_d 3 cm deep, the equilibrium is ≈ 10 N.
  double lo = 0.0, hi = 0.03;
  for (int i = 0; i < 60; ++i) {
    const double d = 0.5 * (lo + hi), f = tissueNormalForce(d, p);
    const double a_f = 1.0 - 1.0 / (1.0 + std::pow(f / 12.5, 6));
    (f < (1.0 - a_f) * 630.0 * (0.03 - d) ? lo : hi) = d;
  }
  EXPECT_NEAR(tissueNormalForce(lo, p), 10.0, 1.0);
}

TEST(TissueModel, PushesOutwardOnlyInsideTheSkin) {
  const sonopath::system::TissueParams p;
  const NeckSurface n = neck();
  const auto outside = tissueContact(n, {0.0, 0.061, 0.05}, Eigen::Vector3d::Zero(), p);
  EXPECT_FALSE(outside.touching);
  EXPECT_TRUE(outside.force_on_probe_N.isZero());
  const auto inside =
      tissueContact(n, {0.0, 0.052, 0.05}, Eigen::Vector3d::Zero(), p);  // 8 mm deep on the side
  ASSERT_TRUE(inside.touching);
  EXPECT_NEAR(inside.indentation_m, 0.008, 1e-6);
  EXPECT_GT(inside.force_on_probe_N.y(), 0.0);  // pushes the probe back out
  EXPECT_NEAR(inside.force_on_probe_N.norm(), tissueNormalForce(0.008, p), 1e-6);
  EXPECT_FALSE(tissueContact(n, {0.0, 0.052, 0.2}, Eigen::Vector3d::Zero(), p).touching);  // above the neck
  // Sliding along the skin: friction opposes the motion and never exceeds μ f_n.
  const auto sliding = tissueContact(n, {0.0, 0.052, 0.05}, {0.0, 0.0, 0.5}, p);
  EXPECT_LT(sliding.force_on_probe_N.z(), 0.0);
  EXPECT_LE(std::abs(sliding.force_on_probe_N.z()),
            p.friction_coefficient * tissueNormalForce(0.008, p) + 1e-9);
}
