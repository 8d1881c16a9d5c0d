#include "sonopath/core/quantile_sketch.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sonopath::core {

QuantileSketch::QuantileSketch(double min_value, double max_value, double relative_resolution)
    : min_value_(min_value),
      log_min_(std::log(min_value)),
      bins_per_log_(1.0 / std::log1p(relative_resolution)) {
  if (!(min_value > 0.0 && max_value > min_value && relative_resolution > 0.0))
    throw std::invalid_argument("QuantileSketch: needs 0 < min_value < max_value and a positive resolution");
  // Bin 0 holds everything at or below min_value; bin k > 0 covers (min·(1+r)^(k-1), min·(1+r)^k].
  const auto bins = static_cast<std::size_t>(std::ceil((std::log(max_value) - log_min_) * bins_per_log_)) + 2;
  counts_.assign(bins, 0);
  sums_.assign(bins, 0.0);
}

std::size_t QuantileSketch::bin(double value) const noexcept {
  if (!(value > min_value_)) return 0;
  const double k = std::ceil((std::log(value) - log_min_) * bins_per_log_);
  return std::min(counts_.size() - 1, static_cast<std::size_t>(std::max(1.0, k)));
}

void QuantileSketch::add(double value) noexcept {
  const std::size_t k = bin(value);
  ++counts_[k];
  sums_[k] += value;
  max_ = count_ == 0 ? value : std::max(max_, value);
  ++count_;
}

double QuantileSketch::quantile(double q) const noexcept {
  if (count_ == 0) return 0.0;
  const auto rank =
      std::min(count_ - 1, static_cast<std::uint64_t>(std::max(0.0, q) * static_cast<double>(count_)));
  std::uint64_t below = 0;
  for (std::size_t k = 0; k < counts_.size(); ++k) {
    below += counts_[k];
    if (rank < below) return std::min(max_, sums_[k] / static_cast<double>(counts_[k]));
  }
  return max_;
}

}  // namespace sonopath::core
