#include "sonopath/system/control_cycle.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <memory>

#include "arm_simulation.hpp"
#include "test_paths.hpp"

using namespace sonopath;
using core::JointVector;

namespace {

constexpr double kDt = 1e-3;

JointVector home() {
  return (JointVector() << 0, 0, 0, -M_PI / 2, 0, M_PI / 2, -M_PI / 4).finished();
}

// A default-configured cycle on the Panda and a simulated arm at home.
struct Rig {
  std::unique_ptr<system::TrajectoryBuffer> buffer = std::make_unique<system::TrajectoryBuffer>();
  std::unique_ptr<system::ControlCycle> cycle = std::make_unique<system::ControlCycle>(
      model(), control::ControllerParams{}, navigation::NavigationParams{}, *buffer);
  testsupport::ArmSimulation arm{model(), home()};

  static const control::RobotModel& model() {
    static const auto m =
        control::RobotModel::fromUrdf(std::string(sonopath::test::kDataDir) + "/robots/panda.urdf", {});
    return m;
  }
};

}  // namespace

// The whole cycle: nothing from perception → waiting, holding the pose; a trajectory arrives through the
// wait-free buffer → recovery toward it; the camera stops → waiting again once the reference is stale.
TEST(ControlCycle, PerceptionDrivesTheModesThroughTheBuffer) {
  Rig rig;
  auto& buffer = rig.buffer;
  auto& cycle = rig.cycle;
  auto& arm = rig.arm;
  const Eigen::Vector3d start = arm.terms().tcp_position_m;

  // A neck 10 cm in front of the probe: its first trajectory point 10 cm away along base x.
  const auto publish = [&](double t) {
    auto& u = buffer->writeSlot();
    u.capture_time_s = t;
    u.frame_valid = u.path_valid = true;
    u.frame_origin_m = start + Eigen::Vector3d(0.10, 0.0, -0.01);
    u.frame_orientation = arm.terms().tcp_orientation;
    u.path_points = 2;
    u.path_position_m[0] = Eigen::Vector3d(0.0, 0.0, 0.01);
    u.path_position_m[1] = Eigen::Vector3d(0.0, 0.01, 0.01);
    u.path_orientation[0] = u.path_orientation[1] = Eigen::Quaterniond::Identity();
    u.hands = 0;
    buffer->publish();
  };

  navigation::Mode mode_at_1s{}, mode_at_5s{}, mode_at_8s{};
  for (int k = 0; k < 8000; ++k) {
    const double t = k * kDt;
    if (t >= 1.0 && t < 6.0 && k % 33 == 0) publish(t);
    control::RobotState s = arm.state();
    s.time_s = t;
    const control::StopReason stop = cycle->step(s);
    ASSERT_EQ(stop, control::StopReason::kNone) << control::stopReasonName(stop) << " at " << t;
    const auto& out = cycle->output();
    if (k == 999) mode_at_1s = out.navigation.mode;
    if (k == 4999) mode_at_5s = out.navigation.mode;
    if (k == 7999) mode_at_8s = out.navigation.mode;
    arm.step(out.control.tau_full_Nm, core::Vector6d::Zero(), kDt);
    if (t < 1.0) {
      ASSERT_LT((arm.terms().tcp_position_m - start).norm(), 1e-3);  // waiting holds still
    }
  }
  EXPECT_EQ(mode_at_1s, navigation::Mode::kWaiting);
  EXPECT_EQ(mode_at_5s, navigation::Mode::kRecovery);  // 4 s into an 8 s minimum-jerk approach
  EXPECT_EQ(mode_at_8s, navigation::Mode::kWaiting);   // camera gone since 6 s
  // Half way through the approach, the probe has come half the way (φ(0.5) = 0.5) toward the target.
  EXPECT_GT((arm.terms().tcp_position_m - start).x(), 0.03);
}

// The cycle's wrench passes the guard: a 2-cycle 80 N spike and a 3-cycle NaN burst from the wrist sensor
// leave the arm running (flagged), a 4-cycle over-limit force stops it as external_force.
TEST(ControlCycle, SensorGlitchesAreBridgedACollisionStops) {
  Rig rig;
  auto& cycle = rig.cycle;
  auto& arm = rig.arm;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int held = 0;
  for (int k = 0; k < 400; ++k) {
    control::RobotState s = arm.state();
    s.time_s = k * kDt;
    if (k == 100 || k == 101) s.wrench_ext_base[0] = 80.0;
    if (k >= 200 && k < 203) s.wrench_ext_base[2] = nan;
    if (k >= 300) s.wrench_ext_base[1] = 40.0;
    const control::StopReason stop = cycle->step(s);
    const auto& out = cycle->output();
    held += (out.control.flags & control::kWrenchHeld) != 0;
    if (k < 303) {
      ASSERT_EQ(stop, control::StopReason::kNone) << k << ": " << control::stopReasonName(stop);
      ASSERT_TRUE(out.control.tau_full_Nm.allFinite()) << k;
    } else {
      EXPECT_EQ(stop, control::StopReason::kExternalForce) << k;
    }
    arm.step(out.control.tau_full_Nm, core::Vector6d::Zero(), kDt);
  }
  EXPECT_EQ(held, 2 + 3 + 3);
}
