#pragma once
// The cycles a run's timeline is drawn from, in fixed memory: every cycle while they fit, then every second,
// fourth, … (each time the store fills, every other sample is dropped and the stride doubles). A run up to
// `capacity` cycles keeps all of them; a longer one keeps between capacity/2 and capacity, evenly spaced —
// far more than a picture's width, though a mode shorter than the stride may fall between two samples.

#include <cstddef>
#include <vector>

#include "sonopath/system/cycle_log.hpp"

namespace sonopath::live {

class TimelineSamples {
 public:
  explicit TimelineSamples(std::size_t capacity);  // ≥ 2; reserved here
  void add(const system::CycleLog& c);
  const std::vector<system::CycleLog>& samples() const { return samples_; }
  std::size_t stride() const { return stride_; }

 private:
  std::vector<system::CycleLog> samples_;
  std::size_t capacity_, stride_ = 1, seen_ = 0;
};

}  // namespace sonopath::live
