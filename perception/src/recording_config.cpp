#include "sonopath/perception/recording_config.hpp"

namespace sonopath::perception {

std::string toString(ArterySide side) {
  return side == ArterySide::kLeft ? "left" : "right";
}

}  // namespace sonopath::perception
