#include "sonopath/experiment/closed_loop_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/core/error.hpp"
#include "sonopath/core/quantile.hpp"

namespace sonopath::experiment {

namespace {

using navigation::Mode;

// Settled scanning: at least this long into a scanning interval (the figures the paper quotes are of steady
// scanning, not of the switch into it).
constexpr double kSettle_s = 1.0;
// A contact loss: out of contact this long after having been in it; re-established once in contact this long.
constexpr double kLost_s = 0.3, kRecontact_s = 0.5;

// Within a scripted contact disturbance, or the second after it.
bool contactDisturbance(const sim::ClosedLoopScenario& s, double t) {
  constexpr double kAfter_s = 1.0;
  const auto in = [t](double a, double b) { return t >= a && t < b + kAfter_s; };
  for (const auto& p : s.pushes)
    if (in(p.when.start_s, p.when.end_s)) return true;
  for (const auto& g : s.grabs)
    if (in(g.approach_s, g.gone_s)) return true;
  for (const auto& d : s.dodges)
    if (in(d.when.start_s, d.when.end_s)) return true;
  for (const auto& n : s.sneezes)
    if (in(n.at_s, n.end_s())) return true;
  return false;
}

// The energy tank over a run (energy_tank.hpp): its range, what it paid for stiffer springs, what the loop's
// observed losses refilled (net of its gains), the most it lost over any interval (the tank the run needed),
// and how many cycles it held the stiffness back.
nlohmann::json tankFigures(const std::vector<system::CycleLog>& cs, bool enabled, double dt) {
  double lo = cs.empty() ? 0.0 : cs.front().tank_J, hi = lo, paid = 0.0, refilled = 0.0, drawdown = 0.0;
  long limited = 0;
  for (const auto& c : cs) {
    lo = std::min(lo, c.tank_J), hi = std::max(hi, c.tank_J);
    drawdown = std::max(drawdown, hi - c.tank_J);
    paid += std::max(0.0, c.tank_injected_W) * dt;
    refilled += c.tank_dissipated_W * dt;
    limited += (c.flags & control::kTankLimited) != 0;
  }
  return {{"enabled", enabled},         {"min_J", lo},    {"max_J", hi},
          {"max_drawdown_J", drawdown}, {"paid_J", paid}, {"refilled_J", refilled},
          {"limited_cycles", limited}};
}

}  // namespace

namespace {

// Scanning, as the paper quotes it (its 14–34 s and 122–146 s): settled, and away from the contact
// disturbances (pushes, grabs, dodges, sneezes) that are meant to upset it; head turns, tilts and sway stay
// in. The same figures over every scanning cycle are under "all".
// The F/T bias estimate against the sensor's true force bias, over the run.
nlohmann::json wrenchBiasFigures(const std::vector<system::CycleLog>& cs, bool estimated) {
  double max_error = 0.0, max_true = 0.0, final_error = 0.0;
  for (const auto& c : cs) {
    final_error = (c.wrench_bias.head<3>() - c.force_bias_true_N).norm();
    max_error = std::max(max_error, final_error);
    max_true = std::max(max_true, c.force_bias_true_N.norm());
  }
  return {{"estimated", estimated},
          {"max_error_N", max_error},
          {"final_error_N", final_error},
          {"max_true_N", max_true}};
}

nlohmann::json scanningFigures(const std::vector<system::CycleLog>& cs,
                               const sim::ClosedLoopScenario& scenario, double dt) {
  struct Stats {
    long n = 0;
    double fz_sum = 0.0, max_af = 0.0, max_err = 0.0;
    void add(const system::CycleLog& c) {
      ++n;
      fz_sum += c.fz_N;
      max_af = std::max(max_af, c.a_f);
      max_err = std::max(max_err, c.error.head<3>().norm());
    }
    nlohmann::json json(double dt) const {
      return {{"seconds", n * dt},
              {"mean_fz_N", n ? fz_sum / n : 0.0},
              {"max_af", max_af},
              {"max_err_m", max_err}};
    }
  } steady, all;
  std::optional<double> since;  // the start of this scanning interval
  for (const auto& c : cs) {
    if (c.mode != Mode::kScanning) {
      since.reset();
      continue;
    }
    if (!since) since = c.t_s;
    all.add(c);
    if (c.t_s - *since >= kSettle_s && !contactDisturbance(scenario, c.t_s)) steady.add(c);
  }
  nlohmann::json j = steady.json(dt);
  j["all"] = all.json(dt);
  return j;
}

// Human-guided: per grab, the time from the grab to K_d,x < 5 % of K_g (0 when the approaching hand had
// already softened the arm; null if it never did), and how far the probe lags the hand.
nlohmann::json guidedFigures(const std::vector<system::CycleLog>& cs, const sim::ClosedLoopScenario& scenario,
                             double duration_s, double k_g) {
  nlohmann::json grabs = nlohmann::json::array();
  double worst_latency_ms = 0.0, worst_gap = 0.0;
  bool every_grab_softened = true;
  for (const auto& g : scenario.grabs) {
    if (g.grab_s >= duration_s) continue;
    std::optional<double> soft_at;
    double gap = 0.0;
    for (const auto& c : cs) {
      if (c.t_s >= g.grab_s - 1.0 && c.t_s < g.grab_s && c.stiffness[0] >= 0.05 * k_g) soft_at.reset();
      if (c.t_s < g.grab_s - 1.0 || c.t_s >= g.release_s) continue;
      if (!soft_at && c.stiffness[0] < 0.05 * k_g) soft_at = std::max(c.t_s, g.grab_s);
      if (c.t_s >= g.grab_s + 0.5) gap = std::max(gap, c.grip_gap_m);  // after the first pull
    }
    nlohmann::json latency_ms = nullptr;
    if (soft_at) {
      latency_ms = 1e3 * (*soft_at - g.grab_s);
      worst_latency_ms = std::max(worst_latency_ms, latency_ms.get<double>());
    } else {
      every_grab_softened = false;
    }
    grabs.push_back({{"grab_s", g.grab_s},
                     {"release_s", g.release_s},
                     {"latency_ms", latency_ms},
                     {"max_hand_to_probe_m", gap}});
    worst_gap = std::max(worst_gap, gap);
  }
  return {{"events", grabs},
          {"latency_ms", every_grab_softened ? nlohmann::json(worst_latency_ms) : nlohmann::json(nullptr)},
          {"max_hand_to_probe_m", worst_gap}};
}

// Contact losses (out of contact kLost_s after having been in it) and the recoveries that follow them: the
// first recovery cycle (null when scanning itself found the skin again, a brief loss) and the recontact (in
// contact again for kRecontact_s; null when it never came, which ends the list).
nlohmann::json contactLosses(const std::vector<system::CycleLog>& cs) {
  nlohmann::json losses = nlohmann::json::array();
  bool had_contact = false, out = false;
  double out_since = 0.0;
  std::size_t out_index = 0;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    if (c.touching) {
      had_contact = true;
      out = false;
      continue;
    }
    if (!had_contact) continue;
    if (!out) out = true, out_since = c.t_s, out_index = i;
    if (c.t_s - out_since < kLost_s) continue;
    std::optional<double> recovery_at, recontact_at, in_since;
    std::size_t k = out_index;
    for (; k < cs.size(); ++k) {
      if (!recovery_at && cs[k].mode == Mode::kRecovery) recovery_at = cs[k].t_s;
      if (!cs[k].touching) {
        in_since.reset();
        continue;
      }
      if (!in_since) in_since = cs[k].t_s;
      if (cs[k].t_s - *in_since >= kRecontact_s) {
        recontact_at = in_since;
        break;
      }
    }
    losses.push_back(
        {{"lost_at_s", out_since},
         {"recovery_at_s", system::jsonOrNull(recovery_at)},
         {"recontact_at_s", system::jsonOrNull(recontact_at)},
         {"recontact_s", recontact_at ? nlohmann::json(*recontact_at - out_since) : nlohmann::json(nullptr)},
         {"recovered", recontact_at.has_value()}});
    if (!recontact_at) break;
    i = k;
    out = false;
  }
  return losses;
}

// Perception in the loop: the probe's skin point against the true scan line at camera frames while scanning
// in contact, and the frames' validity and time.
nlohmann::json perceptionFigures(const std::vector<system::FrameLog>& frames) {
  std::vector<double> surface, perception_ms;
  std::map<std::string, int> reasons;
  int valid = 0;
  for (const auto& f : frames) {
    if (f.surface_err_m) surface.push_back(1e3 * *f.surface_err_m);
    perception_ms.push_back(f.perception_ms);
    valid += f.valid;
    // A frame still in perception when the run ended has no result, hence no reason.
    if (!f.valid)
      ++reasons[f.reason == core::InvalidReason::kNone ? "not_processed" : core::invalidReasonName(f.reason)];
  }
  return {{"scan_surface_err_mm",
           {{"median", core::quantile(surface, 0.5)},
            {"p95", core::quantile(surface, 0.95)},
            {"max", surface.empty() ? 0.0 : *std::max_element(surface.begin(), surface.end())},
            {"frames", surface.size()}}},
          {"perception",
           {{"frames", frames.size()},
            {"valid_frames", valid},
            {"median_ms", core::quantile(perception_ms, 0.5)},
            {"invalid_reasons", reasons}}}};
}

}  // namespace

