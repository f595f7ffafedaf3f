// Stream health on the records' own timestamps: rate learnt, half/double rate, stalls, time jumps.
#include "insd/core/stream_health.hpp"

#include <gtest/gtest.h>

using namespace insd;
using insd::core::StreamHealth;

namespace {

// Feeds `seconds` of a stream at `rate_hz` from t_ns on and reports once a second; returns the
// time after the last record.
struct Feeder {
  StreamHealth health;
  std::int64_t t_ns = 1'000'000'000;
  StreamStats last{};
  std::uint64_t time_rejected = 0;

  void run(double rate_hz, double seconds) {
    const auto period = static_cast<std::int64_t>(1e9 / rate_hz);
    const std::int64_t end = t_ns + static_cast<std::int64_t>(seconds * 1e9);
    std::int64_t next_report = t_ns + 1'000'000'000;
    for (; t_ns < end; t_ns += period) {
      health.on_record(t_ns);
      if (t_ns >= next_report) {
        report(t_ns);
        next_report += 1'000'000'000;
      }
    }
  }
  void report(std::int64_t now) {
    last = StreamStats{};
    health.report(now, time_rejected, false, last);
  }
};

}  // namespace

TEST(StreamHealth, LearnsTheRateFromTimestamps) {
  Feeder f;
  f.run(200.0, 5.0);
  EXPECT_NEAR(f.last.learned_rate_hz, 200.0, 2.0);
  EXPECT_EQ(f.last.flags, 0);
  EXPECT_EQ(f.last.rate_faults, 0u);
}

TEST(StreamHealth, HalfRateIsDegradedAndClearsWhenItRecovers) {
  Feeder f;
  f.run(200.0, 5.0);
  f.run(100.0, 3.0);
  EXPECT_TRUE(f.last.flags & kStreamDegraded);
  EXPECT_EQ(f.last.rate_faults, 1u);
  f.run(200.0, 3.0);
  EXPECT_FALSE(f.last.flags & kStreamDegraded);
  EXPECT_EQ(f.last.rate_faults, 1u);
}

TEST(StreamHealth, DoubleRateIsDegraded) {
  Feeder f;
  f.run(100.0, 5.0);
  f.run(200.0, 3.0);
  EXPECT_TRUE(f.last.flags & kStreamDegraded);
  EXPECT_EQ(f.last.rate_faults, 1u);
}

TEST(StreamHealth, AStallIsStaleOnceAndClearsWithoutARateFault) {
  Feeder f;
  f.run(200.0, 5.0);
  f.report(f.t_ns + 3'000'000'000);  // nothing for 3 s
  EXPECT_TRUE(f.last.flags & kStreamStale);
  EXPECT_EQ(f.last.stalls, 1u);
  f.report(f.t_ns + 4'000'000'000);
  EXPECT_EQ(f.last.stalls, 1u);  // one stall, however long
  f.t_ns += 4'000'000'000;
  f.run(200.0, 3.0);
  EXPECT_FALSE(f.last.flags & kStreamStale);
  EXPECT_FALSE(f.last.flags & kStreamDegraded);
  EXPECT_EQ(f.last.rate_faults, 0u);
}

TEST(StreamHealth, RefusedTimestampsDegradeUntilTheNextCleanReport) {
  Feeder f;
  f.run(200.0, 5.0);
  f.time_rejected = 3;
  f.report(f.t_ns);
  EXPECT_TRUE(f.last.flags & kStreamDegraded);
  f.run(200.0, 2.0);
  EXPECT_FALSE(f.last.flags & kStreamDegraded);
}

TEST(StreamHealth, AFinishedStreamIsNeitherStaleNorDegraded) {
  Feeder f;
  f.run(200.0, 5.0);
  StreamStats st{};
  f.health.report(f.t_ns + 10'000'000'000, 0, true, st);
  EXPECT_EQ(st.flags & (kStreamStale | kStreamDegraded), 0);
}
