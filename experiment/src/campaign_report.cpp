#include "sonopath/experiment/campaign_report.hpp"

#include <algorithm>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "sonopath/core/quantile.hpp"

namespace sonopath::experiment {

namespace {

navigation::Mode modeNamed(const std::string& name) {
  for (auto m : {navigation::Mode::kWaiting, navigation::Mode::kRecovery, navigation::Mode::kScanning,
                 navigation::Mode::kHumanGuided})
    if (name == navigation::modeName(m)) return m;
  throw std::runtime_error("episode outcome: unknown mode \"" + name + "\"");
}

}  // namespace

std::vector<std::string> EpisodeOutcome::failures() const {
  std::vector<std::string> out;
  if (force_breaches > 0) out.emplace_back("force_breach");
  if (nan_torques > 0) out.emplace_back("nan_torque");
  if (torque_rate_violations > 0) out.emplace_back("torque_rate");
  if (estop != "none") out.emplace_back("estop");
  if (passivity_negative_cycles > 0) out.emplace_back("passivity");
  if (reachable && !completed) out.emplace_back("incomplete");
  return out;
}

EpisodeOutcome episodeOutcome(int index, const CampaignEpisode& e, const ClosedLoopRun& run,
                              const control::SafetyLimits& limits) {
  EpisodeOutcome o;
  o.index = index;
  o.seed = e.seed;
  o.events = e.events;
  o.reachable = e.patient_stays_reachable;
  o.wall_s = run.wall_s;
  const double dt = 1.0 / run.control_rate_hz;
  o.duration_s = run.cycles.empty() ? 0.0 : run.cycles.back().t_s + dt;
  const system::SafetyFigures safety = system::safetyFigures(run.cycles, dt, limits.max_torque_rate_Nm_per_s);
  o.max_contact_force_N = safety.max_contact_force_N;
  o.nan_torques = safety.nan_torques;
  o.torque_rate_violations = safety.torque_rate_violations;
  if (safety.stopped())
    o.estop = control::stopReasonName(safety.stop_reason), o.estop_at_s = safety.stop_at_s;
  long over = 0;
  for (const auto& c : run.cycles) {
    o.completed = o.completed || c.progress_complete;
    over = c.contact_force_N > limits.max_force_N && !c.stopped ? over + 1 : 0;
    if (over == limits.wrench_hold_cycles + 2) ++o.force_breaches;  // counted once per run
  }
  o.modes = system::modeIntervals(run.cycles);
  o.passivity_margin_J = run.passivity.marginJ();
  o.passivity_negative_cycles = run.passivity.negativeCycles();
  return o;
}

std::string toJson(const EpisodeOutcome& o) {
  nlohmann::json modes = nlohmann::json::array();
  for (const auto& m : o.modes) modes.push_back({m.start_s, m.end_s, navigation::modeName(m.mode)});
  const nlohmann::json j = {
      {"index", o.index},
      {"seed", o.seed},
      {"duration_s", o.duration_s},
      {"events", o.events},
      {"reachable", o.reachable},
      {"completed", o.completed},
      {"max_contact_force_N", o.max_contact_force_N},
      {"force_breaches", o.force_breaches},
      {"estop", o.estop},
      {"estop_at_s", o.estop_at_s ? nlohmann::json(*o.estop_at_s) : nlohmann::json(nullptr)},
      {"nan_torques", o.nan_torques},
      {"torque_rate_violations", o.torque_rate_violations},
      {"passivity_margin_J", o.passivity_margin_J},
      {"passivity_negative_cycles", o.passivity_negative_cycles},
      {"modes", modes},
      {"wall_s", o.wall_s}};
  return j.dump();
}

EpisodeOutcome episodeOutcomeFromJson(const std::string& text) {
  try {
    const auto j = nlohmann::json::parse(text);
    EpisodeOutcome o;
    o.index = j.at("index").get<int>();
    o.seed = j.at("seed").get<std::uint64_t>();
    o.duration_s = j.at("duration_s").get<double>();
    o.events = j.at("events").get<std::vector<std::string>>();
    o.reachable = j.at("reachable").get<bool>();
    o.completed = j.at("completed").get<bool>();
    o.max_contact_force_N = j.at("max_contact_force_N").get<double>();
    o.force_breaches = j.at("force_breaches").get<long>();
    o.estop = j.at("estop").get<std::string>();
    if (const auto& at = j.at("estop_at_s"); !at.is_null()) o.estop_at_s = at.get<double>();
    o.nan_torques = j.at("nan_torques").get<long>();
    o.torque_rate_violations = j.at("torque_rate_violations").get<long>();
    o.passivity_margin_J = j.at("passivity_margin_J").get<double>();
    o.passivity_negative_cycles = j.at("passivity_negative_cycles").get<long>();
    for (const auto& m : j.at("modes"))
      o.modes.push_back(
          {m.at(0).get<double>(), m.at(1).get<double>(), modeNamed(m.at(2).get<std::string>())});
    o.wall_s = j.at("wall_s").get<double>();
    return o;
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("episode outcome: ") + e.what());
  }
}

