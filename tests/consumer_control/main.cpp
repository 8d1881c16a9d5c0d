// One second of the 1 kHz law on the Panda without perception: navigation has no trajectory, so it waits and
// holds the pose it started at. After the first cycle the base joint is held 0.01 rad off that pose: the
// impedance must push it back (a negative torque on joint 1), finite, far below the Panda's 87 N·m, while the
// reference stays where navigation entered waiting.
#include <cmath>
#include <cstdio>
#include <string>

#include "sonopath/control/impedance_controller.hpp"
#include "sonopath/control/robot_model.hpp"
#include "sonopath/navigation/navigator.hpp"

using namespace sonopath;

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::string share = argv[1];  // <prefix>/share/sonopath
  const auto model = control::RobotModel::fromUrdf(share + "/robots/panda.urdf", {});
  control::RobotModelData data(model);
  control::RobotTerms terms;
  const control::ControllerParams params;
  control::ImpedanceController controller(params, model.limits());
  navigation::Navigator navigator(navigation::NavigationParams{});

  control::RobotState state;
  state.q << 0.0, -M_PI / 4, 0.0, -3 * M_PI / 4, 0.0, M_PI / 2, M_PI / 4;
  const core::JointVector q0 = state.q;
  Eigen::Vector3d x0 = Eigen::Vector3d::Zero();
  double max_tau_Nm = 0.0, max_drift_m = 0.0, tau1_Nm = 0.0;
  bool waiting = true;
  for (int i = 0; i < 1000; ++i) {
    state.time_s = 1e-3 * i;
    state.q[0] = q0[0] + (i > 0 ? 0.01 : 0.0);
    if (!data.compute(state.q, state.dq, terms)) return 1;
    if (i == 0) x0 = terms.tcp_position_m;
    navigation::NavigationInput in;
    in.time_s = state.time_s;
    in.probe_position_m = terms.tcp_position_m;
    in.probe_orientation = terms.tcp_orientation;
    in.q = state.q;
    if (navigator.step(in, nullptr) != navigation::NavigationStatus::kOk) return 1;
    const auto& nav = navigator.output();
    waiting = waiting && nav.mode == navigation::Mode::kWaiting;
    if (controller.step(state, terms, {nav.desired, nav.q_dn, nav.stiffness_scale}) !=
        control::StopReason::kNone)
      return 1;
    const auto& out = controller.output();
    if (!out.tau_libfranka_Nm.allFinite()) return 1;
    max_tau_Nm = std::max(max_tau_Nm, out.tau_libfranka_Nm.cwiseAbs().maxCoeff());
    max_drift_m = std::max(max_drift_m, (nav.desired.position_m - x0).norm());
    tau1_Nm = out.tau_libfranka_Nm[0];
  }
  std::printf(
      "control consumer: 1000 cycles, waiting %s, joint 1 pushed back with %.3g Nm (max |tau| %.3g Nm), "
      "reference drift %.3g m\n",
      waiting ? "yes" : "no", tau1_Nm, max_tau_Nm, max_drift_m);
  return waiting && tau1_Nm < -0.1 && max_tau_Nm < 87.0 && max_drift_m < 1e-9 ? 0 : 1;
}
