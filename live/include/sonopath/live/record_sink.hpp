#pragma once
// Where a live run's records go while it runs, instead of LiveRun's vectors: a run of hours then keeps its
// memory flat (a CycleLog is ≈ 0.7 kB; an hour at 1 kHz is 3.6 M of them). cycle() is called on the thread
// that drains the control ring, frame() on perception's, never on the 1 kHz thread; what either throws ends
// the run and is rethrown by runLive.

#include "sonopath/core/scan_trajectory.hpp"
#include "sonopath/live/live_controller.hpp"

namespace sonopath::live {

struct LiveFrame;

class RecordSink {
 public:
  virtual ~RecordSink() = default;
  virtual void cycle(const LiveCycleRecord& r) = 0;
  virtual void frame(const LiveFrame& f, const core::ScanTrajectory& trajectory) = 0;
};

}  // namespace sonopath::live