nlohmann::json passivityJson(const control::PassivityMonitor& m) {
  nlohmann::json first = nullptr;
  if (m.firstNegativeS()) first = *m.firstNegativeS();
  return {{"margin_J", m.marginJ()},
          {"max_rise_J", m.maxRiseJ()},
          {"negative_cycles", m.negativeCycles()},
          {"first_negative_s", first},
          {"tolerance_J", m.toleranceJ()}};
}

nlohmann::json summaryJson(const ClosedLoopRun& run, const ClosedLoopOptions& o,
                           const control::ControllerParams& control) {
  const auto& cs = run.cycles;
  const double dt = 1.0 / run.control_rate_hz;
  const double duration = cs.empty() ? 0.0 : cs.back().t_s + dt;
  nlohmann::json j;
  j["scenario"] = o.scenario.name;
  j["seed"] = o.seed;
  j["duration_s"] = duration;
  j["wall_s"] = run.wall_s;
  j["realtime_factor"] = run.wall_s > 0 ? duration / run.wall_s : 0.0;
  j["scanning"] = scanningFigures(cs, o.scenario, dt);
  j["guided"] = guidedFigures(cs, o.scenario, duration, control.max_stiffness[0]);
  j["contact_losses"] = contactLosses(cs);
  const auto intervals = system::modeIntervals(cs);
  j["recoveries"] = std::count_if(intervals.begin(), intervals.end(),
                                  [](const system::ModeInterval& m) { return m.mode == Mode::kRecovery; });
  j.update(system::safetyJson(system::safetyFigures(cs, dt, control.safety.max_torque_rate_Nm_per_s),
                              control.safety));
  j["tank"] = tankFigures(cs, control.energy_tank.enabled, dt);
  j["passivity_violation_J"] = cs.empty() ? 0.0 : cs.back().tank_deficit_J;
  j["passivity"] = passivityJson(run.passivity);
  j["wrench_bias"] = wrenchBiasFigures(cs, control.wrench_bias.enabled);

  double progress = 0.0;
  bool complete = false;
  for (const auto& c : cs) progress = std::max(progress, c.t_p_s), complete = complete || c.progress_complete;
  j["progress_complete"] = complete;
  j["progress_max_s"] = progress;

  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : intervals) modes.push_back({m.start_s, m.end_s + dt, navigation::modeName(m.mode)});
  j["mode_intervals"] = modes;
  j.update(perceptionFigures(run.frames));
  return j;
}

}  // namespace sonopath::experiment
