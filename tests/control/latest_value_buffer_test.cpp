#include "sonopath/control/latest_value_buffer.hpp"

#include <gtest/gtest.h>

#include <thread>

using sonopath::control::LatestValueBuffer;

TEST(LatestValueBuffer, ReaderGetsTheNewestValue) {
  static_assert(LatestValueBuffer<int>::kIsAlwaysLockFree);
  LatestValueBuffer<int> buf;
  bool fresh = true;
  EXPECT_EQ(buf.readLatest(&fresh), nullptr);
  EXPECT_FALSE(fresh);
  buf.writeSlot() = 1;
  buf.publish();
  EXPECT_EQ(*buf.readLatest(&fresh), 1);
  EXPECT_TRUE(fresh);
  buf.writeSlot() = 2;
  buf.publish();
  buf.writeSlot() = 3;
  buf.publish();
  EXPECT_EQ(*buf.readLatest(&fresh), 3);  // 2 was overtaken
  EXPECT_TRUE(fresh);
  EXPECT_EQ(*buf.readLatest(&fresh), 3);
  EXPECT_FALSE(fresh);
}

TEST(LatestValueBuffer, ConcurrentReadsAreNeverTornAndNeverGoBack) {
  struct Message {
    std::uint64_t seq;
    std::array<std::uint64_t, 64> payload;  // all equal to seq when whole
  };
  LatestValueBuffer<Message> buf;
  constexpr std::uint64_t kCount = 200'000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kCount; ++i) {
      auto& m = buf.writeSlot();
      m.seq = i;
      m.payload.fill(i);
      buf.publish();
    }
  });
  std::uint64_t last = 0, reads = 0;
  while (last < kCount) {
    const Message* m = buf.readLatest();
    if (!m) continue;
    ++reads;
    ASSERT_GE(m->seq, last);
    for (auto v : m->payload) ASSERT_EQ(v, m->seq);
    last = m->seq;
  }
  producer.join();
  EXPECT_EQ(last, kCount);
  EXPECT_GT(reads, 0u);
}
