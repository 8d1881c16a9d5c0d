#include "sonopath/system/simulation_params.hpp"

#include <cmath>

namespace sonopath::system {

Eigen::Isometry3d SimulationParams::defaultArmBase() {
  // The neck stands at ≈ (0, 0, 1.30) m; the base 0.75 m to the patient's right of it, slightly behind, on a
  // stand 0.95 m high, facing the neck: the probe reaches it forward, beam horizontal, elbow up.
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(-0.05, -0.75, 0.95);
  b.linear() = Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return b;
}

namespace {

using P = SimulationParams;
using R = core::ConfigRange;

const core::ConfigSection<P>& section() {
  static const auto s =
      core::ConfigSection<P>()
          .heading("simulation", "The closed loop in MuJoCo (sonopath simulate, docs/simulation.md).")
          .heading("simulation.sensor", "the wrist F/T sensor between flange and probe, probe frame")
          .number(
              "simulation.sensor.force_noise_N", [](P& p) -> double& { return p.sensor.force_noise_N; },
              R::nonNegative(), "1σ per axis, per control cycle")
          .number(
              "simulation.sensor.torque_noise_Nm", [](P& p) -> double& { return p.sensor.torque_noise_Nm; },
              R::nonNegative(), "")
          .vector3(
              "simulation.sensor.force_bias_N",
              [](P& p) -> Eigen::Vector3d& { return p.sensor.force_bias_N; }, R::any(), "")
          .vector3(
              "simulation.sensor.torque_bias_Nm",
              [](P& p) -> Eigen::Vector3d& { return p.sensor.torque_bias_Nm; }, R::any(), "")
          .heading("simulation.tissue", "f_n = k0 δ + ½ k1 δ² + c δ̇ (sim/tissue_model.hpp)")
          .number(
              "simulation.tissue.k0_N_per_m", [](P& p) -> double& { return p.tissue.k0_N_per_m; },
              R::positive(), "0.3 N/mm at first touch (docs/sources.md)")
          .number(
              "simulation.tissue.k1_N_per_m2", [](P& p) -> double& { return p.tissue.k1_N_per_m2; },
              R::nonNegative(), "10 N at 10 mm")
          .number(
              "simulation.tissue.damping_Ns_per_m", [](P& p) -> double& { return p.tissue.damping_Ns_per_m; },
              R::nonNegative(), "")
          .number(
              "simulation.tissue.friction_coefficient",
              [](P& p) -> double& { return p.tissue.friction_coefficient; }, R::nonNegative(),
              "with coupling gel")
          .number(
              "simulation.tissue.tangential_damping_Ns_per_m",
              [](P& p) -> double& { return p.tissue.tangential_damping_Ns_per_m; }, R::nonNegative(), "")
          .heading("simulation.grip", "the doctor's hand on the probe housing")
          .number("simulation.grip.stiffness_N_per_m", &P::grip_stiffness_N_per_m, R::positive(), "")
          .number("simulation.grip.damping_Ns_per_m", &P::grip_damping_Ns_per_m, R::nonNegative(), "")
          .number("simulation.grip.offset_m", &P::grip_offset_m, R::nonNegative(),
                  "from the flange along the probe")
          .number("simulation.grip.rot_stiffness_Nm_per_rad", &P::grip_rot_stiffness_Nm_per_rad,
                  R::nonNegative(), "the hand holds the probe's attitude too")
          .number("simulation.grip.rot_damping_Nms_per_rad", &P::grip_rot_damping_Nms_per_rad,
                  R::nonNegative(), "");
  return s;
}

}  // namespace

core::ConfigSchema SimulationParams::configSchema() {
  return section().schema();
}

SimulationParams SimulationParams::fromConfig(const core::ConfigTree& t) {
  return section().read(t);
}

}  // namespace sonopath::system
