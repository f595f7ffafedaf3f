// The sim source's run behaviour: reproducibility, ordering, lockstep end, real-time pacing.
#include <cstring>

#include <gtest/gtest.h>

#include "sim_fixture.hpp"

namespace insd::sim {
namespace {

using testing::CollectingContext;
using testing::configure;
using testing::run_max;

bool same_bytes(const SensorRecord& a, const SensorRecord& b) {
  if (a.kind != b.kind) return false;
  switch (a.kind) {
    case RecordKind::kImu: return std::memcmp(&a.imu, &b.imu, sizeof a.imu) == 0;
    case RecordKind::kMag: return std::memcmp(&a.mag, &b.mag, sizeof a.mag) == 0;
    case RecordKind::kGnss: {
      const GnssFix &x = a.gnss, &y = b.gnss;  // field by field: the struct has padding
      return x.t_ns == y.t_ns && x.utc_ns == y.utc_ns && x.lat_deg == y.lat_deg && x.lon_deg == y.lon_deg &&
             x.alt_hae_m == y.alt_hae_m && x.alt_msl_m == y.alt_msl_m &&
             std::memcmp(&x.speed_m_s, &y.speed_m_s, sizeof(double)) == 0 &&
             std::memcmp(&x.course_deg, &y.course_deg, sizeof(double)) == 0 && x.hdop == y.hdop &&
             x.fix_type == y.fix_type && x.satellites == y.satellites && x.flags == y.flags;
    }
    default:  // Truth has tail padding, whose bytes are not part of the record: compare fields
      return a.truth.t_ns == b.truth.t_ns && a.truth.q_nb == b.truth.q_nb && a.truth.p_ned_m == b.truth.p_ned_m &&
             a.truth.v_ned_m_s == b.truth.v_ned_m_s && a.truth.flags == b.truth.flags &&
             a.truth.source_id == b.truth.source_id;
  }
}

TEST(SimSource, SameRandomSeedGivesBitIdenticalRecords) {
  const std::vector<SensorRecord> a = run_max("duration_s = 20.0\nrandom_seed = 42\n");
  const std::vector<SensorRecord> b = run_max("duration_s = 20.0\nrandom_seed = 42\n");
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 4000u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_TRUE(same_bytes(a[i], b[i])) << "record " << i << " differs";
  }
}

TEST(SimSource, DifferentRandomSeedsGiveDifferentNoise) {
  const std::vector<SensorRecord> a = run_max("duration_s = 1.0\nrandom_seed = 1\n");
  const std::vector<SensorRecord> b = run_max("duration_s = 1.0\nrandom_seed = 2\n");
  ASSERT_EQ(a.size(), b.size());
  std::size_t differing_imu = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].kind == RecordKind::kImu && !same_bytes(a[i], b[i])) ++differing_imu;
  }
  EXPECT_GT(differing_imu, 90u);
}

TEST(SimSource, PushesInTimestampOrderWithTruthBeforeItsImuSample) {
  const std::vector<SensorRecord> recs = run_max("duration_s = 5.0\nmag_rate_hz = 75.0\n");
  ASSERT_FALSE(recs.empty());
  for (std::size_t i = 1; i < recs.size(); ++i) {
    ASSERT_LE(recs[i - 1].t_ns(), recs[i].t_ns()) << "record " << i << " goes back in time";
    if (recs[i].kind == RecordKind::kImu) {
      ASSERT_EQ(recs[i - 1].kind, RecordKind::kTruth);
      ASSERT_EQ(recs[i - 1].t_ns(), recs[i].t_ns());
    }
  }
}

