// A sink's boundary (channels.hpp, sink_slot.hpp): every record kind comes out as it went in and
// in the order it went in, Diagnostics included though its payload travels in a ring of its own;
// what does not fit is refused and counted; a slot is sized by NavState, not by Diagnostics.
#include "insd/core/channels.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <thread>
#include <vector>

using insd::core::SinkChannel;
using insd::core::SinkSlot;
using namespace insd;

// The point of the slot: a ring of them costs a fraction of a ring of OutputRecords.
static_assert(sizeof(SinkSlot) <= sizeof(NavState) + alignof(NavState));
static_assert(sizeof(SinkSlot) * 4 < sizeof(OutputRecord), "Diagnostics must not size the sink ring");

namespace {

// A record of `kind` whose payload is recognisable by its stamp `n` in every member the kind has.
OutputRecord record(RecordKind kind, std::uint32_t n) {
  OutputRecord r;
  r.kind = kind;
  const auto t = static_cast<std::int64_t>(n) * 1000 + 7;
  switch (kind) {
    case RecordKind::kImu: r.imu = ImuSample{}; r.imu.t_ns = t; r.imu.counter = n; r.imu.gyro_rad_s = {0.1 * n, 0.2, 0.3}; break;
    case RecordKind::kMag: r.mag = MagSample{}; r.mag.t_ns = t; r.mag.counter = n; r.mag.mag_uT = {1.0 * n, 2.0, 3.0}; break;
    case RecordKind::kGnss: r.gnss = GnssFix{}; r.gnss.t_ns = t; r.gnss.lat_deg = 0.001 * n; r.gnss.satellites = 9; break;
    case RecordKind::kTruth: r.truth = Truth{}; r.truth.t_ns = t; r.truth.p_ned_m = {1.0 * n, 0.0, 0.0}; break;
    case RecordKind::kNav:
      r.nav = NavState{};
      r.nav.t_ns = t;
      r.nav.euler_rad = {0.01 * n, 0.0, 0.0};
      std::strcpy(r.nav.estimator, "ekf");
      break;
    case RecordKind::kDiagnostics:
      r.diag = Diagnostics{};
      r.diag.t_ns = t;
      r.diag.deadline.cycles = n;
      r.diag.sinks[7].records_in = n;  // the far end of the record arrives too
      std::strcpy(r.diag.primary, "ekf");
      break;
    case RecordKind::kBaro: r.baro = BaroSample{}; r.baro.t_ns = t; r.baro.counter = n; r.baro.pressure_pa = 90000.0 + n; break;
    case RecordKind::kCount: break;
  }
  return r;
}

// Compares the payload of the record's own kind, byte for byte.
bool same(const OutputRecord& a, const OutputRecord& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case RecordKind::kImu: return std::memcmp(&a.imu, &b.imu, sizeof(ImuSample)) == 0;
    case RecordKind::kMag: return std::memcmp(&a.mag, &b.mag, sizeof(MagSample)) == 0;
    case RecordKind::kGnss: return std::memcmp(&a.gnss, &b.gnss, sizeof(GnssFix)) == 0;
    case RecordKind::kTruth: return std::memcmp(&a.truth, &b.truth, sizeof(Truth)) == 0;
    case RecordKind::kNav: return std::memcmp(&a.nav, &b.nav, sizeof(NavState)) == 0;
    case RecordKind::kDiagnostics: return std::memcmp(&a.diag, &b.diag, sizeof(Diagnostics)) == 0;
    case RecordKind::kBaro: return std::memcmp(&a.baro, &b.baro, sizeof(BaroSample)) == 0;
    case RecordKind::kCount: break;
  }
  return false;
}

constexpr RecordKind kEveryKind[] = {RecordKind::kImu, RecordKind::kMag, RecordKind::kGnss,
                                     RecordKind::kTruth, RecordKind::kNav, RecordKind::kDiagnostics,
                                     RecordKind::kBaro};

}  // namespace

