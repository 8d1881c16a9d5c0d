#include "sonopath/system/camera_rate_perception.hpp"

namespace sonopath::system {

perception::PerceptionConfig cameraRatePerception(const core::ConfigTree& config) {
  auto c = perception::PerceptionConfig::fromConfig(config);
  if (!config.has("perception.method")) c.method = perception::PerceptionMethod::Fast;
  return c;
}

}  // namespace sonopath::system
