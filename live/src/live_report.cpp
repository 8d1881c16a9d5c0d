#include "sonopath/live/live_report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "sonopath/core/quantile.hpp"
#include "sonopath/system/run_figures.hpp"

namespace sonopath::live {

namespace {

using navigation::Mode;

nlohmann::json quantiles(const std::vector<double>& v,
                         const std::vector<std::pair<const char*, double>>& qs) {
  nlohmann::json j;
  for (const auto& [name, q] : qs) j[name] = core::quantile(v, q);
  j["max"] = v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
  j["n"] = v.size();
  return j;
}

}  // namespace

FaultOutcome faultOutcome(const LiveRun& run, const system::FaultWindow& w) {
  FaultOutcome f;
  f.window = w;
  const system::CycleLog *start = nullptr, *hold = nullptr;
  for (const auto& r : run.cycles) {
    const auto& c = r.log;
    if (c.t_s < w.when.start_s) continue;
    if (!start) {
      start = &c;
      f.scanning_at_start = c.mode == Mode::kScanning;
    }
    if (c.t_s < w.when.end_s) {
      if (!f.waiting_after_s && c.mode == Mode::kWaiting)
        f.waiting_after_s = c.t_s - w.when.start_s, hold = &c;
      f.probe_motion_m = std::max(f.probe_motion_m, (c.x - start->x).norm());
      if (hold && c.mode == Mode::kWaiting) {
        f.hold_motion_m = std::max(f.hold_motion_m, (c.x - hold->x).norm());
        f.reference_motion_m = std::max(f.reference_motion_m, (c.x_d - hold->x_d).norm());
      }
    } else {
      if (!f.reference_after_s && r.reference_available) f.reference_after_s = c.t_s - w.when.end_s;
      if (c.mode == Mode::kScanning) {
        f.scanning_after_s = c.t_s - w.when.end_s;
        break;
      }
    }
  }
  return f;
}

nlohmann::json liveSummaryJson(const LiveRun& run, const std::vector<system::CycleLog>& logs,
                               const LiveOptions& o, const control::SafetyLimits& limits,
                               double late_threshold_us) {
  std::vector<double> latency_ms, period_us, compute_us, read_ns;
  long missed = 0, stale_events = 0;
  bool was_available = false;
  std::optional<double> first_scanning_s;
  for (std::size_t i = 0; i < run.cycles.size(); ++i) {
    const auto& r = run.cycles[i];
    if (r.frame_to_reference_ms) latency_ms.push_back(*r.frame_to_reference_ms);
    if (i > 0) period_us.push_back(static_cast<double>(r.period_ns) * 1e-3);
    compute_us.push_back(static_cast<double>(r.compute_ns) * 1e-3);
    read_ns.push_back(static_cast<double>(r.read_ns));
    missed += static_cast<double>(r.lateness_ns) * 1e-3 > late_threshold_us;
    stale_events += was_available && !r.reference_available;
    was_available = r.reference_available;
    if (!first_scanning_s && r.log.mode == Mode::kScanning) first_scanning_s = r.log.t_s;
  }
  std::vector<double> perception_ms, camera_ms, waited_ms;
  int valid = 0;
  std::map<std::string, int> reasons;
  for (const auto& f : run.frames) {
    perception_ms.push_back(f.log.perception_ms);
    camera_ms.push_back(f.camera_ms);
    waited_ms.push_back(f.waited_ms);
    valid += f.log.valid;
    if (!f.log.valid) ++reasons[core::invalidReasonName(f.log.reason)];
  }

  nlohmann::json j;
  j["source"] = run.source;
  j["backend"] = run.backend;
  if (o.scenario) j["scenario"] = *o.scenario, j["seed"] = o.seed;
  const double dt = 1.0 / run.control_rate_hz;
  j["duration_s"] = run.cycles.empty() ? 0.0 : run.cycles.back().log.t_s + dt;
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
  j["frame_to_reference_ms"] = quantiles(latency_ms, {{"p50", 0.5}, {"p99", 0.99}});
  j["perception_ms"] = quantiles(perception_ms, {{"p50", 0.5}, {"p99", 0.99}});
  j["camera_ms"] = quantiles(camera_ms, {{"p50", 0.5}, {"p99", 0.99}});
  j["frame_wait_ms"] = quantiles(waited_ms, {{"p50", 0.5}, {"p99", 0.99}});
  j["frames"] = {{"captured", run.frames_captured},       {"processed", run.frames.size()},
                 {"dropped", run.frames_dropped},         {"valid", valid},
                 {"blacked_out", run.frames_blacked_out}, {"invalid_reasons", reasons}};
  j["control_period_us"] = quantiles(period_us, {{"p50", 0.5}, {"p99", 0.99}});
  j["missed_deadlines"] = missed;
  j["missed_deadline_threshold_us"] = late_threshold_us;
  j["cycles"] = run.cycles.size();
  j["log_dropped_cycles"] = run.log_dropped;
  j["cycle_compute_us"] = quantiles(compute_us, {{"p50", 0.5}, {"p99.9", 0.999}});
  j["buffer_read_ns"] = quantiles(read_ns, {{"p50", 0.5}, {"p99.9", 0.999}});
  j["stale_reference_events"] = stale_events;
  j["scanning_reached"] = first_scanning_s.has_value();
  j["first_scanning_s"] = system::jsonOrNull(first_scanning_s);

  const auto safety = system::safetyFigures(logs, dt, limits.max_torque_rate_Nm_per_s);
  j.update(system::safetyJson(safety, limits));

  nlohmann::json faults = nlohmann::json::array();
  for (const auto& w : o.faults.windows()) {
    const FaultOutcome f = faultOutcome(run, w);
    faults.push_back({{"kind", w.kind},
                      {"start_s", w.when.start_s},
                      {"end_s", w.when.end_s},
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

}  // namespace sonopath::live
