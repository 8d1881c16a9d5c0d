#pragma once
// Quantiles of a stream in fixed memory, for runs too long to keep every value (a live run of hours: 3.6 M
// control cycles an hour). Values are counted in bins whose width is `relative_resolution` of their value
// (a log scale from `min_value` to `max_value`); the q-quantile follows core::quantile's rule — the element
// of rank ⌊q·n⌋ — and answers with the mean of the bin that holds it: within `relative_resolution` of
// core::quantile's answer for values in the range, exact when that bin's values are equal. Values at or
// below `min_value` (0, negatives) share the first bin, those above `max_value` the last; the maximum is kept
// exactly. Memory is fixed at construction; add() never allocates.

#include <cstdint>
#include <vector>

namespace sonopath::core {

class QuantileSketch {
 public:
  explicit QuantileSketch(double min_value = 1e-3, double max_value = 1e8, double relative_resolution = 1e-3);

  void add(double value) noexcept;           // a finite value
  double quantile(double q) const noexcept;  // 0 for an empty sketch, like core::quantile
  double max() const noexcept { return count_ ? max_ : 0.0; }
  std::uint64_t count() const noexcept { return count_; }

 private:
  std::size_t bin(double value) const noexcept;

  double min_value_, log_min_, bins_per_log_;
  std::vector<std::uint64_t> counts_;
  std::vector<double> sums_;
  std::uint64_t count_ = 0;
  double max_ = 0.0;
};

}  // namespace sonopath::core
