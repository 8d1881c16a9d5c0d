#include "sonopath/control/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <thread>

using sonopath::control::SpscRing;

TEST(SpscRing, KeepsOrderAndRefusesWhenFull) {
  SpscRing<int> ring(3);
  EXPECT_EQ(ring.capacity(), 4u);  // rounded up to a power of two
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(ring.push(i));
  EXPECT_FALSE(ring.push(99));  // full: refused, not overwritten
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(ring.pop(v));
    EXPECT_EQ(v, i);
  }
  EXPECT_FALSE(ring.pop(v));
  EXPECT_TRUE(ring.push(7));  // wraps around
  ASSERT_TRUE(ring.pop(v));
  EXPECT_EQ(v, 7);
}

// One producer, one consumer, a small ring that is full most of the time: every value arrives once, in order.
TEST(SpscRing, TwoThreadsLoseNothingAndKeepOrder) {
  SpscRing<std::uint64_t> ring(64);
  constexpr std::uint64_t kCount = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kCount;)
      if (ring.push(i)) ++i;
  });
  std::uint64_t expected = 0, v = 0;
  bool in_order = true;
  while (expected < kCount)
    if (ring.pop(v)) in_order = in_order && v == expected++;
  producer.join();
  EXPECT_TRUE(in_order);
  EXPECT_FALSE(ring.pop(v));
}
