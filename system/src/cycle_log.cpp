#include "sonopath/system/cycle_log.hpp"

namespace sonopath::system {

CycleLog cycleLog(const control::RobotState& state, const CycleOutput& out, control::StopReason stop) {
  CycleLog c;
  c.t_s = state.time_s;
  c.mode = out.navigation.mode;
  c.a_h = out.navigation.a_h;
  c.a_p = out.navigation.a_p;
  c.a_f = out.navigation.a_f;
  c.path_error_m = out.navigation.path_error_m;
  c.error = out.control.error;
  c.error_rate = out.control.error_rate;
  c.stiffness = out.control.stiffness;
  c.damping = out.control.damping;
  c.stiffness_scale = out.control.stiffness_scale;
  c.wrench = out.control.wrench;
  c.wrench_bias = out.wrench_bias;
  c.w_d_rad_per_s = out.navigation.desired.velocity.tail<3>().norm();
  c.x_d = out.navigation.desired.position_m;
  c.x = out.terms.tcp_position_m;
  c.fz_N = out.control.fz_probe_N;
  c.tau_Nm = out.control.tau_libfranka_Nm;
  c.q = state.q;
  c.t_p_s = out.navigation.progress_s;
  c.progress_complete = out.navigation.progress_complete;
  c.stopped = stop != control::StopReason::kNone;
  c.stop_reason = stop;
  c.flags = out.control.flags;
  c.tank_J = out.control.tank_J;
  c.tank_injected_W = out.control.tank_injected_W;
  c.tank_dissipated_W = out.control.tank_dissipated_W;
  c.tank_deficit_J = out.control.tank_deficit_J;
  return c;
}

}  // namespace sonopath::system
