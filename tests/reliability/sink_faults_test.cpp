// A sink that blocks for ever: its ring fills and drops are counted, the estimator's cycle and
// the other sinks go on untouched, and shutdown gives up on it within a bound.
#include <gtest/gtest.h>

#include <time.h>

#include <atomic>
#include <chrono>

#include "service_harness.hpp"

using namespace insd;
using namespace insd::test;

namespace {

// Blocks in consume() after `after` records until the test releases it (so the abandoned
// thread ends before the process does).
std::atomic<bool> g_release{false};

class StuckSink final : public Sink {
 public:
  explicit StuckSink(int after) : after_(after) {}
  Status configure(const PluginConfig&) override { return Status::ok(); }
  std::uint32_t wanted_kinds() const override { return kAllKinds; }
  Status start() override { return Status::ok(); }
  void consume(const OutputRecord&) override {
    if (++taken_ <= after_) return;
    while (!g_release.load()) {
      const timespec ts{0, 5'000'000};
      nanosleep(&ts, nullptr);
    }
  }

 private:
  int after_;
  int taken_ = 0;
};

std::vector<std::unique_ptr<Sink>> a_stuck_sink() {
  std::vector<std::unique_ptr<Sink>> v;
  v.push_back(std::make_unique<StuckSink>(10));
  return v;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

TEST(SinkFaults, ABlockedSinkDropsAndCountsWhileTheOtherSinkGetsEverything) {
  g_release = false;
  const auto t0 = std::chrono::steady_clock::now();
  const RunResult r =
      run_service(with_plugins(imu_fault_source(kRealTimeForEver)), 2.0, a_stuck_sink(), 1.0);
  const double took_s = seconds_since(t0);
  g_release = true;
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  // Stopped within its bound: 2 s of run + 1 s of patience with the stuck sink + slack.
  EXPECT_LT(took_s, 10.0);
  const StreamStats& stuck = r.accounting.sinks[0];
  const StreamStats& capture = r.accounting.sinks[1];
  EXPECT_GT(stuck.dropped, 0u);
  EXPECT_TRUE(stuck.flags & kStreamStale);  // abandoned at shutdown
  EXPECT_EQ(capture.dropped, 0u);
  EXPECT_EQ(capture.consumed, capture.records_in);
  // The cycle went on: about 100 Hz for 2 s, every one of them delivered to the capture sink.
  EXPECT_GT(r.nav.size(), 100u);
  ASSERT_FALSE(r.diag.empty());
  EXPECT_GE(r.diag.back().deadline.cycles, r.nav.size() - 1);
  // No cycle was held by the sink: a blocked push would show as a cycle of seconds.
  EXPECT_LT(r.diag.back().deadline.exec_max_ns, 500'000'000);
  // While running, the diagnostics already showed the blocked sink stale and losing records.
  bool seen = false;
  for (const Diagnostics& d : r.diag)
    seen = seen || ((d.sinks[0].flags & kStreamStale) && (d.sinks[0].flags & kStreamDegraded));
  EXPECT_TRUE(seen);
  expect_balanced_books(r);
}

TEST(SinkFaults, LockstepStopsWaitingForABlockedSinkAndFinishesTheRun) {
  g_release = false;
  const RunResult r = run_service(with_plugins(R"(
[[source]]
plugin = "fault_source"
name = "imu"
samples = 2000

[estimator]
primary = "steady_est"
)"), 0.0, a_stuck_sink(), 1.0);
  g_release = true;
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.imu.size(), 2000u);  // the capture sink lost nothing
  EXPECT_GT(r.accounting.sinks[0].dropped, 0u);
  EXPECT_EQ(r.accounting.sinks[1].dropped, 0u);
  expect_balanced_books(r);
}
