#include "sonopath/control/robot_model.hpp"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <random>

#include "sonopath/core/so3.hpp"
#include "test_paths.hpp"

using namespace sonopath;
using control::RobotModel;
using core::JointVector;

namespace {

const std::string kUrdf = std::string(sonopath::test::kDataDir) + "/robots/panda.urdf";

JointVector home() {
  return (JointVector() << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4).finished();
}

// Random configurations well inside the limits, with random velocities.
std::vector<std::pair<JointVector, JointVector>> samples(const RobotModel& m, int n) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.1, 0.9), v(-1.0, 1.0);
  std::vector<std::pair<JointVector, JointVector>> out;
  for (int k = 0; k < n; ++k) {
    JointVector q, dq;
    for (int i = 0; i < core::kJoints; ++i) {
      q[i] = m.limits().q_min[i] + u(rng) * (m.limits().q_max[i] - m.limits().q_min[i]);
      dq[i] = v(rng);
    }
    out.emplace_back(q, dq);
  }
  return out;
}

// q with joint i moved by ±h: for central differences.
std::pair<JointVector, JointVector> around(const JointVector& q, int i, double h) {
  JointVector a = q, b = q;
  a[i] += h;
  b[i] -= h;
  return {a, b};
}

class RobotModelTest : public ::testing::Test {
 protected:
  RobotModel model = RobotModel::fromUrdf(kUrdf, {});
  control::RobotModelData data{model};

  control::RobotTerms at(const JointVector& q, const JointVector& dq) {
    control::RobotTerms t;
    EXPECT_TRUE(data.compute(q, dq, t));
    return t;
  }
};

}  // namespace

TEST_F(RobotModelTest, FlangeAtHomeAndMassMatchTheReference) {
  // docs/sources.md (Panda): the DH chain puts the flange at (0.5545, 0, 0.6245) m at the home pose.
  const Eigen::Isometry3d f = model.flangePose(home());
  EXPECT_LT((f.translation() - Eigen::Vector3d(0.5545, 0.0, 0.6245)).norm(), 1e-4);
  EXPECT_NEAR(f.linear().col(2).z(), -1.0, 1e-9);  // flange pointing down
  // The TCP is 0.15 m further along the flange's z.
  EXPECT_LT((model.tcpPose(home()).translation() - Eigen::Vector3d(0.5545, 0.0, 0.4745)).norm(), 1e-4);
  // Links 1–7 weigh 16.062132 kg (Gaz et al.), link 0 0.629769 kg (franka_ros); the tool adds 0.3 kg.
  EXPECT_NEAR(model.movingMass(), 16.062132 + 0.30, 1e-9);
  const auto urdf = urdf::parseURDFFile(kUrdf);
  ASSERT_TRUE(urdf);
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  double total = 0.0;
  for (const auto& l : links)
    if (l->inertial) total += l->inertial->mass;
  EXPECT_NEAR(total, 16.062132 + 0.629769, 1e-9);
  EXPECT_DOUBLE_EQ(model.limits().tau_max[0], 87.0);
  EXPECT_DOUBLE_EQ(model.limits().q_max[3], -0.0698);
  EXPECT_DOUBLE_EQ(model.limits().dq_max[6], 2.61);
}

// The flange by the Panda's modified (Craig) Denavit–Hartenberg table, written here from Franka's FCI
// documentation (docs/sources.md) rather than read from the URDF the model parses: row i is a_{i−1},
// d_i, α_{i−1}; T_i = RotX(α_{i−1}) TransX(a_{i−1}) RotZ(θ_i) TransZ(d_i); the flange is d = 0.107 past
// joint 7.
namespace {

Eigen::Isometry3d flangeByDh(const JointVector& q) {
  struct Row {
    double a_m, d_m, alpha_rad;
  };
  static constexpr Row kDh[8] = {
      {0.0, 0.333, 0.0},           {0.0, 0.0, -M_PI / 2}, {0.0, 0.316, M_PI / 2}, {0.0825, 0.0, M_PI / 2},
      {-0.0825, 0.384, -M_PI / 2}, {0.0, 0.0, M_PI / 2},  {0.088, 0.0, M_PI / 2}, {0.0, 0.107, 0.0}};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double theta = i < 7 ? q[i] : 0.0;
    t = t * Eigen::AngleAxisd(kDh[i].alpha_rad, Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(kDh[i].a_m, 0, 0) * Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
        Eigen::Translation3d(0, 0, kDh[i].d_m);
  }
  return t;
}

}  // namespace

