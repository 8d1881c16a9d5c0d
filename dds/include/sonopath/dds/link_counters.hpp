#pragma once
// What crossed the link, counted where it arrived or left. Atomics: written on the DDS listener or the
// publishing thread, read by anyone.

#include <array>
#include <atomic>
#include <cstdint>
#include <nlohmann/json.hpp>

namespace sonopath::dds {

// Why a received trajectory was dropped before it reached the buffer.
enum class DropReason : std::uint8_t {
  kNonFinite,      // a NaN or infinite pose, stamp or count
  kNotUnit,        // a quaternion that is not unit length (±1e-3)
  kWrongFrame,     // frame_id is not the robot's base
  kStampInFuture,  // captured later than now (beyond the tolerance, after the clock offset)
  kOutOfOrder,     // not newer than the last accepted frame
  kBadSize,        // a valid path without points, or more than the buffer holds
};
inline constexpr int kDropReasons = 6;
const char* dropReasonName(DropReason r) noexcept;

struct LinkCounters {
  std::atomic<std::uint64_t> published{0}, publish_failed{0};
  std::atomic<std::uint64_t> received{0}, accepted{0}, lost{0};  // lost: frame numbers never received
  std::array<std::atomic<std::uint64_t>, kDropReasons> dropped{};
  std::uint64_t droppedTotal() const noexcept;
  nlohmann::json json() const;
};

}  // namespace sonopath::dds
