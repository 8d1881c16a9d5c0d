#pragma once
// What `sonopath simulate` writes from a run: log.csv (every control cycle) and summary.json (the figures of
// issue 5, defined in docs/simulation.md).

#include <string>
#include <vector>

#include "sonopath/sim/closed_loop.hpp"

namespace sonopath::sim {

struct ModeInterval {
  double start_s = 0, end_s = 0;
  navigation::Mode mode = navigation::Mode::Waiting;
};
std::vector<ModeInterval> modeIntervals(const std::vector<CycleLog>& cycles);

// `max_stiffness_N_per_m`: K_g's translational entry (guided latency: until k_d1 < 5 % of it);
// `force_limit_N`: the controller's safety limit.
std::string summaryJson(const ClosedLoopRun& run, const ClosedLoopOptions& options,
                        double max_stiffness_N_per_m, double force_limit_N);
void writeCycleCsv(const std::string& path, const std::vector<CycleLog>& cycles);  // throws on I/O failure
// frames.csv: every camera frame — capture time, valid, perception time, surface error, reason.
void writeFrameCsv(const std::string& path, const std::vector<FrameLog>& frames);

}  // namespace sonopath::sim
