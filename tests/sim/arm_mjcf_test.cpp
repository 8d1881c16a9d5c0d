#include "sonopath/sim/arm_mjcf.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <utility>

#include "sonopath/control/robot_model.hpp"
#include "sonopath/system/probe_volume.hpp"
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

// The worst relative errors of MuJoCo's mass matrix and bias forces (C q̇ + g) against the model's over
// `states` random states within the joint limits.
std::pair<double, double> worstDynamicsErrors(const mjModel* m, mjData* d, const control::RobotModel& model,
                                              unsigned seed, int states) {
  control::RobotModelData data(model);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.05, 0.95), v(-2.0, 2.0);
  double worst_m = 0.0, worst_bias = 0.0;
  for (int k = 0; k < states; ++k) {
    core::JointVector q, dq;
    for (int i = 0; i < core::kJoints; ++i) {
      q[i] = model.limits().q_min[i] + u(rng) * (model.limits().q_max[i] - model.limits().q_min[i]);
      dq[i] = v(rng);
      d->qpos[i] = q[i];
      d->qvel[i] = dq[i];
    }
    mj_forward(m, d);
    control::JointMatrix m_mj;
    mj_fullM(m, m_mj.data(), d->qM);  // symmetric: row/column order does not matter
    const core::JointVector bias_mj = Eigen::Map<const core::JointVector>(d->qfrc_bias);
    control::RobotTerms t;
    EXPECT_TRUE(data.compute(q, dq, t));
    worst_m = std::max(worst_m, (m_mj - t.mass).norm() / t.mass.norm());
    worst_bias =
        std::max(worst_bias, (bias_mj - (t.coriolis + t.gravity)).norm() / (t.coriolis + t.gravity).norm());
    // The TCP site, where the generated MJCF has one, is the model's TCP.
    const int tcp = mj_name2id(m, mjOBJ_SITE, sim::kTcpSite);
    if (tcp >= 0) {
      EXPECT_LT((Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * tcp) - t.tcp_position_m).norm(), 1e-9);
    }
  }
  return {worst_m, worst_bias};
}

}  // namespace

// MuJoCo's mass matrix and bias forces (C q̇ + g) equal the KDL model's, at random states.
TEST(ArmMjcf, MuJoCoDynamicsEqualTheControllersModel) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  ArmWorld world(model.description());
  ASSERT_NE(world.m, nullptr);
  ASSERT_EQ(world.m->nv, core::kJoints);
  ASSERT_EQ(world.m->nu, core::kJoints);
  const auto [worst_m, worst_bias] = worstDynamicsErrors(world.m, world.d, model, 5, 20);
  RecordProperty("mass_matrix_relative_error", ::testing::PrintToString(worst_m));
  RecordProperty("bias_relative_error", ::testing::PrintToString(worst_bias));
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_LT(worst_bias, 1e-6);
}

// An oracle that shares no code with the model: MuJoCo's own URDF importer reads data/robots/panda.urdf (the
// model reads it through urdfdom into KDL), and its mass matrix and bias forces (C q̇ + g) at random states
// equal the model's without a tool. A link misread by the parser shows here, where the generated MJCF above
// would carry the same misreading on both sides.
TEST(ArmMjcf, MuJoCosUrdfImportHasTheControllersDynamics) {
  const std::string urdf = std::string(sonopath::test::kDataDir) + "/robots/panda.urdf";
  control::ToolParams none;
  none.mass_kg = 0.0;
  none.com_m.setZero();
  none.inertia_kgm2.setZero();
  none.tcp_m.setZero();
  const auto model = control::RobotModel::fromUrdf(urdf, none);
  char error[1000] = "";
  mjModel* m = mj_loadXML(urdf.c_str(), nullptr, error, sizeof error);
  ASSERT_NE(m, nullptr) << error;
  mjData* d = mj_makeData(m);
  ASSERT_EQ(m->nv, core::kJoints);
  const auto [worst_m, worst_bias] = worstDynamicsErrors(m, d, model, 17, 50);
  mj_deleteData(d);
  mj_deleteModel(m);
  RecordProperty("mass_matrix_relative_error", ::testing::PrintToString(worst_m));
  RecordProperty("bias_relative_error", ::testing::PrintToString(worst_bias));
  EXPECT_LT(worst_m, 1e-6);
  EXPECT_LT(worst_bias, 1e-6);
}

// The self-filter's volume covers every geom of the probe with the margin, so no probe point reaches the
// neck cloud: points on the surfaces of the tip ball and the housing capsule as MuJoCo compiled them, pushed
// out by just under the margin, all lie inside it; pushed out by more, none of the housing's does.
TEST(ArmMjcf, ProbeVolumeCoversTheProbesGeoms) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  const ArmWorld w(model.description());
  ASSERT_NE(w.d, nullptr);
  mj_kinematics(w.m, w.d);
  const int tcp = mj_name2id(w.m, mjOBJ_SITE, sim::kTcpSite);
  ASSERT_GE(tcp, 0);
  Eigen::Isometry3d world_from_tcp = Eigen::Isometry3d::Identity();
  world_from_tcp.translation() = Eigen::Map<const Eigen::Vector3d>(w.d->site_xpos + 3 * tcp);
  world_from_tcp.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(w.d->site_xmat + 9 * tcp);
  constexpr double kMargin = 0.005;
  const auto volume = system::probeVolume(model.description().tool, kMargin);
  const auto covered = [&](const Eigen::Vector3d& p_world) {
    const Eigen::Vector3d p = world_from_tcp.inverse() * p_world;
    return std::any_of(volume.begin(), volume.end(), [&](const auto& c) { return c.contains(p); });
  };
  int checked = 0;
  for (const char* name : {"probe_housing", sim::kProbeTipGeom}) {
    const int g = mj_name2id(w.m, mjOBJ_GEOM, name);
    ASSERT_GE(g, 0) << name;
    const Eigen::Vector3d c = Eigen::Map<const Eigen::Vector3d>(w.d->geom_xpos + 3 * g);
    const Eigen::Vector3d axis(w.d->geom_xmat[9 * g + 2], w.d->geom_xmat[9 * g + 5],
                               w.d->geom_xmat[9 * g + 8]);
    const double r = w.m->geom_size[3 * g],
                 half = w.m->geom_type[g] == mjGEOM_CAPSULE ? w.m->geom_size[3 * g + 1] : 0;
    // Points on the geom's surface: rings along its axis and the two end caps' poles.
    const Eigen::Vector3d e1 = axis.unitOrthogonal(), e2 = axis.cross(e1);
    for (double h = -half - r; h <= half + r + 1e-9; h += 0.002)
      for (int k = 0; k < 24; ++k) {
        const double along = std::clamp(h, -half, half), beyond = h - along;
        const double ring = std::sqrt(std::max(0.0, r * r - beyond * beyond));
        const double a = 2 * M_PI * k / 24;
        const Eigen::Vector3d out = (h - along) * axis + ring * (std::cos(a) * e1 + std::sin(a) * e2);
        const Eigen::Vector3d p = c + along * axis + out;
        EXPECT_TRUE(covered(p + 0.99 * kMargin * out.normalized())) << name << " at h = " << h;
        if (along == h) {
          EXPECT_FALSE(covered(p + 1.5 * kMargin * out.normalized())) << name << " at h = " << h;
        }
        ++checked;
      }
  }
  EXPECT_GT(checked, 1000);
}
