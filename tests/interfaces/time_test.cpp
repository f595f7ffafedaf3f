#include <gtest/gtest.h>

#include "insd/time.hpp"

namespace insd {
namespace {

TEST(Time, TimespecAndNanosecondsConvertBothWays) {
  const timespec ts = timespec_from_ns(3'250'000'007);
  EXPECT_EQ(ts.tv_sec, 3);
  EXPECT_EQ(ts.tv_nsec, 250'000'007);
  EXPECT_EQ(ns_from_timespec(ts), 3'250'000'007);
}

TEST(Time, MonotonicIsTheKernelsClockMonotonic) {
  timespec before{}, after{};
  clock_gettime(CLOCK_MONOTONIC, &before);
  const std::int64_t t = monotonic_ns();
  clock_gettime(CLOCK_MONOTONIC, &after);
  EXPECT_GE(t, ns_from_timespec(before));
  EXPECT_LE(t, ns_from_timespec(after));
  // CLOCK_REALTIME is the Unix epoch: after 2020 on any machine that runs this.
  EXPECT_GT(realtime_ns(), std::int64_t{1'577'836'800} * kNsPerSecond);
}

TEST(Time, SleepsReachTheirDeadlineOnTheMonotonicClock) {
  const std::int64_t t0 = monotonic_ns();
  sleep_until_monotonic_ns(t0 + 2'000'000);
  EXPECT_GE(monotonic_ns(), t0 + 2'000'000);
  const std::int64_t t1 = monotonic_ns();
  sleep_for_ns(1'000'000);
  EXPECT_GE(monotonic_ns(), t1 + 1'000'000);
  sleep_for_ns(-5);  // returns at once
}

}  // namespace
}  // namespace insd
