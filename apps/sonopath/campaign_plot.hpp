#pragma once
// campaign.png: one row per episode over time, coloured by mode (mode_colours.hpp); a failing episode is
// marked at its left (red) with an x where its arm stopped, if it did.

#include <string>
#include <vector>

#include "sonopath/experiment/campaign_report.hpp"

namespace sonopath::apps {

void drawCampaign(const std::string& path, const std::vector<experiment::EpisodeOutcome>& outcomes,
                  double duration_s, const std::string& title);

}  // namespace sonopath::apps