// At random poses over the whole range, not only at home: a misread joint axis, origin or sign in the URDF
// shows as a pose error wherever that joint is away from zero.
TEST_F(RobotModelTest, FlangeIsTheDhChainsAtRandomPoses) {
  for (const auto& [q, dq] : samples(model, 50)) {
    const Eigen::Isometry3d urdf = model.flangePose(q), dh = flangeByDh(q);
    EXPECT_LT((urdf.translation() - dh.translation()).norm(), 1e-6) << q.transpose();
    EXPECT_LT(Eigen::AngleAxisd(urdf.linear().transpose() * dh.linear()).angle(), 1e-6) << q.transpose();
  }
  // The table itself against the published home figure.
  EXPECT_LT((flangeByDh(home()).translation() - Eigen::Vector3d(0.5545, 0.0, 0.6245)).norm(), 1e-4);
}

TEST_F(RobotModelTest, MassMatrixIsSymmetricPositiveDefinite) {
  for (const auto& [q, dq] : samples(model, 20)) {
    const auto t = at(q, dq);
    EXPECT_LT((t.mass - t.mass.transpose()).norm(), 1e-12);
    const Eigen::SelfAdjointEigenSolver<control::JointMatrix> eig(t.mass);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 1e-4);
  }
}

TEST_F(RobotModelTest, GravityIsTheGradientOfPotentialEnergy) {
  constexpr double h = 1e-6;
  for (const auto& [q, dq] : samples(model, 10)) {
    const auto t = at(q, dq);
    for (int i = 0; i < core::kJoints; ++i) {
      const auto [a, b] = around(q, i, h);
      EXPECT_NEAR(t.gravity[i], (model.potentialEnergy(a) - model.potentialEnergy(b)) / (2 * h), 1e-6) << i;
    }
  }
}

TEST_F(RobotModelTest, JacobianIsTheDerivativeOfTheTcpPose) {
  constexpr double h = 1e-6;
  for (const auto& [q, dq] : samples(model, 10)) {
    const auto t = at(q, dq);
    for (int i = 0; i < core::kJoints; ++i) {
      const auto [a, b] = around(q, i, h);
      const Eigen::Isometry3d pa = model.tcpPose(a), pb = model.tcpPose(b);
      const Eigen::Vector3d v = (pa.translation() - pb.translation()) / (2 * h);
      const Eigen::Vector3d w =
          core::orientationError(Eigen::Quaterniond(pa.linear()), Eigen::Quaterniond(pb.linear())) / (2 * h);
      EXPECT_LT((t.jacobian.col(i).head<3>() - v).norm(), 1e-7) << i;
      EXPECT_LT((t.jacobian.col(i).tail<3>() - w).norm(), 1e-7) << i;
    }
    // And the TCP pose itself agrees with the set-up helper.
    EXPECT_LT((t.tcp_position_m - model.tcpPose(q).translation()).norm(), 1e-12);
  }
}

TEST_F(RobotModelTest, JacobianDotTimesVelocityIsTheDerivativeOfJAlongTheMotion) {
  constexpr double h = 1e-6;
  for (const auto& [q, dq] : samples(model, 10)) {
    const auto t = at(q, dq);
    const auto a = at(q + h * dq, dq), b = at(q - h * dq, dq);
    const core::Vector6d fd = (a.jacobian - b.jacobian) / (2 * h) * dq;
    EXPECT_LT((t.jacobian_dot_qdot - fd).norm(), 1e-6);
  }
}

TEST_F(RobotModelTest, CoriolisSatisfiesTheEnergyIdentity) {
  // q̇ᵀ Ṁ q̇ = 2 q̇ᵀ C q̇ (skew-symmetry of Ṁ − 2C along q̇).
  constexpr double h = 1e-6;
  for (const auto& [q, dq] : samples(model, 10)) {
    const auto t = at(q, dq);
    const control::JointMatrix m_dot = (at(q + h * dq, dq).mass - at(q - h * dq, dq).mass) / (2 * h);
    const double lhs = dq.dot(m_dot * dq), rhs = 2.0 * dq.dot(t.coriolis);
    EXPECT_NEAR(lhs, rhs, 1e-6 * std::max(1.0, std::abs(rhs)));
  }
}

TEST(RobotModelErrors, BadDescriptionsNameTheProblem) {
  EXPECT_THROW(RobotModel::fromUrdf("/nonexistent/panda.urdf", {}), control::ModelError);
  try {
    RobotModel::fromUrdf(kUrdf, {}, "panda_link0", "panda_link9");
    ADD_FAILURE();
  } catch (const control::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("panda_link9"), std::string::npos);
  }
  EXPECT_THROW(RobotModel::fromUrdf(kUrdf, {}, "panda_link0", "panda_link5"),
               control::ModelError);  // 5 joints
}
