#include "sonopath/sim/scan_world.hpp"

#include <gtest/gtest.h>

#include "scan_world_fixture.hpp"
#include "sonopath/control/inverse_kinematics.hpp"

using namespace sonopath;

namespace {

sim::PeoplePose nobody() {
  sim::PeoplePose p;
  p.patient_present = p.doctor_present = false;
  return p;
}

}  // namespace

// A known push on the probe tip, the arm held still: the wrist sensor's f_e is that push, in the base frame,
// with no torque about the TCP; ᴱf_z is positive when the push is against the beam (as the skin pushes back).
TEST(ScanWorld, WristSensorReadsAKnownPushWithTheRightSign) {
  testsupport::ScanWorldFixture f;
  const core::JointVector q = f.probeAtNeck(0.22);
  f.world.reset(q, nobody());
  const Eigen::Vector3d beam = f.world.truth().tcp.linear().col(2);
  sim::ProbeDisturbance push;
  push.push_N = -8.0 * beam + Eigen::Vector3d(0.0, 0.0, 3.0);
  core::Vector6d w = core::Vector6d::Zero();
  w.head<3>() = f.world.armBase().linear().transpose() * push.push_N;
  f.world.step(f.holding(q, w), nobody(), push);
  const auto s = f.world.robotState(0.001);
  EXPECT_LT((s.wrench_ext_base - w).norm(), 1e-6) << s.wrench_ext_base.transpose() << " vs " << w.transpose();
  EXPECT_LT(s.dq.norm(), 1e-9);  // held still: the torques balanced it
  const Eigen::Quaterniond probe(f.world.armBase().linear().transpose() * f.world.truth().tcp.linear());
  EXPECT_NEAR(control::probePushForce(s.wrench_ext_base, probe), 8.0 - 3.0 * beam.z(), 1e-6);
  EXPECT_GT(control::probePushForce(s.wrench_ext_base, probe), 7.9);
}

// The doctor's grip off the TCP: its force, the torque that makes about the TCP, and the hand's own torque
// toward the attitude it holds (here 0.1 rad off the probe's).
TEST(ScanWorld, WristSensorReadsTheGripWrenchAboutTheTcp) {
  testsupport::ScanWorldFixture f;
  const core::JointVector q = f.probeAtNeck(0.22);
  f.world.reset(q, nobody());
  sim::ProbeDisturbance grab;
  grab.grabbed = true;
  grab.grip_target_m = f.world.gripPoint() + Eigen::Vector3d(0.03, -0.02, 0.01);
  const Eigen::Vector3d turn(0.06, 0.0, -0.08);
  grab.grip_attitude = Eigen::Quaterniond(Eigen::AngleAxisd(turn.norm(), turn.normalized())) *
                       Eigen::Quaterniond(f.world.truth().tcp.linear());
  const Eigen::Vector3d force = f.params.grip_stiffness_N_per_m * Eigen::Vector3d(0.03, -0.02, 0.01);
  const Eigen::Vector3d torque = (f.world.gripPoint() - f.world.truth().tcp.translation()).cross(force) +
                                 f.params.grip_rot_stiffness_Nm_per_rad * turn;
  const Eigen::Matrix3d rt = f.world.armBase().linear().transpose();
  core::Vector6d w;
  w << rt * force, rt * torque;
  f.world.step(f.holding(q, w), nobody(), grab);
  const auto s = f.world.robotState(0.001);
  EXPECT_LT((s.wrench_ext_base - w).norm(), 1e-6) << s.wrench_ext_base.transpose() << " vs " << w.transpose();
}

// The probe 5 mm into the neck (the patient leant onto it): the tissue pushes it out along the skin normal
// with the model's force, and the sensor says ᴱf_z = f_n(5 mm) > 0.
TEST(ScanWorld, TissuePushesTheProbeOutOfTheNeck) {
  testsupport::ScanWorldFixture f;
  const core::JointVector q = f.probeAtNeck(0.22);
  sim::PeoplePose people;
  people.doctor_present = false;
  people.patient_offset_m.y() = -0.225;
  f.world.reset(q, people);
  const double expected = sim::tissueNormalForce(0.005, f.params.tissue);
  core::Vector6d w = core::Vector6d::Zero();
  w.head<3>() = f.world.armBase().linear().transpose() * (-expected * f.world.truth().tcp.linear().col(2));
  f.world.step(f.holding(q, w), people, {});
  EXPECT_TRUE(f.world.truth().contact.touching);
  EXPECT_NEAR(f.world.truth().contact.indentation_m, 0.005, 1e-4);
  const auto s = f.world.robotState(0.001);
  const Eigen::Quaterniond probe(f.world.armBase().linear().transpose() * f.world.truth().tcp.linear());
  EXPECT_NEAR(control::probePushForce(s.wrench_ext_base, probe), expected, 0.05);
  EXPECT_LT(s.dq.norm(), 1e-3);
}

// The sensor's noise and bias are what the parameters say.
TEST(ScanWorld, WristSensorNoiseAndBiasAreConfigurable) {
  testsupport::ScanWorldFixture f;
  f.params.sensor.force_noise_N = 0.5;
  f.params.sensor.force_bias_N = Eigen::Vector3d(0.0, 0.0, 2.0);
  sim::ScanWorld world(f.model.description(), sim::PatientShape{}, f.params, 7);
  const core::JointVector q = f.probeAtNeck(0.22);
  world.reset(q, nobody());
  world.step(f.holding(q, core::Vector6d::Zero()), nobody(), {});  // at rest: nothing but noise and bias
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double var = 0.0;
  constexpr int kSamples = 4000;
  const Eigen::Matrix3d probe = world.armBase().linear().transpose() * world.truth().tcp.linear();
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::Vector3d fe = probe.transpose() * world.robotState(0.0).wrench_ext_base.head<3>();
    mean += fe / kSamples;
    var += fe.x() * fe.x() / kSamples;
  }
  EXPECT_NEAR(mean.z(), -2.0, 0.05);  // a bias on the reading is minus that on f_e
  EXPECT_NEAR(std::sqrt(var), 0.5, 0.03);
}
