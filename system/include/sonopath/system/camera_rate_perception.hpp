#pragma once
// The perception config of a run at camera rate (`simulate`, `live`, `perceive`).

#include "sonopath/perception/perception_config.hpp"
#include "sonopath/system/system_config.hpp"

namespace sonopath::system {

// The config's, with the fast path unless the config
// names perception.method.
perception::PerceptionConfig cameraRatePerception(const SystemConfig& config);
}  // namespace sonopath::system
