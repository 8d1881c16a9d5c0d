#pragma once
// Private to sim/: the smooth profiles scripted people move by, and the by-name lookup both scenario lists
// use.

#include <cmath>
#include <string>
#include <vector>

#include "sonopath/core/error.hpp"

namespace sonopath::sim::detail {

constexpr double kDeg = M_PI / 180.0;

// 0 → 1 → 0 over [t0, t1] with zero velocity at both ends.
inline double bump(double t, double t0, double t1) {
  if (t <= t0 || t >= t1) return 0.0;
  return 0.5 * (1.0 - std::cos(2.0 * M_PI * (t - t0) / (t1 - t0)));
}

// 0 → 1 with zero velocity and acceleration at both ends (quintic smoothstep).
inline double ramp(double t, double t0, double t1) {
  if (t <= t0) return 0.0;
  if (t >= t1) return 1.0;
  const double s = (t - t0) / (t1 - t0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

// The `.name`s of a list, in order.
template <typename T>
std::vector<std::string> namesOf(const std::vector<T>& all) {
  std::vector<std::string> names;
  for (const auto& s : all) names.push_back(s.name);
  return names;
}

// The entry called `name`; UsageError listing the known names otherwise.
template <typename T>
T byName(const std::vector<T>& all, const std::string& name) {
  for (const auto& s : all)
    if (s.name == name) return s;
  std::string known;
  for (const auto& n : namesOf(all)) known += (known.empty() ? "" : ", ") + n;
  throw UsageError("unknown scenario '" + name + "' (known: " + known + ")");
}

}  // namespace sonopath::sim::detail
