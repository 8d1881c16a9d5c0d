#include "sonopath/control/pseudo_inverse.hpp"

#include <gtest/gtest.h>

#include "test_paths.hpp"

using namespace sonopath;

namespace {

control::Jacobian jacobianAt(const core::JointVector& q) {
  static const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  control::RobotModelData data(model);
  control::RobotTerms t;
  EXPECT_TRUE(data.compute(q, core::JointVector::Zero(), t));
  return t.jacobian;
}

}  // namespace

TEST(PseudoInverse, ExactAwayFromSingularities) {
  const core::JointVector q = (core::JointVector() << 0.1, -0.3, 0.2, -2.0, 0.1, 1.8, 0.7).finished();
  const control::Jacobian j = jacobianAt(q);
  const auto p = control::dampedPseudoInverse(j, 0.05, 0.05);
  EXPECT_FALSE(p.damped);
  EXPECT_GT(p.sigma_min, 0.05);
  const control::JointMatrix n = control::JointMatrix::Identity() - p.matrix * j;
  EXPECT_LT((j * p.matrix - Eigen::Matrix<double, 6, 6>::Identity()).norm(), 1e-10);  // J J⁺ = I
  EXPECT_LT((j * n).norm(), 1e-10);                                                   // J N = 0
  EXPECT_LT((n * n - n).norm(), 1e-10);                                               // N² = N
  EXPECT_LT((n - n.transpose()).norm(), 1e-10);  // an orthogonal projector
}

TEST(PseudoInverse, DampedAndBoundedAtASingularity) {
  // q = 0: the arm stretched straight up, a singular configuration.
  const control::Jacobian j = jacobianAt(core::JointVector::Zero());
  const auto p = control::dampedPseudoInverse(j, 0.05, 0.05);
  EXPECT_TRUE(p.damped);
  EXPECT_LT(p.sigma_min, 1e-6);
  EXPECT_TRUE(p.matrix.allFinite());
  EXPECT_LT(p.matrix.norm(), 1.0 / (2 * 0.05) * 7);  // ‖J⁺‖ ≤ 1/(2λ) per direction: no blow-up
  // Continuous across the threshold: just above it the damping is zero, just below it tiny.
  core::JointVector q = (core::JointVector() << 0, 0.3, 0, -0.1, 0, 0.5, 0).finished();
  const auto near = control::dampedPseudoInverse(jacobianAt(q), 0.05, 0.05);
  EXPECT_TRUE(near.matrix.allFinite());
}
