#pragma once
// One randomized episode of the fault campaign (`sonopath campaign`): a scan of a restless patient with what
// the clinic and the sensors throw at it, drawn from the episode's own seed alone, so that any episode
// replays exactly (`sonopath simulate --episode-seed S`). The families and their ranges are in
// docs/campaign.md.

#include <cstdint>
#include <string>
#include <vector>

#include "sonopath/experiment/closed_loop.hpp"
#include "sonopath/sim/closed_loop_scenario.hpp"
#include "sonopath/system/sensor_faults.hpp"

namespace sonopath::experiment {

struct CampaignEpisode {
  std::uint64_t seed = 0;
  sim::ClosedLoopScenario scenario;     // the people: motion, pushes, sneezes, dodges, grabs, leaving
  system::SensorFaults faults;          // the sensors and perception
  bool patient_stays_reachable = true;  // false: the patient moves out of the arm's reach and stays there
  double events_end_s = 0;              // when the last event is over (a drift's growth included)
  std::vector<std::string> events;  // the families drawn, in a fixed order (e.g. "push", "camera_blackout")
};

// The longest an episode runs: the approach, the 30-s scan and room for the disturbances to cost time. It
// ends earlier once the scan is complete and every event is over (episodeOptions).
inline constexpr double kEpisodeDuration_s = 90.0;

// Episode i's seed in the campaign seeded `campaign_seed` (SplitMix64 of both: independent streams).
std::uint64_t episodeSeed(std::uint64_t campaign_seed, int index);
CampaignEpisode drawEpisode(std::uint64_t episode_seed);
// `base` (config, world, calibration) running `episode` for at most `duration_s`: its people, faults and
// seed, ending 2 s after its last event once the scan is complete. What `campaign` runs and `simulate
// --episode-seed` replays.
ClosedLoopOptions episodeOptions(const ClosedLoopOptions& base, const CampaignEpisode& episode,
                                 double duration_s);

}  // namespace sonopath::experiment
