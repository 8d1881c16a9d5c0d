#pragma once
// Counts heap allocations made by the calling thread while a CountAllocations scope is alive. Linking
// sonopath_instrumentation interposes malloc and friends for the whole binary (tests, benchmarks, the CLI's
// bench command); never link it into a library.

#include <cstdint>

namespace sonopath::instrumentation {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  std::int64_t count() const;  // allocations since construction
};

}  // namespace sonopath::instrumentation