TEST(SinkChannel, EveryKindComesOutAsItWentInAndInOrder) {
  SinkChannel ch("s", 64, kAllKinds);
  std::vector<OutputRecord> sent;
  for (std::uint32_t n = 0; n < 4; ++n)
    for (RecordKind k : kEveryKind) {
      sent.push_back(record(k, n));
      ASSERT_TRUE(ch.try_push(sent.back()));
    }
  OutputRecord out;
  for (const OutputRecord& want : sent) {
    ASSERT_TRUE(ch.try_pop(out));
    EXPECT_TRUE(same(out, want)) << "kind " << static_cast<int>(want.kind);
  }
  EXPECT_FALSE(ch.try_pop(out));
  EXPECT_EQ(ch.ring.pushed(), sent.size());
  EXPECT_EQ(ch.ring.popped(), sent.size());
  EXPECT_EQ(ch.dropped(), 0u);
}

TEST(SinkChannel, AFullRingRefusesAndCountsEveryKind) {
  SinkChannel ch("s", 4, kAllKinds);
  for (std::uint32_t n = 0; n < 4; ++n) ASSERT_TRUE(ch.try_push(record(RecordKind::kImu, n)));
  EXPECT_FALSE(ch.has_space(RecordKind::kImu));
  EXPECT_FALSE(ch.has_space(RecordKind::kDiagnostics));
  EXPECT_FALSE(ch.try_push(record(RecordKind::kNav, 9)));
  EXPECT_FALSE(ch.try_push(record(RecordKind::kDiagnostics, 9)));
  EXPECT_EQ(ch.dropped(), 2u);
  // The refused Diagnostics left nothing behind in its own ring: what comes out is the IMU alone.
  OutputRecord out;
  for (std::uint32_t n = 0; n < 4; ++n) {
    ASSERT_TRUE(ch.try_pop(out));
    EXPECT_TRUE(same(out, record(RecordKind::kImu, n)));
  }
  ASSERT_TRUE(ch.try_push(record(RecordKind::kDiagnostics, 5)));
  ASSERT_TRUE(ch.try_pop(out));
  EXPECT_TRUE(same(out, record(RecordKind::kDiagnostics, 5)));
}

TEST(SinkChannel, DiagnosticsBeyondTheirOwnRingAreRefusedAndCounted) {
  SinkChannel ch("s", 1024, kAllKinds);
  const std::size_t n_diag = SinkChannel::kDiagCapacity;
  for (std::uint32_t n = 0; n < n_diag; ++n) ASSERT_TRUE(ch.try_push(record(RecordKind::kDiagnostics, n)));
  EXPECT_FALSE(ch.has_space(RecordKind::kDiagnostics));
  EXPECT_TRUE(ch.has_space(RecordKind::kNav));  // the other kinds still go
  EXPECT_FALSE(ch.try_push(record(RecordKind::kDiagnostics, 99)));
  EXPECT_TRUE(ch.try_push(record(RecordKind::kNav, 1)));
  // Accounting: every offer is pushed or dropped.
  EXPECT_EQ(ch.ring.pushed() + ch.dropped(), n_diag + 2);
  EXPECT_EQ(ch.dropped(), 1u);
  OutputRecord out;
  for (std::uint32_t n = 0; n < n_diag; ++n) {
    ASSERT_TRUE(ch.try_pop(out));
    EXPECT_TRUE(same(out, record(RecordKind::kDiagnostics, n)));
  }
  ASSERT_TRUE(ch.try_pop(out));
  EXPECT_TRUE(same(out, record(RecordKind::kNav, 1)));
}

// Producer and consumer on their own threads, as the estimator and a sink are: the Diagnostics
// payload is always there when its slot is (TSan checks the ordering in make test-tsan).
TEST(SinkChannel, TwoThreadsSeeEveryRecordInOrder) {
  SinkChannel ch("s", 64, kAllKinds);
  constexpr std::uint32_t kRounds = 20000;
  std::thread producer([&] {
    for (std::uint32_t n = 0; n < kRounds; ++n) {
      const RecordKind k = n % 10 == 0 ? RecordKind::kDiagnostics : kEveryKind[n % 5];
      const OutputRecord r = record(k, n);
      while (!ch.try_push(r)) std::this_thread::yield();
    }
  });
  OutputRecord out;
  std::uint32_t bad = 0;
  for (std::uint32_t n = 0; n < kRounds;) {
    if (!ch.try_pop(out)) {
      std::this_thread::yield();
      continue;
    }
    const RecordKind k = n % 10 == 0 ? RecordKind::kDiagnostics : kEveryKind[n % 5];
    if (!same(out, record(k, n))) ++bad;
    ++n;
  }
  producer.join();
  EXPECT_EQ(bad, 0u);
  EXPECT_EQ(ch.ring.popped(), kRounds);
}
