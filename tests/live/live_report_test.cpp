#include "sonopath/live/live_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "sonopath/core/quantile.hpp"
#include "sonopath/live/timeline_samples.hpp"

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
  const auto j = live::liveSummaryJson(run, o, control::SafetyLimits{});
  EXPECT_EQ(j["missed_deadlines"].get<long>(), 6);                         // 300 µs late once a second
  EXPECT_EQ(j["missed_deadlines_by_minute"], nlohmann::json::array({6}));  // all in the first minute
  EXPECT_EQ(j["stale_reference_events"].get<long>(), 1);
  EXPECT_DOUBLE_EQ(j["frame_to_reference_ms"]["p50"].get<double>(), 50.0);
  EXPECT_DOUBLE_EQ(j["control_period_us"]["p99"].get<double>(), 1000.0);
  EXPECT_TRUE(j["scanning_reached"].get<bool>());
  EXPECT_EQ(j["faults"].size(), 1u);
  EXPECT_EQ(j["faults"][0]["kind"], "camera_blackout");
  EXPECT_EQ(j["nan_torques"].get<long>(), 0);
}

// The summary's quantiles come from fixed-memory sketches; the oracle is core::quantile over every value:
// a jittery period, compute time and latency agree within the sketch's 0.1 %, the maxima exactly.
TEST(LiveReport, StreamedQuantilesAgreeWithTheExactOnes) {
  auto run = scripted(99.0, 99.0, 0.0);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> jitter(0.0, 40e3);
  std::vector<double> period_us, compute_us, latency_ms;
  for (std::size_t k = 0; k < run.cycles.size(); ++k) {
    auto& r = run.cycles[k];
    r.period_ns = 1'000'000 + static_cast<std::int64_t>(jitter(rng)) + (k % 997 == 0 ? 2'000'000 : 0);
    r.compute_ns = 20'000 + static_cast<std::int64_t>(std::abs(jitter(rng)) / 4);
    if (k > 0) period_us.push_back(static_cast<double>(r.period_ns) * 1e-3);
    compute_us.push_back(static_cast<double>(r.compute_ns) * 1e-3);
    if (r.frame_to_reference_ms) {
      *r.frame_to_reference_ms = 30.0 + 1e-3 * static_cast<double>(k % 17);
      latency_ms.push_back(*r.frame_to_reference_ms);
    }
  }
  const auto j = live::liveSummaryJson(run, live::LiveOptions{}, control::SafetyLimits{});
  const auto near = [](double streamed, double exact) { return std::abs(streamed - exact) <= 1e-3 * exact; };
  for (const auto& [key, q] : {std::pair{"p50", 0.5}, {"p99", 0.99}}) {
    EXPECT_PRED2(near, j["control_period_us"][key].get<double>(), core::quantile(period_us, q)) << key;
    EXPECT_PRED2(near, j["frame_to_reference_ms"][key].get<double>(), core::quantile(latency_ms, q)) << key;
  }
  EXPECT_PRED2(near, j["cycle_compute_us"]["p99.9"].get<double>(), core::quantile(compute_us, 0.999));
  EXPECT_DOUBLE_EQ(j["control_period_us"]["max"].get<double>(), core::quantile(period_us, 1.0));
  EXPECT_EQ(j["control_period_us"]["n"].get<std::size_t>(), period_us.size());
  EXPECT_EQ(j["cycles"].get<std::size_t>(), run.cycles.size());
}

// The timeline's samples: every cycle while they fit, then evenly thinned — never more than the capacity,
// never fewer than half of it, always the first cycle and cycles a stride apart.
TEST(TimelineSamples, KeepEveryCycleThenThinEvenly) {
  live::TimelineSamples samples(8);
  for (int k = 0; k < 8; ++k) {
    system::CycleLog c;
    c.t_s = k;
    samples.add(c);
  }
  EXPECT_EQ(samples.samples().size(), 8u);
  EXPECT_EQ(samples.stride(), 1u);
  for (int k = 8; k < 1000; ++k) {
    system::CycleLog c;
    c.t_s = k;
    samples.add(c);
    ASSERT_LE(samples.samples().size(), 8u);
    ASSERT_GE(samples.samples().size(), 4u);
  }
  const auto& s = samples.samples();
  EXPECT_EQ(samples.stride(), 128u);  // 1000 cycles in at most 8 samples
  for (std::size_t i = 0; i < s.size(); ++i)
    EXPECT_EQ(s[i].t_s, static_cast<double>(i * samples.stride())) << i;
  EXPECT_THROW(live::TimelineSamples(1), std::invalid_argument);
}
