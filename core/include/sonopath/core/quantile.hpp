#pragma once
// The one quantile rule of every figure sonopath reports (summaries, benchmarks, evaluations): the q-quantile
// (0 ≤ q ≤ 1) of n values is the element of 0-based rank ⌊q·n⌋ in sorted order, clamped to the last — the
// upper median for an even n, the maximum at q = 1. An empty sample gives 0.

#include <vector>

namespace sonopath::core {

double quantile(std::vector<double> values, double q);
// The same on values already sorted ascending (no copy).
double quantileOfSorted(const std::vector<double>& sorted, double q);

}  // namespace sonopath::core
