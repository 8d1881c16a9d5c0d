#include "sonopath/live/timeline_samples.hpp"

#include <stdexcept>

namespace sonopath::live {

TimelineSamples::TimelineSamples(std::size_t capacity) : capacity_(capacity) {
  if (capacity < 2) throw std::invalid_argument("TimelineSamples: the capacity must be at least 2");
  samples_.reserve(capacity);
}

void TimelineSamples::add(const system::CycleLog& c) {
  if (seen_++ % stride_ != 0) return;
  if (samples_.size() == capacity_) {
    // Keep the samples at even positions: the cycles whose index is a multiple of the doubled stride.
    for (std::size_t i = 0; 2 * i < samples_.size(); ++i) samples_[i] = samples_[2 * i];
    samples_.resize((samples_.size() + 1) / 2);
    stride_ *= 2;
    if ((seen_ - 1) % stride_ != 0) return;
  }
  samples_.push_back(c);
}

}  // namespace sonopath::live
