#pragma once
// Counts heap allocations made by the calling thread while a CountAllocations scope is alive. Linking
// allocation_counter.cpp into a test binary interposes malloc and friends for the whole binary.

#include <cstdint>

namespace sonopath::testsupport {

class CountAllocations {
 public:
  CountAllocations();
  ~CountAllocations();
  CountAllocations(const CountAllocations&) = delete;
  CountAllocations& operator=(const CountAllocations&) = delete;

  std::int64_t count() const;  // allocations since construction
};

}  // namespace sonopath::testsupport
