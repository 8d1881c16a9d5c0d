#pragma once
// The simulate command's snapshots.png: the scene at the scenario's moments, side by side, each labelled with
// its time and mode (like the paper's task2_snapshots).

#include <string>
#include <vector>

#include "sonopath/experiment/closed_loop.hpp"

namespace sonopath::apps {

// Nothing is written when there are no snapshots (a run shorter than the scenario's first).
void drawSnapshots(const std::string& path, const std::vector<experiment::Snapshot>& snapshots);

}  // namespace sonopath::apps
