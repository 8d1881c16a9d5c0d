#pragma once
// The figure fig_task2_result of the paper from a closed-loop run: seven panels over time (a_h, a_p, a_f,
// k_d1, ‖x̃‖, x_d, ᴱf_z) and the energy tank's level, the background coloured by mode (green waiting, yellow
// recovery, red scanning, blue human-guided). Drawn with PLplot's cairo PNG driver.

#include <string>
#include <vector>

#include "sonopath/system/cycle_log.hpp"

namespace sonopath::apps {

void drawTimeline(const std::string& path, const std::vector<system::CycleLog>& cycles,
                  double max_stiffness_N_per_m, const std::string& title);

}  // namespace sonopath::apps
