#include "sonopath/system/camera_rate_perception.hpp"

namespace sonopath::system {

perception::PerceptionConfig cameraRatePerception(const SystemConfig& config) {
  auto c = config.perception;
  if (!config.perception_method_given) c.method = perception::PerceptionMethod::kFast;
  return c;
}

}  // namespace sonopath::system