nlohmann::json campaignJson(std::vector<EpisodeOutcome> outcomes, std::uint64_t campaign_seed,
                            double duration_s, const CampaignTiming& timing) {
  std::sort(outcomes.begin(), outcomes.end(),
            [](const EpisodeOutcome& a, const EpisodeOutcome& b) { return a.index < b.index; });
  long breaches = 0, nan = 0, rate = 0;
  int reachable = 0, completed = 0, non_passive = 0;
  double margin = 0.0;
  std::map<std::string, int> estops, events;
  std::vector<double> forces;
  nlohmann::json failing = nlohmann::json::array(), episodes = nlohmann::json::array();
  for (const auto& o : outcomes) {
    breaches += o.force_breaches;
    nan += o.nan_torques;
    rate += o.torque_rate_violations;
    margin = std::min(margin, o.passivity_margin_J);
    non_passive += o.passivity_negative_cycles > 0;
    if (o.reachable) ++reachable, completed += o.completed;
    if (o.estop != "none") ++estops[o.estop];
    for (const auto& e : o.events) ++events[e];
    forces.push_back(o.max_contact_force_N);
    const auto why = o.failures();
    if (!why.empty()) {
      std::ostringstream replay;
      replay << "sonopath simulate --episode-seed " << o.seed << " --duration " << duration_s << " --out DIR";
      failing.push_back({{"index", o.index},
                         {"seed", o.seed},
                         {"why", why},
                         {"events", o.events},
                         {"replay", replay.str()}});
    }
    nlohmann::json ep = nlohmann::json::parse(toJson(o));
    ep.erase("wall_s");
    episodes.push_back(ep);
  }
  nlohmann::json j;
  j["episodes"] = static_cast<int>(outcomes.size());
  j["seed"] = campaign_seed;
  j["episode_duration_s"] = duration_s;
  j["force_breaches"] = breaches;
  j["estops"] = estops.empty() ? nlohmann::json::object() : nlohmann::json(estops);
  j["nan_torques"] = nan;
  j["torque_rate_violations"] = rate;
  j["passivity"] = {{"margin_J", margin}, {"episodes_negative", non_passive}};
  j["reachable_episodes"] = reachable;
  j["completed_episodes"] = completed;
  j["completion_rate"] = reachable ? static_cast<double>(completed) / reachable : 0.0;
  j["max_contact_force_N"] = {{"p50", core::quantile(forces, 0.5)},
                              {"p99", core::quantile(forces, 0.99)},
                              {"max", core::quantile(forces, 1.0)}};
  j["events_drawn"] = events;
  j["failing_episodes"] = failing;
  j["per_episode"] = episodes;
  double episode_wall = 0.0;
  for (const auto& o : outcomes) episode_wall += o.wall_s;
  j["timing"] = {
      {"wall_s", timing.wall_s},
      {"ranks", timing.ranks},
      {"threads_per_rank", timing.threads},
      {"episode_wall_s_sum", episode_wall},
      {"simulated_s_per_wall_s",
       timing.wall_s > 0 ? static_cast<double>(outcomes.size()) * duration_s / timing.wall_s : 0.0}};
  return j;
}

}  // namespace sonopath::experiment
