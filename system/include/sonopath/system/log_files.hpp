#pragma once
// A run's two CSV files, written the same by `simulate` and `live` (docs/simulation.md lists the columns).

#include <string>
#include <vector>

#include "sonopath/system/cycle_log.hpp"
#include "sonopath/system/frame_log.hpp"

namespace sonopath::system {

// log.csv: every control cycle. Throws InputError naming the path when a write fails.
void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles);  // throws on I/O failure
// frames.csv: every camera frame — capture time, valid, perception time, surface error, reason.
void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames);

}  // namespace sonopath::system
