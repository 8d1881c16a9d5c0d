// The 1 kHz cycle must not touch the heap: 10⁵ cycles of ControlCycle (buffer read, model, navigation,
// controller) with malloc interposed, and Eigen's own check armed (this binary compiles the control and
// navigation sources with EIGEN_RUNTIME_NO_MALLOC).
#include <gtest/gtest.h>

#include <memory>

#include "arm_simulation.hpp"
#include "sonopath/control/control_cycle.hpp"
#include "sonopath/instrumentation/allocation_counter.hpp"
#include "test_paths.hpp"

using namespace sonopath;

TEST(ControlRealtime, NoHeapAllocationInOneHundredThousandCycles) {
  const auto model =
      control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
  auto buffer = std::make_unique<control::TrajectoryBuffer>();
  auto cycle = std::make_unique<control::ControlCycle>(model, control::ControllerParams{},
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
    const control::CycleOutput* out = nullptr;
    {
      instrumentation::CountAllocations count;
      Eigen::internal::set_is_malloc_allowed(false);
      out = &cycle->step(s);
      Eigen::internal::set_is_malloc_allowed(true);
      allocations += count.count();
    }
    ASSERT_FALSE(out->control.stopped) << control::stopReasonName(out->control.reason) << " at " << t;
    saw_mode[static_cast<int>(out->navigation.mode)] = true;
    arm.step(out->control.tau_full_Nm, control::Vector6d::Zero(), 1e-3);
  }
  EXPECT_EQ(allocations, 0);
  for (int m = 0; m < 4; ++m)
    EXPECT_TRUE(saw_mode[m]) << navigation::modeName(static_cast<navigation::Mode>(m));
}
