#include "sonopath/control/pseudo_inverse.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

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

// The oracles are Eigen's: a complete orthogonal decomposition for the Moore–Penrose inverse, and the SVD
// J = U Σ Vᵀ for the damped one, V diag(σᵢ / (σᵢ² + λ²)) Uᵀ — neither is the law's normal-equations solve.
Eigen::Matrix<double, 7, 6> dampedBySvd(const control::Jacobian& j, double lambda2) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(j), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix<double, 7, 6> out = Eigen::Matrix<double, 7, 6>::Zero();
  for (int i = 0; i < 6; ++i) {
    const double sigma = svd.singularValues()[i];
    out += svd.matrixV().col(i) * (sigma / (sigma * sigma + lambda2)) * svd.matrixU().col(i).transpose();
  }
  return out;
}

double sigmaMin(const control::Jacobian& j) {
  return Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(j)).singularValues().minCoeff();
}

core::JointVector randomPose(std::mt19937_64& rng) {
  // Within the Panda's joint limits, clear of them by 0.2 rad.
  const core::JointVector lo = (core::JointVector() << -2.7, -1.56, -2.7, -2.87, -2.7, 0.18, -2.7).finished();
  const core::JointVector hi = (core::JointVector() << 2.7, 1.56, 2.7, -0.27, 2.7, 3.55, 2.7).finished();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  core::JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
  return q;
}

}  // namespace

TEST(PseudoInverse, IsTheMoorePenroseInverseAwayFromSingularities) {
  std::mt19937_64 rng(7);
  int checked = 0;
  for (int k = 0; k < 200 && checked < 50; ++k) {
    const control::Jacobian j = jacobianAt(randomPose(rng));
    if (sigmaMin(j) < 0.06) continue;  // the damped band and a margin: tested below
    const auto p = control::dampedPseudoInverse(j, 0.05, 0.05);
    EXPECT_FALSE(p.damped);
    EXPECT_NEAR(p.sigma_min, sigmaMin(j), 1e-9);
    const Eigen::Matrix<double, 7, 6> oracle =
        Eigen::CompleteOrthogonalDecomposition<control::Jacobian>(j).pseudoInverse();
    EXPECT_LT((p.matrix - oracle).norm(), 1e-9 * oracle.norm());
    ++checked;
  }
  EXPECT_EQ(checked, 50);
}

TEST(PseudoInverse, DampedAsNakamuraHanafusaAtAndNearASingularity) {
  // q = 0 (stretched straight up, σ_min = 0) and poses near the elbow's stretch (q4 → 0) inside the band.
  for (const double q4 : {0.0, -0.01, -0.03, -0.06}) {
    core::JointVector q = core::JointVector::Zero();
    q[3] = q4;
    const control::Jacobian j = jacobianAt(q);
    const double sigma = sigmaMin(j), threshold = 0.05, lambda_max = 0.05;
    ASSERT_LT(sigma, threshold) << q4;
    const auto p = control::dampedPseudoInverse(j, threshold, lambda_max);
    EXPECT_TRUE(p.damped);
    const double r = sigma / threshold, lambda2 = (1.0 - r * r) * lambda_max * lambda_max;
    const Eigen::Matrix<double, 7, 6> oracle = dampedBySvd(j, lambda2);
    EXPECT_LT((p.matrix - oracle).norm(), 1e-8 * oracle.norm()) << q4;
    // σ/(σ² + λ²) ≤ 1/(2λ) for every σ: ‖J⁺‖₂ is bounded however singular J is.
    EXPECT_LE(Eigen::JacobiSVD<Eigen::MatrixXd>(Eigen::MatrixXd(p.matrix)).singularValues()[0],
              (1.0 + 1e-9) / (2.0 * std::sqrt(lambda2)))
        << q4;
  }
}

// Along a path whose σ_min crosses the threshold, J⁺ changes by no more at the crossing than at any other
// step of the same length: λ² rises from 0 continuously. (A λ that jumped on at the threshold would change
// the gain in the singular direction from 1/σ = 20 to σ/(σ² + λ²) = 10 in one step.)
TEST(PseudoInverse, ContinuousAcrossTheThreshold) {
  const double threshold = 0.05;
  const int steps = 2000;
  std::vector<Eigen::Matrix<double, 7, 6>> pinv;
  std::vector<double> sigma;
  for (int k = 0; k <= steps; ++k) {
    core::JointVector q = (core::JointVector() << 0.0, 0.3, 0.0, -0.4, 0.0, 0.9, 0.0).finished();
    q[3] = -0.4 + 0.38 * k / steps;  // σ_min rises through the threshold on the way
    const control::Jacobian j = jacobianAt(q);
    pinv.push_back(control::dampedPseudoInverse(j, threshold, 0.05).matrix);
    sigma.push_back(sigmaMin(j));
  }
  int crossing = -1;
  for (int k = 0; k < steps; ++k)
    if ((sigma[k] < threshold) != (sigma[k + 1] < threshold)) crossing = k;
  ASSERT_GE(crossing, 10) << "the path must cross σ_min = " << threshold << " (from " << sigma.front()
                          << " to " << sigma.back() << ")";
  ASSERT_LE(crossing, steps - 10);
  double largest_elsewhere = 0.0;
  for (int k = crossing - 10; k < crossing + 10; ++k)
    if (k != crossing) largest_elsewhere = std::max(largest_elsewhere, (pinv[k + 1] - pinv[k]).norm());
  const double at_crossing = (pinv[crossing + 1] - pinv[crossing]).norm();
  EXPECT_LT(at_crossing, 2.0 * largest_elsewhere)
      << "step at the crossing " << at_crossing << ", largest of its 20 neighbours " << largest_elsewhere;
}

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
