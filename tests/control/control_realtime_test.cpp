// The 1 kHz cycle must not touch the heap: 10⁵ cycles of ControlCycle (buffer read, model, navigation,
// controller) with malloc interposed, and Eigen's own check armed (this binary compiles the control and
// navigation sources with EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include <memory>

#include "arm_simulation.hpp"
#include "sonopath/control/impedance_controller.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"
#include "sonopath/system/control_cycle.hpp"
#include "test_paths.hpp"

using namespace sonopath;

TEST(ControlRealtime, NoHeapAllocationInOneHundredThousandCycles) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  auto buffer = std::make_unique<system::TrajectoryBuffer>();
  auto cycle = std::make_unique<system::ControlCycle>(model, control::ControllerParams{},
                                                      navigation::NavigationParams{}, *buffer);
  const core::JointVector q0 = (core::JointVector() << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4).finished();
  testsupport::ArmSimulation arm(model, q0);
  const Eigen::Vector3d start = arm.terms().tcp_position_m;
  auto update = std::make_unique<navigation::TrajectoryUpdate>();
  update->frame_valid = update->path_valid = true;
  update->frame_origin_m = start + Eigen::Vector3d(0.05, 0.0, -0.02);
  update->frame_orientation = arm.terms().tcp_orientation;
  update->path_points = 100;
  for (int i = 0; i < 100; ++i) update->path_position_m[i] = Eigen::Vector3d(0.04, 0.0005 * i, 0.02);

  // The simulated arm is stepped outside the counted region; only the cycle is counted.
  std::int64_t allocations = 0;
  bool saw_mode[4] = {};
  for (int k = 0; k < 100000; ++k) {
    const double t = k * 1e-3;
    control::RobotState s = arm.state();
    s.time_s = t;
    // A hand near the probe for a while: human-guided; the camera off for a while: waiting.
    update->hands = t > 40.0 && t < 45.0 ? 1 : 0;
    update->hands_m[0] = arm.terms().tcp_position_m;
    update->capture_time_s = t;
    const bool camera = k % 33 == 0 && (t < 70.0 || t > 72.0);
    if (camera) {  // the perception thread's side
      buffer->writeSlot() = *update;
      buffer->publish();
    }
    control::StopReason stop{};
    {
      instrumentation::CountAllocations count;
      Eigen::internal::set_is_malloc_allowed(false);
      stop = cycle->step(s);
      Eigen::internal::set_is_malloc_allowed(true);
      allocations += count.count();
    }
    ASSERT_EQ(stop, control::StopReason::kNone) << control::stopReasonName(stop) << " at " << t;
    const system::CycleOutput* out = &cycle->output();
    saw_mode[static_cast<int>(out->navigation.mode)] = true;
    arm.step(out->control.tau_full_Nm, core::Vector6d::Zero(), 1e-3);
  }
  EXPECT_EQ(allocations, 0);
  for (int m = 0; m < 4; ++m)
    EXPECT_TRUE(saw_mode[m]) << navigation::modeName(static_cast<navigation::Mode>(m));
}

// The hard joint bounds re-solve the task once per bounded joint: that path too stays off the heap. Joint 7
// starts 0.1 rad before its guard and the reference turns the probe further that way about the beam.
TEST(ControlRealtime, NoHeapAllocationWhileAJointIsHeldAtItsBound) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  const control::ControllerParams params;
  control::ImpedanceController ctrl(params, model.limits());
  const core::JointVector q0 = (core::JointVector() << 0.3, 0.4, -0.3, -2.0, 0.3, 2.2,
                                model.limits().q_min[6] + params.joint_limit_guard_rad + 0.1)
                                   .finished();
  testsupport::ArmSimulation arm(model, q0);
  const control::RobotTerms t0 = arm.terms();
  std::int64_t allocations = 0;
  int bounded = 0;
  for (int k = 0; k < 3000; ++k) {
    control::ImpedanceReference ref;
    ref.desired.position_m = t0.tcp_position_m;
    ref.desired.orientation = t0.tcp_orientation * Eigen::AngleAxisd(-0.2e-3 * k, Eigen::Vector3d::UnitZ());
    ref.stiffness_scale = 1.0;
    ref.q_dn = q0;
    control::RobotState s = arm.state();
    s.time_s = k * 1e-3;
    const control::RobotTerms terms = arm.terms();
    control::StopReason stop{};
    {
      instrumentation::CountAllocations count;
      Eigen::internal::set_is_malloc_allowed(false);
      stop = ctrl.step(s, terms, ref);
      Eigen::internal::set_is_malloc_allowed(true);
      allocations += count.count();
    }
    ASSERT_EQ(stop, control::StopReason::kNone) << control::stopReasonName(stop) << " at " << s.time_s;
    const control::ControlOutput* out = &ctrl.output();
    bounded += (out->flags & control::kJointBounded) != 0;
    arm.step(out->tau_full_Nm, core::Vector6d::Zero(), 1e-3);
  }
  EXPECT_GT(bounded, 1000);
  EXPECT_EQ(allocations, 0);
}
