#include "sonopath/control/realtime_thread.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstring>

namespace sonopath::control {

RealtimeGrant makeCurrentThreadRealtime(int priority, int cpu, bool lock_memory) {
  RealtimeGrant g;
  std::string refused;
  const auto note = [&](const std::string& what, int err) {
    refused += (refused.empty() ? "" : "; ") + what + " (" + std::strerror(err) + ")";
  };
  if (lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0)
      g.memory_locked = true;
    else
      note("mlockall", errno);
  }
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); err == 0)
    g.fifo = true;
  else
    note("SCHED_FIFO priority " + std::to_string(priority), err);
  const long cores = sysconf(_SC_NPROCESSORS_ONLN);
  g.cpu = cpu >= 0 ? cpu : static_cast<int>(cores > 0 ? cores - 1 : 0);
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(g.cpu, &set);
  if (const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set); err == 0)
    g.pinned = true;
  else
    note("pinning to core " + std::to_string(g.cpu), err);
  if (!refused.empty())
    g.warning = "not real-time: refused " + refused + "; the control thread runs best effort";
  return g;
}

}  // namespace sonopath::control
