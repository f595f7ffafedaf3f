// Sources that stall or change rate: detected on the data's own clock (lockstep here, so the
// runs are deterministic and fast), flagged, counted, and cleared when the stream recovers.
#include <gtest/gtest.h>

#include "service_harness.hpp"

using namespace insd;
using namespace insd::test;

namespace {

// 200 Hz for 20 s of data; the fault from 5 s to 10 s.
std::string timing_fault(const std::string& fault) {
  return with_plugins(imu_fault_source("samples = 4000\nfault = \"" + fault +
                                       "\"\nfault_at = 1000\nfault_samples = 1000\nstall_s = 3.0\n"));
}

// The flags of source 0 in the diagnostics whose time is within [from_s, to_s) of the data.
std::uint16_t flags_between(const RunResult& r, double from_s, double to_s) {
  std::uint16_t flags = 0;
  for (const Diagnostics& d : r.diag) {
    const double t_s = static_cast<double>(d.t_ns - 1'000'000'000) * 1e-9;
    if (t_s >= from_s && t_s < to_s) flags |= d.sources[0].flags;
  }
  return flags;
}

}  // namespace

TEST(TimingFaults, AStallIsFlaggedStaleCountedAndClears) {
  const RunResult r = run_service(timing_fault("stall"));
  ASSERT_TRUE(r.built);
  ASSERT_FALSE(r.diag.empty());
  EXPECT_EQ(flags_between(r, 2.0, 4.5) & kStreamStale, 0);
  EXPECT_TRUE(flags_between(r, 6.5, 8.0) & kStreamStale);  // nothing from 5 s to 8 s
  EXPECT_EQ(flags_between(r, 10.0, 21.0) & (kStreamStale | kStreamDegraded), 0);
  EXPECT_EQ(r.source(0).stalls, 1u);
  EXPECT_EQ(r.source(0).rate_faults, 0u);
  expect_balanced_books(r);
}

class RateFaults : public ::testing::TestWithParam<const char*> {};

TEST_P(RateFaults, AreFlaggedDegradedCountedAndClear) {
  const RunResult r = run_service(timing_fault(GetParam()));
  ASSERT_TRUE(r.built);
  ASSERT_FALSE(r.diag.empty());
  EXPECT_EQ(flags_between(r, 4.0, 5.0) & kStreamDegraded, 0);
  EXPECT_TRUE(flags_between(r, 7.0, 10.0) & kStreamDegraded);
  EXPECT_EQ(flags_between(r, 13.0, 19.0) & (kStreamDegraded | kStreamStale), 0);
  EXPECT_EQ(r.source(0).rate_faults, 1u);
  EXPECT_NEAR(r.source(0).learned_rate_hz, 200.0, 20.0);
  expect_balanced_books(r);
}
INSTANTIATE_TEST_SUITE_P(Source, RateFaults, ::testing::Values("half_rate", "double_rate"));

// In real time too: a source that stops sending for 2 s is stale, then fresh again.
TEST(TimingFaults, ARealTimeStallIsStaleAndRecovers) {
  const RunResult r = run_service(
      with_plugins(imu_fault_source(std::string(kRealTimeForEver) + "fault = \"stall\"\nfault_at = 200\nstall_s = 2.0\n")),
      5.5);
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  bool saw_stale = false;
  for (const Diagnostics& d : r.diag) saw_stale = saw_stale || (d.sources[0].flags & kStreamStale);
  EXPECT_TRUE(saw_stale);
  EXPECT_EQ(r.source(0).stalls, 1u);
  EXPECT_FALSE(r.diag[r.diag.size() - 2].sources[0].flags & kStreamStale);  // fresh again at the end
  expect_balanced_books(r);
}
