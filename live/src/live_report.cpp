#include "sonopath/live/live_report.hpp"

#include <algorithm>
#include <map>

namespace sonopath::live {

namespace {

using navigation::Mode;

nlohmann::json quantiles(const core::QuantileSketch& s,
                         const std::vector<std::pair<const char*, double>>& qs) {
  nlohmann::json j;
  for (const auto& [name, q] : qs) j[name] = s.quantile(q);
  j["max"] = s.max();
  j["n"] = s.count();
  return j;
}

}  // namespace

FaultWatch::FaultWatch(const system::FaultWindow& window) {
  f_.window = window;
}

void FaultWatch::add(const LiveCycleRecord& r) {
  const auto& c = r.log;
  const auto& w = f_.window.when;
  if (done_ || c.t_s < w.start_s) return;
  if (!start_x_) {
    start_x_ = c.x;
    f_.scanning_at_start = c.mode == Mode::kScanning;
  }
  if (c.t_s < w.end_s) {
    if (!f_.waiting_after_s && c.mode == Mode::kWaiting)
      f_.waiting_after_s = c.t_s - w.start_s, hold_x_ = c.x, hold_x_d_ = c.x_d;
    f_.probe_motion_m = std::max(f_.probe_motion_m, (c.x - *start_x_).norm());
    if (hold_x_ && c.mode == Mode::kWaiting) {
      f_.hold_motion_m = std::max(f_.hold_motion_m, (c.x - *hold_x_).norm());
      f_.reference_motion_m = std::max(f_.reference_motion_m, (c.x_d - *hold_x_d_).norm());
    }
    return;
  }
  if (!f_.reference_after_s && r.reference_available) f_.reference_after_s = c.t_s - w.end_s;
  if (c.mode == Mode::kScanning) f_.scanning_after_s = c.t_s - w.end_s, done_ = true;
}

FaultOutcome faultOutcome(const LiveRun& run, const system::FaultWindow& window) {
  FaultWatch watch(window);
  for (const auto& r : run.cycles) watch.add(r);
  return watch.outcome();
}

LiveTally::LiveTally(const LiveOptions& o, const control::SafetyLimits& limits, double control_rate_hz,
                     double late_threshold_us)
    : options_(o),
      limits_(limits),
      dt_s_(1.0 / control_rate_hz),
      late_threshold_us_(late_threshold_us),
      safety_(dt_s_, limits.max_torque_rate_Nm_per_s) {
  for (const auto& w : o.faults.windows()) faults_.emplace_back(w);
}

void LiveTally::cycle(const LiveCycleRecord& r) {
  if (r.frame_to_reference_ms) latency_ms_.add(*r.frame_to_reference_ms);
  if (cycles_ > 0) period_us_.add(static_cast<double>(r.period_ns) * 1e-3);
  compute_us_.add(static_cast<double>(r.compute_ns) * 1e-3);
  read_ns_.add(static_cast<double>(r.read_ns));
  const bool missed = static_cast<double>(r.lateness_ns) * 1e-3 > late_threshold_us_;
  missed_ += missed;
  const auto minute = static_cast<std::size_t>(std::max(0.0, r.log.t_s) / 60.0);
  if (minute >= missed_by_minute_.size()) missed_by_minute_.resize(minute + 1, 0);
  missed_by_minute_[minute] += missed;
  stale_events_ += was_available_ && !r.reference_available;
  was_available_ = r.reference_available;
  if (!first_scanning_s_ && r.log.mode == Mode::kScanning) first_scanning_s_ = r.log.t_s;
  last_t_s_ = r.log.t_s;
  safety_.add(r.log);
  for (auto& f : faults_) f.add(r);
  ++cycles_;
}

void LiveTally::frame(const LiveFrame& f) {
  perception_ms_.add(f.log.perception_ms);
  camera_ms_.add(f.camera_ms);
  waited_ms_.add(f.waited_ms);
  valid_ += f.log.valid;
  if (!f.log.valid) ++reasons_[core::invalidReasonName(f.log.reason)];
  ++frames_;
}

nlohmann::json LiveTally::json(const LiveRun& run) const {
  nlohmann::json j;
  j["source"] = run.source;
  j["backend"] = run.backend;
  if (options_.scenario) j["scenario"] = *options_.scenario, j["seed"] = options_.seed;
  j["duration_s"] = last_t_s_ ? *last_t_s_ + dt_s_ : 0.0;
  j["wall_s"] = run.wall_s;
  j["interrupted"] = run.interrupted;
  j["stop_requested_at_s"] = system::jsonOrNull(run.stop_requested_at_s);
  j["robot_clock_zero_realtime_s"] = {
      {"first_cycle", system::jsonOrNull(run.robot_clock_zero_realtime_s)},
      {"last_cycle", system::jsonOrNull(run.robot_clock_zero_realtime_at_end_s)}};
  j["realtime"] = run.realtime.fifo;
  j["realtime_detail"] = {{"sched_fifo", run.realtime.fifo},
                          {"memory_locked", run.realtime.memory_locked},
                          {"pinned", run.realtime.pinned},
                          {"cpu", run.realtime.cpu},
                          {"warning", run.realtime.warning}};
  j["frame_to_reference_ms"] = quantiles(latency_ms_, {{"p50", 0.5}, {"p99", 0.99}});
  j["perception_ms"] = quantiles(perception_ms_, {{"p50", 0.5}, {"p99", 0.99}});
  j["camera_ms"] = quantiles(camera_ms_, {{"p50", 0.5}, {"p99", 0.99}});
  j["frame_wait_ms"] = quantiles(waited_ms_, {{"p50", 0.5}, {"p99", 0.99}});
  j["frames"] = {{"captured", run.frames_captured},       {"processed", frames_},
                 {"dropped", run.frames_dropped},         {"valid", valid_},
                 {"blacked_out", run.frames_blacked_out}, {"invalid_reasons", reasons_}};
  j["control_period_us"] = quantiles(period_us_, {{"p50", 0.5}, {"p99", 0.99}});
  j["missed_deadlines"] = missed_;
  j["missed_deadline_threshold_us"] = late_threshold_us_;
  j["missed_deadlines_by_minute"] = missed_by_minute_;
  j["cycles"] = cycles_;
  j["log_dropped_cycles"] = run.log_dropped;
  j["cycle_compute_us"] = quantiles(compute_us_, {{"p50", 0.5}, {"p99.9", 0.999}});
  j["buffer_read_ns"] = quantiles(read_ns_, {{"p50", 0.5}, {"p99.9", 0.999}});
  j["stale_reference_events"] = stale_events_;
  j["scanning_reached"] = first_scanning_s_.has_value();
  j["first_scanning_s"] = system::jsonOrNull(first_scanning_s_);
  j.update(system::safetyJson(safety_.figures(), limits_));

  nlohmann::json faults = nlohmann::json::array();
  for (const auto& watch : faults_) {
    const FaultOutcome& f = watch.outcome();
    faults.push_back({{"kind", f.window.kind},
                      {"start_s", f.window.when.start_s},
                      {"end_s", f.window.when.end_s},
                      {"scanning_at_start", f.scanning_at_start},
                      {"waiting_after_s", system::jsonOrNull(f.waiting_after_s)},
                      {"probe_motion_mm", 1e3 * f.probe_motion_m},
                      {"hold_motion_mm", 1e3 * f.hold_motion_m},
                      {"reference_motion_mm", 1e3 * f.reference_motion_m},
                      {"reference_after_s", system::jsonOrNull(f.reference_after_s)},
                      {"scanning_after_s", system::jsonOrNull(f.scanning_after_s)}});
  }
  j["faults"] = faults;
  return j;
}

nlohmann::json liveSummaryJson(const LiveRun& run, const LiveOptions& o, const control::SafetyLimits& limits,
                               double late_threshold_us) {
  LiveTally tally(o, limits, run.control_rate_hz, late_threshold_us);
  for (const auto& c : run.cycles) tally.cycle(c);
  for (const auto& f : run.frames) tally.frame(f);
  return tally.json(run);
}

}  // namespace sonopath::live
