#pragma once
// Wait-free latest-value buffer (triple buffering) from one producer thread (perception) to one consumer
// thread (the 1 kHz controller). Neither side blocks, locks or allocates; the reader always gets the newest
// complete value, never a torn one. T is constructed once, up front: keep it fixed-size.

#include <array>
#include <atomic>
#include <cstdint>

namespace sonopath::control {

template <typename T>
class LatestValueBuffer {
 public:
  LatestValueBuffer() = default;
  LatestValueBuffer(const LatestValueBuffer&) = delete;
  LatestValueBuffer& operator=(const LatestValueBuffer&) = delete;

  // Producer: fill the slot, then publish it.
  T& writeSlot() noexcept { return slots_[write_]; }
  void publish() noexcept { write_ = shared_.exchange(write_ | kFresh, std::memory_order_acq_rel) & kIndex; }

  // Consumer: the newest published value, or nullptr before the first publish. `fresh` tells whether it
  // changed since the previous call.
  [[nodiscard]] const T* readLatest(bool* fresh = nullptr) noexcept {
    const bool is_new = (shared_.load(std::memory_order_relaxed) & kFresh) != 0;
    if (is_new) {
      read_ = shared_.exchange(read_, std::memory_order_acq_rel) & kIndex;
      have_value_ = true;
    }
    if (fresh) *fresh = is_new;
    return have_value_ ? &slots_[read_] : nullptr;
  }

  static constexpr bool kIsAlwaysLockFree = std::atomic<std::uint8_t>::is_always_lock_free;

 private:
  static constexpr std::uint8_t kIndex = 0x3, kFresh = 0x4;
  std::array<T, 3> slots_{};
  std::atomic<std::uint8_t> shared_{2};  // the middle slot's index, plus the fresh bit
  std::uint8_t write_ = 0;               // producer only
  std::uint8_t read_ = 1;                // consumer only
  bool have_value_ = false;              // consumer only
};

}  // namespace sonopath::control
