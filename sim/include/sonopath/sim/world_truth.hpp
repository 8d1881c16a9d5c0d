#pragma once
// What only the simulator knows, written beside a control cycle's log line: the probe's true contact and the
// doctor's grip.

#include "sonopath/sim/scan_world.hpp"
#include "sonopath/system/cycle_log.hpp"

namespace sonopath::sim {

void addTruth(system::CycleLog& log, const ScanWorld& world, const ProbeDisturbance& disturbance);

}  // namespace sonopath::sim
