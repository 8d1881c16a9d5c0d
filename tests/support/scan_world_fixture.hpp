#pragma once
// A ScanWorld with exact sensor readings and the arm posed around the neck, for the sim tests.

#include <stdexcept>
#include <string>

#include "sonopath/control/inverse_kinematics.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/core/vector6d.hpp"
#include "sonopath/sim/scan_world.hpp"
#include "test_paths.hpp"

namespace sonopath::testsupport {

struct ScanWorldFixture {
  control::RobotModel model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  system::SimulationParams params = [] {
    system::SimulationParams p;
    p.sensor.force_noise_N = p.sensor.torque_noise_Nm = 0.0;  // exact readings: this is a sign test
    return p;
  }();
  sim::ScanWorld world{model.description(), sim::PatientShape{}, params, 1};

  // The probe on the patient's right, its beam (z) pointing at the neck (+y), `gap_m` from the skin.
  core::JointVector probeAtNeck(double gap_m) const {
    const sim::NeckSurface neck = world.scene().neckSurface();
    Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();
    tcp.translation() = neck.pose * Eigen::Vector3d(0.0, -(neck.semi_lateral_m + gap_m), 0.04);
    tcp.linear().col(0) = Eigen::Vector3d::UnitZ();
    tcp.linear().col(1) = Eigen::Vector3d::UnitX();
    tcp.linear().col(2) = Eigen::Vector3d::UnitY();
    const auto ik = control::solveInverseKinematicsFromSeeds(model, world.armBase().inverse() * tcp);
    EXPECT_TRUE(ik.converged) << ik.position_error_m;
    return ik.q;
  }

  // Joint torques that hold the arm still against gravity and the wrench w (at the TCP, base frame).
  core::JointVector holding(const core::JointVector& q, const core::Vector6d& w_base) const {
    control::RobotModelData data(model);
    control::RobotTerms t;
    if (!data.compute(q, core::JointVector::Zero(), t)) throw std::runtime_error("holding: KDL failed");
    return t.gravity - t.jacobian.transpose() * w_base;
  }
};

}  // namespace sonopath::testsupport
