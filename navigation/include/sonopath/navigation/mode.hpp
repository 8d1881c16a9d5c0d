#pragma once
// The interaction modes of the paper's table table_mode and Algorithm alg_1.

#include <cstdint>

namespace sonopath::navigation {

enum class Mode : std::uint8_t { Waiting, Recovery, Scanning, HumanGuided };

constexpr const char* modeName(Mode m) noexcept {
  switch (m) {
    case Mode::Waiting:
      return "waiting";
    case Mode::Recovery:
      return "recovery";
    case Mode::Scanning:
      return "scanning";
    case Mode::HumanGuided:
      return "human_guided";
  }
  return "unknown";
}

}  // namespace sonopath::navigation
