#pragma once
// One control cycle as both runs (`simulate`, `live`) log it to log.csv (docs/simulation.md lists the
// columns): what the cycle computed, and the world's truth where a simulator knows it.

#include <Eigen/Core>
#include <cstdint>

#include "sonopath/control/control_output.hpp"
#include "sonopath/control/robot_state.hpp"
#include "sonopath/core/joint_vector.hpp"
#include "sonopath/core/vector6d.hpp"
#include "sonopath/navigation/mode.hpp"
#include "sonopath/system/control_cycle.hpp"

namespace sonopath::system {

struct CycleLog {
  double t_s = 0;
  navigation::Mode mode = navigation::Mode::kWaiting;
  double a_h = 0, a_p = 0, a_f = 0;
  double path_error_m = 0;  // the mode logic's ‖x − x_d(t_p)‖ (navigator.hpp); 0 without a path
  // The law's quantities (control/control_output.hpp), base frame: x̃, x̃̇, K_d(t) and C_d(t) diagonals,
  // the scale s the tank admitted, f_e as the controller used it.
  core::Vector6d error = core::Vector6d::Zero(), error_rate = core::Vector6d::Zero();
  core::Vector6d stiffness = core::Vector6d::Zero(), damping = core::Vector6d::Zero();
  double stiffness_scale = 0;
  core::Vector6d wrench = core::Vector6d::Zero();
  core::Vector6d wrench_bias = core::Vector6d::Zero();  // the F/T bias estimate f_e was corrected by
  double w_d_rad_per_s = 0;                             // ‖ω_d‖: how fast the reference turns
  Eigen::Vector3d x_d = Eigen::Vector3d::Zero(), x = Eigen::Vector3d::Zero();  // base frame
  double fz_N = 0;  // ᴱf_z as the controller sees it (the wrist sensor)
  core::JointVector tau_Nm = core::JointVector::Zero(), q = core::JointVector::Zero();
  double t_p_s = 0;
  bool progress_complete = false;
  bool stopped = false;
  control::StopReason stop_reason = control::StopReason::kNone;
  std::uint8_t flags = 0;
  double tank_J = 0, tank_injected_W = 0, tank_dissipated_W = 0,
         tank_deficit_J = 0;  // control/control_output.hpp
  // Truth
  bool touching = false;
  double contact_force_N = 0;  // |tissue force|
  bool grabbed = false;
  double grip_gap_m = 0;                                        // hand to grip point while held
  Eigen::Vector3d force_bias_true_N = Eigen::Vector3d::Zero();  // the F/T sensor's force bias, base frame
};

// The log line of one control cycle; t_s is the state's time. The truth stays at its defaults.
CycleLog cycleLog(const control::RobotState& state, const CycleOutput& out, control::StopReason stop);

}  // namespace sonopath::system
