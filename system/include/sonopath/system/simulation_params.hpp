#pragma once
// The simulated world's parameters, the config's `simulation` section: the wrist F/T sensor's noise and bias,
// the tissue law, the doctor's grip. Plain values, no MuJoCo: the system's one config knows every section.

#include <Eigen/Geometry>

#include "sonopath/core/config_schema.hpp"
#include "sonopath/core/config_tree.hpp"

namespace sonopath::system {

// The neck's tissue, f_n = k0 δ + ½ k1 δ² + c δ̇ normal to the skin, Coulomb friction with viscous drag below
// it (sim/tissue_model.hpp).
struct TissueParams {
  double k0_N_per_m = 300.0;
  double k1_N_per_m2 = 1.4e5;
  double damping_Ns_per_m = 20.0;
  double friction_coefficient = 0.2;           // μ, with coupling gel
  double tangential_damping_Ns_per_m = 200.0;  // below μ f_n the skin drags the probe viscously
};

struct WristSensorParams {
  double force_noise_N = 0.15;  // 1σ per axis, white, per control cycle
  double torque_noise_Nm = 0.01;
  Eigen::Vector3d force_bias_N = Eigen::Vector3d::Zero();  // in the probe frame
  Eigen::Vector3d torque_bias_Nm = Eigen::Vector3d::Zero();
};

struct SimulationParams {
  // The arm's base in the world: at the patient's right, its x axis toward the neck, so that the probe
  // reaches the right side of the neck straight ahead, away from the camera's line of sight (front right).
  Eigen::Isometry3d arm_base = defaultArmBase();
  TissueParams tissue;
  WristSensorParams sensor;
  double grip_stiffness_N_per_m = 400.0;  // the doctor's hand on the probe housing
  double grip_damping_Ns_per_m = 25.0;
  // A hand grasps the housing: it holds the probe's attitude too, or a carried probe would trail behind the
  // grip like a dragged pendulum and twist the wrist through its range.
  double grip_rot_stiffness_Nm_per_rad = 5.0;
  double grip_rot_damping_Nms_per_rad = 0.3;
  double grip_offset_m = 0.08;  // where the hand holds the probe: this far from the flange along the probe

  static Eigen::Isometry3d defaultArmBase();
  // Section simulation: sensor.*, tissue.*, grip.* (data/config/default.yaml); throws ConfigError.
  static SimulationParams fromConfig(const core::ConfigTree& tree);
  static core::ConfigSchema configSchema();
};

}  // namespace sonopath::system
