#pragma once
// A single-producer single-consumer ring of fixed capacity, allocated once at construction: the 1 kHz thread
// pushes its cycle records and a low-priority thread drains them to the log. push() and pop() are wait-free
// and allocation-free; a full ring refuses the push (the producer counts it) instead of waiting.

#include <atomic>
#include <cstddef>
#include <memory>

namespace sonopath::control {

template <typename T>
class SpscRing {
 public:
  // Capacity rounded up to a power of two.
  explicit SpscRing(std::size_t capacity) : mask_(roundUp(capacity) - 1), slots_(new T[mask_ + 1]) {}
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  // Producer. false when the ring is full (the value is not stored).
  [[nodiscard]] bool push(const T& value) noexcept {
    const std::size_t head = head_.load(std::memory_order_relaxed);
    if (head - tail_.load(std::memory_order_acquire) > mask_) return false;
    slots_[head & mask_] = value;
    head_.store(head + 1, std::memory_order_release);
    return true;
  }
  // Consumer. false when the ring is empty.
  [[nodiscard]] bool pop(T& out) noexcept {
    const std::size_t tail = tail_.load(std::memory_order_relaxed);
    if (tail == head_.load(std::memory_order_acquire)) return false;
    out = slots_[tail & mask_];
    tail_.store(tail + 1, std::memory_order_release);
    return true;
  }
  std::size_t capacity() const noexcept { return mask_ + 1; }

 private:
  static std::size_t roundUp(std::size_t n) {
    std::size_t c = 1;
    while (c < n) c <<= 1;
    return c;
  }
  std::size_t mask_;
  std::unique_ptr<T[]> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot to write; producer only writes it
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot to read; consumer only writes it
};

}  // namespace sonopath::control
