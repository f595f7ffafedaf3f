#include "insd/core/deadline_monitor.hpp"

#include <gtest/gtest.h>

using insd::core::DeadlineMonitor;

constexpr std::int64_t kPeriod = 10'000'000;  // 100 Hz

TEST(DeadlineMonitor, OnTimeCyclesAreNotMisses) {
  DeadlineMonitor m(kPeriod);
  std::int64_t sched = kPeriod;
  for (int i = 0; i < 100; ++i) {
    m.record(sched, sched + 50'000, sched + 1'050'000);
    sched = m.next_wakeup(sched, sched + 1'050'000);
  }
  EXPECT_EQ(m.stats().cycles, 100u);
  EXPECT_EQ(m.stats().misses, 0u);
  EXPECT_EQ(m.stats().skipped_periods, 0u);
  EXPECT_EQ(m.stats().wake_mean_ns, 50'000);
  EXPECT_EQ(m.stats().exec_max_ns, 1'000'000);
}

TEST(DeadlineMonitor, OverrunSkipsToTheGridWithoutBursting) {
  DeadlineMonitor m(kPeriod);
  const std::int64_t sched = kPeriod;
  const std::int64_t end = sched + 3 * kPeriod + 1;  // ran 3 periods long
  m.record(sched, sched, end);
  const std::int64_t next = m.next_wakeup(sched, end);
  EXPECT_EQ(m.stats().misses, 1u);
  EXPECT_EQ(next, sched + 4 * kPeriod);  // on the grid, in the future: no catch-up burst
  EXPECT_GT(next, end);
  EXPECT_EQ(m.stats().skipped_periods, 3u);
}

TEST(DeadlineMonitor, CountsTheLongestRunOfMisses) {
  DeadlineMonitor m(kPeriod);
  std::int64_t sched = kPeriod;
  const int pattern[] = {0, 1, 1, 1, 0, 1, 1, 0};
  for (int late : pattern) {
    const std::int64_t end = sched + (late ? kPeriod + 1000 : 1000);
    m.record(sched, sched, end);
    sched = m.next_wakeup(sched, end);
  }
  EXPECT_EQ(m.stats().misses, 5u);
  EXPECT_EQ(m.stats().longest_miss_run, 3u);
}

TEST(DeadlineMonitor, HistogramBinsAreLog2) {
  EXPECT_EQ(DeadlineMonitor::bin_of(0), 0);
  EXPECT_EQ(DeadlineMonitor::bin_of(255), 0);
  EXPECT_EQ(DeadlineMonitor::bin_of(256), 1);
  EXPECT_EQ(DeadlineMonitor::bin_of(511), 1);
  EXPECT_EQ(DeadlineMonitor::bin_of(512), 2);
  EXPECT_EQ(DeadlineMonitor::bin_of(1'000'000'000'000), insd::kLatencyBins - 1);
}
