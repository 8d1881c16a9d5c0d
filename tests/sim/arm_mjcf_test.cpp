#include "sonopath/sim/arm_mjcf.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <memory>
#include <random>

#include "sonopath/control/robot_model.hpp"
#include "test_paths.hpp"

using namespace sonopath;

namespace {

// The arm alone in an empty world, compiled by MuJoCo from the generated MJCF.
struct ArmWorld {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  explicit ArmWorld(const control::RobotDescription& arm) {
    const sim::ArmMjcf x = sim::armMjcf(arm, Eigen::Isometry3d::Identity());
    const std::string xml = "<mujoco><compiler angle='radian' inertiafromgeom='false'/><worldbody>" +
                            x.bodies + "</worldbody><actuator>" + x.actuators + "</actuator></mujoco>";
    char error[1000] = "";
    mjVFS vfs;
    mj_defaultVFS(&vfs);
    mj_makeEmptyFileVFS(&vfs, "arm.xml", static_cast<int>(xml.size()));
    std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[mj_findFileVFS(&vfs, "arm.xml")]));
    m = mj_loadXML("arm.xml", &vfs, error, sizeof error);
    mj_deleteVFS(&vfs);
    EXPECT_NE(m, nullptr) << error;
    if (m) d = mj_makeData(m);
  }
  ~ArmWorld() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

}  // namespace

// MuJoCo's mass matrix and bias forces (C q̇ + g) equal the KDL model's, at random states.
TEST(ArmMjcf, MuJoCoDynamicsEqualTheControllersModel) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  ArmWorld world(model.description());
  ASSERT_NE(world.m, nullptr);
  ASSERT_EQ(world.m->nv, core::kJoints);
  ASSERT_EQ(world.m->nu, core::kJoints);
  control::RobotModelData data(model);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.1, 0.9), v(-1.5, 1.5);
  double worst_m = 0.0, worst_bias = 0.0;
  for (int k = 0; k < 20; ++k) {
    core::JointVector q, dq;
    for (int i = 0; i < core::kJoints; ++i) {
      q[i] = model.limits().q_min[i] + u(rng) * (model.limits().q_max[i] - model.limits().q_min[i]);
      dq[i] = v(rng);
      world.d->qpos[i] = q[i];
      world.d->qvel[i] = dq[i];
    }
    mj_forward(world.m, world.d);
    control::JointMatrix m_mj;
    mj_fullM(world.m, m_mj.data(), world.d->qM);  // symmetric: row/column order does not matter
    const core::JointVector bias_mj = Eigen::Map<const core::JointVector>(world.d->qfrc_bias);
    control::RobotTerms t;
    ASSERT_TRUE(data.compute(q, dq, t));
    worst_m = std::max(worst_m, (m_mj - t.mass).norm() / t.mass.norm());
    worst_bias =
        std::max(worst_bias, (bias_mj - (t.coriolis + t.gravity)).norm() / (t.coriolis + t.gravity).norm());
    // The TCP site is the model's TCP.
    const int tcp = mj_name2id(world.m, mjOBJ_SITE, sim::kTcpSite);
    EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(world.d->site_xpos + 3 * tcp) - t.tcp_position_m).norm(),
              1e-9);
  }
  RecordProperty("mass_matrix_relative_error", ::testing::PrintToString(worst_m));
  RecordProperty("bias_relative_error", ::testing::PrintToString(worst_bias));
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_LT(worst_bias, 1e-6);
}
