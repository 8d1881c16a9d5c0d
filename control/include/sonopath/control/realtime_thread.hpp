#pragma once
// Asks for what a 1 kHz control thread wants from Linux: the process's memory locked (no page fault on the
// real-time path), SCHED_FIFO at `priority`, and the thread pinned to one core. Each is best effort: what was
// refused is said in `warning`, once, and the thread runs as it is.

#include <string>

namespace sonopath::control {

struct RealtimeGrant {
  bool memory_locked = false;
  bool fifo = false;    // SCHED_FIFO granted
  bool pinned = false;  // pinned to `cpu`
  int cpu = -1;
  std::string warning;  // empty when everything was granted
};

// For the calling thread; `cpu` < 0 pins to the last core. With `lock_memory` false (sanitizer builds, whose
// shadow memory must not be locked) the memory is left alone.
RealtimeGrant makeCurrentThreadRealtime(int priority, int cpu, bool lock_memory);

}  // namespace sonopath::control
