#include "sonopath/live/live_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

using namespace sonopath;
using navigation::Mode;

namespace {

// A run at 1 kHz: scanning, then waiting from `waiting_s`, scanning again from `scanning_s`; the probe moves
// along x at `speed` m/s while waiting.
live::LiveRun scripted(double waiting_s, double scanning_s, double speed) {
  live::LiveRun run;
  for (int k = 0; k < 6000; ++k) {
    live::LiveCycleRecord r;
    const double t = k * 1e-3;
    r.log.t_s = t;
    r.log.mode = t < waiting_s ? Mode::kScanning : t < scanning_s ? Mode::kWaiting : Mode::kScanning;
    r.log.x = Eigen::Vector3d(r.log.mode == Mode::kWaiting ? speed * (t - waiting_s) : 0.0, 0, 0);
    r.log.x_d = r.log.x + Eigen::Vector3d(0, 0.01, 0);
    r.period_ns = 1'000'000;
    r.lateness_ns = k % 1000 == 0 ? 300'000 : 10'000;
    if (k % 33 == 0) r.frame_to_reference_ms = 50.0;
    r.reference_available = !(t >= waiting_s && t < scanning_s);
    run.cycles.push_back(r);
  }
  return run;
}

}  // namespace

TEST(LiveReport, FaultOutcomeMeasuresWaitHoldAndResume) {
  const auto run = scripted(2.4, 4.3, 0.002);
  const system::FaultWindow w{"camera_blackout", {2.0, 4.0}};
  const auto f = live::faultOutcome(run, w);
  EXPECT_TRUE(f.scanning_at_start);
  EXPECT_NEAR(f.waiting_after_s.value(), 0.4, 1e-9);
  EXPECT_NEAR(f.scanning_after_s.value(), 0.3, 1e-9);
  EXPECT_NEAR(f.reference_after_s.value(), 0.3, 1e-9);
  EXPECT_NEAR(f.hold_motion_m, 0.002 * (4.0 - 1e-3 - 2.4), 1e-9);  // within the window only
  EXPECT_NEAR(f.probe_motion_m, f.hold_motion_m, 1e-9);
  EXPECT_NEAR(f.reference_motion_m, f.hold_motion_m, 1e-9);
}

TEST(LiveReport, FaultThatNeverResumesSaysSo) {
  const auto run = scripted(2.4, 99.0, 0.0);
  const auto f = live::faultOutcome(run, {"perception_stall", {2.0, 3.0}});
  EXPECT_FALSE(f.scanning_after_s.has_value());
  EXPECT_FALSE(f.reference_after_s.has_value());
  EXPECT_NEAR(f.waiting_after_s.value(), 0.4, 1e-9);
}

TEST(LiveReport, SummaryCountsDeadlinesStaleEventsAndLatency) {
  auto run = scripted(2.4, 4.3, 0.0);
  run.control_rate_hz = 1000.0;
  live::LiveOptions o;
  o.faults.camera_blackouts.push_back({2.0, 4.0});
  const auto j = live::liveSummaryJson(run, live::cycleLogs(run), o, control::SafetyLimits{});
  EXPECT_EQ(j["missed_deadlines"].get<long>(), 6);  // 300 µs late once a second
  EXPECT_EQ(j["stale_reference_events"].get<long>(), 1);
  EXPECT_DOUBLE_EQ(j["frame_to_reference_ms"]["p50"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(j["control_period_us"]["p99"].get<double>(), 1000.0);
  EXPECT_TRUE(j["scanning_reached"].get<bool>());
  EXPECT_EQ(j["faults"].size(), 1u);
  EXPECT_EQ(j["faults"][0]["kind"], "camera_blackout");
  EXPECT_EQ(j["nan_torques"].get<long>(), 0);
}
