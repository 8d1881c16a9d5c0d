#include "sonopath/sim/closed_loop_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/core/error.hpp"

namespace sonopath::sim {

namespace {

using navigation::Mode;

// Settled scanning: at least this long into a scanning interval (the figures the paper quotes are of steady
// scanning, not of the switch into it).
constexpr double kSettle_s = 1.0;
// A contact loss: out of contact this long after having been in it; re-established once in contact this long.
constexpr double kLost_s = 0.3, kRecontact_s = 0.5;

// Within a scripted contact disturbance, or the second after it.
bool contactDisturbance(const ClosedLoopScenario& s, double t) {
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

// The energy tank over a run (energy_tank.hpp): its range, what it paid and was refilled with, the most it
// lost over any interval (the tank the run needed), and how many cycles it held the stiffness back.
nlohmann::json tankFigures(const std::vector<CycleLog>& cs, bool enabled, double dt) {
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

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<ModeInterval> modeIntervals(const std::vector<CycleLog>& cycles) {
  std::vector<ModeInterval> out;
  for (const auto& c : cycles) {
    if (out.empty() || out.back().mode != c.mode) out.push_back({c.t_s, c.t_s, c.mode});
    out.back().end_s = c.t_s;
  }
  return out;
}

SafetyFigures safetyFigures(const std::vector<CycleLog>& cs, double dt, double max_torque_rate_Nm_per_s) {
  SafetyFigures f;
  for (std::size_t i = 0; i < cs.size(); ++i) {
    const auto& c = cs[i];
    f.max_contact_force_N = std::max(f.max_contact_force_N, c.contact_force_N);
    f.max_fz_N = std::max(f.max_fz_N, c.fz_N);
    if (!c.tau_Nm.allFinite()) ++f.nan_torques;
    if (i > 0 &&
        ((c.tau_Nm - cs[i - 1].tau_Nm).cwiseAbs().array() > max_torque_rate_Nm_per_s * dt + 1e-9).any())
      ++f.torque_rate_violations;
    f.torque_rate_limited_cycles += (c.flags & control::kTorqueRateLimited) != 0;
    f.torque_limited_cycles += (c.flags & control::kTorqueLimited) != 0;
    if (c.stopped && !f.stopped()) f.stop_reason = c.stop_reason, f.stop_at_s = c.t_s;
  }
  return f;
}

nlohmann::json jsonOrNull(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json safetyJson(const SafetyFigures& safety, const control::SafetyLimits& limits) {
  return {{"max_contact_force_N", safety.max_contact_force_N},
          {"max_fz_N", safety.max_fz_N},
          {"safety_force_limit_N", limits.max_force_N},
          {"estop",
           {{"stopped", safety.stopped()},
            {"reason", control::stopReasonName(safety.stop_reason)},
            {"at_s", jsonOrNull(safety.stop_at_s)}}},
          {"torque_rate_violations", safety.torque_rate_violations},
          {"torque_rate_limited_cycles", safety.torque_rate_limited_cycles},
          {"torque_limited_cycles", safety.torque_limited_cycles},
          {"nan_torques", safety.nan_torques}};
}

namespace {

// Scanning, as the paper quotes it (its 14–34 s and 122–146 s): settled, and away from the contact
// disturbances (pushes, grabs, dodges, sneezes) that are meant to upset it; head turns, tilts and sway stay
// in. The same figures over every scanning cycle are under "all".
nlohmann::json scanningFigures(const std::vector<CycleLog>& cs, const ClosedLoopScenario& scenario,
                               double dt) {
  struct Stats {
    long n = 0;
    double fz_sum = 0.0, max_af = 0.0, max_err = 0.0;
    void add(const CycleLog& c) {
      ++n;
      fz_sum += c.fz_N;
      max_af = std::max(max_af, c.a_f);
      max_err = std::max(max_err, c.err_m);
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
    if (c.mode != Mode::Scanning) {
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

// Human-guided: per grab, the time from the grab to k_d1 < 5 % of K_g (0 when the approaching hand had
// already softened the arm; null if it never did), and how far the probe lags the hand.
nlohmann::json guidedFigures(const std::vector<CycleLog>& cs, const ClosedLoopScenario& scenario,
                             double duration_s, double k_g) {
  nlohmann::json grabs = nlohmann::json::array();
  double worst_latency_ms = 0.0, worst_gap = 0.0;
  bool every_grab_softened = true;
  for (const auto& g : scenario.grabs) {
    if (g.grab_s >= duration_s) continue;
    std::optional<double> soft_at;
    double gap = 0.0;
    for (const auto& c : cs) {
      if (c.t_s >= g.grab_s - 1.0 && c.t_s < g.grab_s && c.k_d1 >= 0.05 * k_g) soft_at.reset();
      if (c.t_s < g.grab_s - 1.0 || c.t_s >= g.release_s) continue;
      if (!soft_at && c.k_d1 < 0.05 * k_g) soft_at = std::max(c.t_s, g.grab_s);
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
nlohmann::json contactLosses(const std::vector<CycleLog>& cs) {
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
      if (!recovery_at && cs[k].mode == Mode::Recovery) recovery_at = cs[k].t_s;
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
         {"recovery_at_s", jsonOrNull(recovery_at)},
         {"recontact_at_s", jsonOrNull(recontact_at)},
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
nlohmann::json perceptionFigures(const std::vector<FrameLog>& frames) {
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
           {{"median", quantile(surface, 0.5)},
            {"p95", quantile(surface, 0.95)},
            {"max", surface.empty() ? 0.0 : *std::max_element(surface.begin(), surface.end())},
            {"frames", surface.size()}}},
          {"perception",
           {{"frames", frames.size()},
            {"valid_frames", valid},
            {"median_ms", quantile(perception_ms, 0.5)},
            {"invalid_reasons", reasons}}}};
}

}  // namespace

std::string summaryJson(const ClosedLoopRun& run, const ClosedLoopOptions& o,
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
  const auto intervals = modeIntervals(cs);
  j["recoveries"] = std::count_if(intervals.begin(), intervals.end(),
                                  [](const ModeInterval& m) { return m.mode == Mode::Recovery; });
  j.update(safetyJson(safetyFigures(cs, dt, control.safety.max_torque_rate_Nm_per_s), control.safety));
  j["tank"] = tankFigures(cs, control.energy_tank.enabled, dt);
  j["passivity_violation_J"] = cs.empty() ? 0.0 : cs.back().tank_deficit_J;

  double progress = 0.0;
  bool complete = false;
  for (const auto& c : cs) progress = std::max(progress, c.t_p_s), complete = complete || c.progress_complete;
  j["progress_complete"] = complete;
  j["progress_max_s"] = progress;

  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : intervals) modes.push_back({m.start_s, m.end_s + dt, navigation::modeName(m.mode)});
  j["mode_intervals"] = modes;
  j.update(perceptionFigures(run.frames));
  return j.dump(2);
}

namespace {

using File = std::unique_ptr<FILE, int (*)(FILE*)>;

// A full disk shows only when the buffer is flushed: the close is checked too.
void closeChecked(File f, const std::string& path) {
  FILE* raw = f.release();
  const bool failed = std::ferror(raw) != 0;
  if (std::fclose(raw) != 0 || failed) throw InputError(path + ": cannot write (a write failed)");
}

}  // namespace

void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles) {
  File f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw InputError(path + ": cannot write");
  std::fputs(
      "t_s,mode,a_h,a_p,a_f,k_d1_N_per_m,err_m,rot_err_rad,w_d_rad_per_s,xd_x_m,xd_y_m,xd_z_m,x_x_m,x_y_m,x_"
      "z_m,fz_N",
      f.get());
  for (int i = 1; i <= 7; ++i) std::fprintf(f.get(), ",tau%d_Nm", i);
  for (int i = 1; i <= 7; ++i) std::fprintf(f.get(), ",q%d_rad", i);
  std::fputs(
      ",t_p_s,touching,contact_force_N,grabbed,stopped,flags,tank_J,tank_injected_W,tank_dissipated_W,"
      "tank_deficit_J\n",
      f.get());
  for (const auto& c : cycles) {
    std::fprintf(f.get(), "%.3f,%s,%.4f,%.4f,%.4f,%.2f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.3f",
                 c.t_s, navigation::modeName(c.mode), c.a_h, c.a_p, c.a_f, c.k_d1, c.err_m, c.rot_err_rad,
                 c.w_d_rad_s, c.x_d.x(), c.x_d.y(), c.x_d.z(), c.x.x(), c.x.y(), c.x.z(), c.fz_N);
    for (int i = 0; i < 7; ++i) std::fprintf(f.get(), ",%.4f", c.tau_Nm[i]);
    for (int i = 0; i < 7; ++i) std::fprintf(f.get(), ",%.5f", c.q[i]);
    std::fprintf(f.get(), ",%.3f,%d,%.3f,%d,%d,%u,%.5f,%.5f,%.5f,%.5f\n", c.t_p_s, c.touching,
                 c.contact_force_N, c.grabbed, c.stopped, static_cast<unsigned>(c.flags), c.tank_J,
                 c.tank_injected_W, c.tank_dissipated_W, c.tank_deficit_J);
  }
  closeChecked(std::move(f), path);
}

void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames) {
  File f(std::fopen(path.c_str(), "w"), &std::fclose);
  if (!f) throw InputError(path + ": cannot write");
  std::fputs(
      "capture_s,valid,perception_ms,surface_err_mm,reason,origin_sigma_mm,azimuth_sigma_deg,from_surface,"
      "origin_err_mm,azimuth_err_deg\n",
      f.get());
  const auto scaled = [](const std::optional<double>& v, double k) { return v ? k * *v : -1.0; };  // −1: none
  for (const auto& fr : frames)
    std::fprintf(f.get(), "%.3f,%d,%.2f,%.2f,\"%s\",%.2f,%.2f,%d,%.2f,%.2f\n", fr.capture_s, fr.valid,
                 fr.perception_ms, scaled(fr.surface_err_m, 1e3), core::invalidReasonName(fr.reason),
                 scaled(fr.origin_sigma_m, 1e3), scaled(fr.azimuth_sigma_rad, 180.0 / M_PI), fr.from_surface,
                 scaled(fr.origin_err_m, 1e3), scaled(fr.azimuth_err_rad, 180.0 / M_PI));
  closeChecked(std::move(f), path);
}

}  // namespace sonopath::sim
