#pragma once
// Where a run knows the world's truth (the simulator), it adds it to each cycle's log line on the control
// thread; a real robot has none.

#include "sonopath/system/cycle_log.hpp"

namespace sonopath::system {

class TruthAnnotator {
 public:
  virtual ~TruthAnnotator() = default;
  // On the 1 kHz thread, after the cycle: must not block, lock, allocate or throw.
  virtual void annotate(CycleLog& log) const noexcept = 0;
};

}  // namespace sonopath::system
