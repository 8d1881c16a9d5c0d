#include "sonopath/navigation/weighting_factors.hpp"

namespace sonopath::navigation {

WeightingParams WeightingParams::fromConfig(const core::ConfigTree& t) {
  WeightingParams p;
  p.r_h_m = t.getPositive("task.r_h_m", p.r_h_m);
  p.r_p_m = t.getPositive("task.r_p_m", p.r_p_m);
  p.x_top_m = t.getDouble("task.x_top_m", p.x_top_m);
  p.x_bottom_m = t.getDouble("task.x_bottom_m", p.x_bottom_m);
  p.f0_N = t.getPositive("task.f0_N", p.f0_N);
  if (!(p.x_bottom_m < p.x_top_m))
    throw ConfigError(t.sourceOfAny({"task.x_bottom_m", "task.x_top_m"}) +
                      ": task.x_bottom_m must be below task.x_top_m");
  return p;
}

}  // namespace sonopath::navigation
