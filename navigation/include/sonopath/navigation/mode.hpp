#pragma once
// The interaction modes of the paper's table table_mode and Algorithm alg_1.

#include <cstdint>

namespace sonopath::navigation {

enum class Mode : std::uint8_t { kWaiting, kRecovery, kScanning, kHumanGuided };

constexpr const char* modeName(Mode m) noexcept {
  switch (m) {
    case Mode::kWaiting:
      return "waiting";
    case Mode::kRecovery:
      return "recovery";
    case Mode::kScanning:
      return "scanning";
    case Mode::kHumanGuided:
      return "human_guided";
  }
  return "unknown";
}

}  // namespace sonopath::navigation
