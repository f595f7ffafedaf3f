#include "insd/core/spsc_ring.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

using insd::core::SpscRing;

namespace {
struct Seq {
  std::uint64_t n;
  std::uint64_t check;  // n * golden: a torn or stale copy cannot match
};
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ull;
}  // namespace

TEST(Ring, RejectsCapacityThatIsNotAPowerOfTwo) {
  EXPECT_THROW(SpscRing<int>(3), std::invalid_argument);
  EXPECT_THROW(SpscRing<int>(0), std::invalid_argument);
  EXPECT_NO_THROW(SpscRing<int>(4));
}

TEST(Ring, EmptyRingHasNothingToPop) {
  SpscRing<int> r(4);
  int v = 0;
  EXPECT_FALSE(r.try_pop(v));
  EXPECT_EQ(r.front(), nullptr);
}

TEST(Ring, DropsAndCountsWhenFull) {
  SpscRing<int> r(4);
  for (int i = 0; i < 4; ++i) EXPECT_TRUE(r.try_push(i));
  EXPECT_FALSE(r.has_space());
  EXPECT_FALSE(r.try_push(99));
  EXPECT_FALSE(r.try_push(100));
  EXPECT_EQ(r.dropped(), 2u);
  int v = -1;
  for (int i = 0; i < 4; ++i) {
    ASSERT_TRUE(r.try_pop(v));
    EXPECT_EQ(v, i);  // the refused records never displaced the stored ones
  }
  EXPECT_FALSE(r.try_pop(v));
}

TEST(Ring, WrapsAroundManyTimesInOrder) {
  SpscRing<std::uint64_t> r(8);
  std::uint64_t next_in = 0, next_out = 0;
  for (int round = 0; round < 1000; ++round) {
    const int burst = 1 + round % 8;
    for (int i = 0; i < burst; ++i) ASSERT_TRUE(r.try_push(next_in++));
    std::uint64_t v = 0;
    while (r.try_pop(v)) ASSERT_EQ(v, next_out++);
  }
  EXPECT_EQ(next_in, next_out);
  EXPECT_EQ(r.pushed(), r.popped());
}

TEST(Ring, FrontThenPopSeesTheSameRecord) {
  SpscRing<int> r(2);
  r.try_push(7);
  ASSERT_NE(r.front(), nullptr);
  EXPECT_EQ(*r.front(), 7);
  r.pop();
  EXPECT_EQ(r.front(), nullptr);
}

// Two threads, millions of sequenced records: no loss, duplication or reordering, and every
// record the producer was refused is counted as a drop.
TEST(Ring, TwoThreadsLoseNothingButCountedDrops) {
  constexpr std::uint64_t kRecords = 2'000'000;
  SpscRing<Seq> r(1024);
  std::atomic<bool> done{false};
  std::uint64_t refused = 0;
  std::thread producer([&] {
    for (std::uint64_t n = 0; n < kRecords; ++n)
      if (!r.try_push(Seq{n, n * kGolden})) ++refused;
    done.store(true, std::memory_order_release);
  });
  std::uint64_t received = 0, last = 0, errors = 0;
  bool first = true;
  Seq s{};
  for (;;) {
    if (r.try_pop(s)) {
      if (s.check != s.n * kGolden) ++errors;          // torn
      if (!first && s.n <= last) ++errors;             // duplicated or reordered
      first = false;
      last = s.n;
      ++received;
    } else if (done.load(std::memory_order_acquire) && r.front() == nullptr) {
      break;
    }
  }
  producer.join();
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ(received + refused, kRecords);
  EXPECT_EQ(r.dropped(), refused);
}

// With a producer that waits for space (lockstep), nothing is ever dropped.
TEST(Ring, WaitingProducerDeliversEverything) {
  constexpr std::uint64_t kRecords = 1'000'000;
  SpscRing<std::uint64_t> r(64);
  std::thread producer([&] {
    for (std::uint64_t n = 0; n < kRecords; ++n) {
      while (!r.has_space()) std::this_thread::yield();
      if (!r.try_push(n)) {
        ADD_FAILURE() << "push failed with space";
      }
    }
  });
  std::uint64_t expect = 0, v = 0;
  while (expect < kRecords) {
    if (r.try_pop(v)) {
      ASSERT_EQ(v, expect);
      ++expect;
    }
  }
  producer.join();
  EXPECT_EQ(r.dropped(), 0u);
}