TEST(SimSource, LockstepRunEndsAfterDuration) {
  SimSource sim;
  ASSERT_TRUE(configure(sim, "speed = \"max\"\nduration_s = 2.5\n").is_ok());
  EXPECT_TRUE(sim.as_fast_as_possible());
  CollectingContext ctx(true);
  ASSERT_TRUE(sim.run(ctx).is_ok());
  EXPECT_EQ(ctx.count<RecordKind::kImu>(), 250u);
  EXPECT_EQ(ctx.count<RecordKind::kTruth>(), 250u);
  EXPECT_EQ(ctx.count<RecordKind::kMag>(), 250u);
  EXPECT_EQ(ctx.count<RecordKind::kGnss>(), 13u);  // t = 0, 0.2, ..., 2.4 s
  EXPECT_EQ(ctx.records.front().t_ns(), SimSource::kLockstepBase_ns);
  EXPECT_LT(ctx.records.back().t_ns(), SimSource::kLockstepBase_ns + 2'500'000'000);
}

TEST(SimSource, LockstepWithoutDurationStillEnds) {
  SimSource sim;
  ASSERT_TRUE(configure(sim, "speed = \"max\"\n").is_ok());
  EXPECT_EQ(sim.end_time_ns(), 300'000'000'000);
  SimSource realtime;
  ASSERT_TRUE(configure(realtime, "speed = 1.0\n").is_ok());
  EXPECT_FALSE(realtime.as_fast_as_possible());
  EXPECT_EQ(realtime.end_time_ns(), std::numeric_limits<std::int64_t>::max());
}

TEST(SimSource, LockstepStopsWhenPushIsRefused) {
  CollectingContext ctx(true);
  ctx.refuse_after = 10;  // lockstep: false means the service is stopping
  SimSource sim;
  ASSERT_TRUE(configure(sim, "speed = \"max\"\nduration_s = 100.0\n").is_ok());
  ASSERT_TRUE(sim.run(ctx).is_ok());
  EXPECT_EQ(ctx.records.size(), 10u);
}

TEST(SimSource, RealTimeRunPacesRecordsOnTheMonotonicClock) {
  SimSource sim;
  ASSERT_TRUE(configure(sim, "speed = 1.0\nduration_s = 0.5\n").is_ok());
  CollectingContext ctx(false);
  const std::int64_t start = insd::monotonic_ns();
  ASSERT_TRUE(sim.run(ctx).is_ok());
  const double elapsed_s = static_cast<double>(insd::monotonic_ns() - start) * 1e-9;
  EXPECT_EQ(ctx.count<RecordKind::kImu>(), 50u);
  EXPECT_GE(elapsed_s, 0.45);  // paced, not dumped at once
  EXPECT_LT(elapsed_s, 5.0);   // generous: the machine is shared
  // Stamps are monotonic time: none is pushed before its own timestamp.
  for (std::size_t i = 0; i < ctx.records.size(); ++i) {
    ASSERT_GE(ctx.push_times_ns[i], ctx.records[i].t_ns());
  }
}

TEST(SimSource, RealTimeRunReturnsWhenStopIsRequested) {
  SimSource sim;
  ASSERT_TRUE(configure(sim, "speed = 1.0\nduration_s = 0.0\n").is_ok());
  CollectingContext ctx(false);
  ctx.stop_after = 20;
  ASSERT_TRUE(sim.run(ctx).is_ok());
  // It finishes the instant it is in (truth, IMU, mag, GPS at most), then returns.
  EXPECT_GE(ctx.records.size(), 20u);
  EXPECT_LE(ctx.records.size(), 23u);
}

TEST(SimSource, RecordsCarryTheSourceIdAndCounters) {
  const std::vector<SensorRecord> recs = run_max("duration_s = 0.5\n");
  std::uint32_t expected_counter = 0;
  for (const SensorRecord& r : recs) {
    if (r.kind == RecordKind::kImu) {
      EXPECT_EQ(r.imu.source_id, 3);
      EXPECT_EQ(r.imu.counter, expected_counter++);
    }
    if (r.kind == RecordKind::kTruth) {
      EXPECT_EQ(r.truth.source_id, 3);
    }
  }
}

TEST(SimSourceConfig, RejectsATurnWithoutYawRate) {
  SimSource sim;
  const Status st = configure(sim, "course = [{kind = \"turn\", duration_s = 5.0}]\n");
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("course[0]"), std::string::npos) << st.message();
  EXPECT_NE(st.message().find("yaw_rate_deg_s"), std::string::npos) << st.message();
}

TEST(SimSourceConfig, RejectsAnUnknownSegmentKind) {
  SimSource sim;
  const Status st = configure(sim, "course = [{kind = \"jump\", duration_s = 5.0}]\n");
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("jump"), std::string::npos) << st.message();
}

TEST(SimSourceConfig, RejectsASingularSoftIronMatrix) {
  SimSource sim;
  const Status st = configure(sim, "mag_soft_iron = [[1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]\n");
  ASSERT_FALSE(st.is_ok());
  EXPECT_NE(st.message().find("mag_soft_iron"), std::string::npos) << st.message();
}

TEST(SimSourceConfig, RejectsAMalformedStartUtc) {
  SimSource sim;
  EXPECT_FALSE(configure(sim, "start_utc = \"yesterday\"\n").is_ok());
}

TEST(SimSourceConfig, SiteInfoCarriesTheReferenceFieldAndItsDeclination) {
  SimSource sim;
  ASSERT_TRUE(configure(sim, "mag_field_ned_uT = [20.0, 2.0, 30.0]\n").is_ok());
  const SiteInfo site = sim.site_info();
  EXPECT_DOUBLE_EQ(site.field_ned_uT[0], 20.0);
  EXPECT_DOUBLE_EQ(site.field_ned_uT[2], 30.0);
  EXPECT_NEAR(site.declination_rad, std::atan2(2.0, 20.0), 1e-12);
  EXPECT_EQ(site.body_frame, BodyFrame::kFrd);
  SimSource configured;
  ASSERT_TRUE(configure(configured, "declination_deg = 0.0\n").is_ok());
  EXPECT_EQ(configured.site_info().declination_rad, 0.0);
}

}  // namespace
}  // namespace insd::sim
