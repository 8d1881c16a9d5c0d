#pragma once
// The fault campaign's figures (docs/campaign.md): what each episode did, and campaign.json over all of them.
// An episode's outcome travels between processes as JSON (the MPI ranks send theirs to rank 0), so a merged
// campaign is the same whichever process ran which episode.

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sonopath/control/controller_params.hpp"
#include "sonopath/experiment/campaign_episode.hpp"
#include "sonopath/experiment/closed_loop.hpp"
#include "sonopath/experiment/closed_loop_report.hpp"
#include "sonopath/system/run_figures.hpp"

namespace sonopath::experiment {

struct EpisodeOutcome {
  int index = 0;
  std::uint64_t seed = 0;
  double duration_s = 0;
  std::vector<std::string> events;
  bool reachable = true;   // the patient stayed within the arm's reach
  bool completed = false;  // the scan's progress reached its end
  double max_contact_force_N = 0;
  // Runs of cycles in which the true contact force stayed above the safety limit, the arm not stopped, for
  // longer than the WrenchGuard may hold a sample (hold + 1 cycles): a limit the safety layer missed.
  long force_breaches = 0;
  std::string estop = "none";        // the stop's reason (control_output.hpp), "none" without one
  std::optional<double> estop_at_s;  // when it stopped, if it did
  long nan_torques = 0, torque_rate_violations = 0;
  // The energy balance outside the ledger (control/passivity_monitor.hpp): its margin, and the cycles below
  // −tolerance.
  double passivity_margin_J = 0;
  long passivity_negative_cycles = 0;
  std::vector<system::ModeInterval> modes;
  double wall_s = 0;  // timing only: never compared

  // Why it failed; empty when it did not: "force_breach", "nan_torque", "torque_rate", "estop",
  // "passivity" (a negative margin), "incomplete" (reachable and not completed).
  std::vector<std::string> failures() const;
};

// `limits`: the controller's safety limits in the run (force, the wrench guard's hold, torque rate).
EpisodeOutcome episodeOutcome(int index, const CampaignEpisode& episode, const ClosedLoopRun& run,
                              const control::SafetyLimits& limits);
std::string toJson(const EpisodeOutcome& outcome);
EpisodeOutcome episodeOutcomeFromJson(const std::string& json);  // throws std::runtime_error

struct CampaignTiming {
  double wall_s = 0;
  int ranks = 1, threads = 1;
};

// campaign.json: the figures over `outcomes` (in any order: sorted by index here) and, under "timing", how
// it ran. Everything but "timing" depends on the seeds alone.
nlohmann::json campaignJson(std::vector<EpisodeOutcome> outcomes, std::uint64_t campaign_seed,
                            double duration_s, const CampaignTiming& timing);

}  // namespace sonopath::experiment
