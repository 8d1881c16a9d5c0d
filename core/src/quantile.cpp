#include "sonopath/core/quantile.hpp"

#include <algorithm>
#include <cstddef>

namespace sonopath::core {

double quantileOfSorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::max(0.0, q) * static_cast<double>(sorted.size()));
  return sorted[std::min(sorted.size() - 1, rank)];
}

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  return quantileOfSorted(values, q);
}

}  // namespace sonopath::core
