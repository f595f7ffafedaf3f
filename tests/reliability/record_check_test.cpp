// The runtime's per-record checks: what may reach an estimator, and the time order of a stream.
#include "insd/core/record_check.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <utility>

using namespace insd;
using insd::core::RejectReason;
using insd::core::TimeGate;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

SensorRecord imu(Vec3 gyro, Vec3 accel = {0.0, 0.0, -9.81}) {
  ImuSample s;
  s.gyro_rad_s = gyro;
  s.accel_m_s2 = accel;
  return SensorRecord::of(s);
}

SensorRecord fix(double lat, double lon) {
  GnssFix f;
  f.fix_type = FixType::k3D;
  f.lat_deg = lat;
  f.lon_deg = lon;
  f.alt_hae_m = 100.0;
  return SensorRecord::of(f);
}

}  // namespace

TEST(RecordCheck, AcceptsAnOrdinaryImuSample) {
  EXPECT_EQ(core::check_record_values(imu({0.01, -0.02, 0.5})), RejectReason::kNone);
}

TEST(RecordCheck, RejectsNanAndInfInImuSamples) {
  EXPECT_EQ(core::check_record_values(imu({kNaN, 0.0, 0.0})), RejectReason::kNonFinite);
  EXPECT_EQ(core::check_record_values(imu({0.0, 0.0, 0.0}, {0.0, kInf, 0.0})), RejectReason::kNonFinite);
}

TEST(RecordCheck, RejectsMagnitudesNoSensorReads) {
  EXPECT_EQ(core::check_record_values(imu({1e6, 0.0, 0.0})), RejectReason::kOutOfRange);
  EXPECT_EQ(core::check_record_values(imu({0.0, 0.0, 0.0}, {0.0, 0.0, -1e5})), RejectReason::kOutOfRange);
  MagSample m;
  m.mag_uT = {20.0, 0.0, 1e7};
  EXPECT_EQ(core::check_record_values(SensorRecord::of(m)), RejectReason::kOutOfRange);
  // A hard manoeuvre is not garbage: 2000 deg/s and 16 g pass.
  EXPECT_EQ(core::check_record_values(imu({34.9, 0.0, 0.0}, {157.0, 0.0, 0.0})), RejectReason::kNone);
}

TEST(RecordCheck, GnssUnknownFieldsMayBeNanButAFixNeedsItsPosition) {
  GnssFix no_fix;  // everything unknown: NaN is the convention, not an error
  EXPECT_EQ(core::check_record_values(SensorRecord::of(no_fix)), RejectReason::kNone);
  EXPECT_EQ(core::check_record_values(fix(47.1, 8.5)), RejectReason::kNone);
  EXPECT_EQ(core::check_record_values(fix(kNaN, 8.5)), RejectReason::kNonFinite);
  EXPECT_EQ(core::check_record_values(fix(91.0, 8.5)), RejectReason::kOutOfRange);
  SensorRecord r = fix(47.1, 8.5);
  r.gnss.speed_m_s = kInf;
  EXPECT_EQ(core::check_record_values(r), RejectReason::kNonFinite);
}

TEST(RecordCheck, BarometerReadingsMustBeFiniteAndWithinAnyBarometersRange) {
  BaroSample b;
  b.pressure_pa = 100653.27;
  b.temperature_degc = 25.08;
  EXPECT_EQ(core::check_record_values(SensorRecord::of(b)), RejectReason::kNone);
  BaroSample everest = b;  // 8849 m: about 31 kPa, at -40 degC
  everest.pressure_pa = 31'400.0;
  everest.temperature_degc = -40.0;
  EXPECT_EQ(core::check_record_values(SensorRecord::of(everest)), RejectReason::kNone);
  for (auto [p, t] : {std::pair{kNaN, 20.0}, std::pair{100000.0, kNaN}, std::pair{kInf, 20.0}}) {
    BaroSample x = b;
    x.pressure_pa = p;
    x.temperature_degc = t;
    EXPECT_EQ(core::check_record_values(SensorRecord::of(x)), RejectReason::kNonFinite) << p << " Pa " << t << " degC";
  }
  for (auto [p, t] : {std::pair{0.0, 20.0}, std::pair{-5.0, 20.0}, std::pair{130'000.0, 20.0},
                      std::pair{100000.0, -80.0}, std::pair{100000.0, 150.0}}) {
    BaroSample x = b;
    x.pressure_pa = p;
    x.temperature_degc = t;
    EXPECT_EQ(core::check_record_values(SensorRecord::of(x)), RejectReason::kOutOfRange) << p << " Pa " << t << " degC";
  }
}

TEST(TimeGate, RejectsATimestampBehindTheStream) {
  TimeGate g;
  EXPECT_EQ(g.admit(1000), RejectReason::kNone);
  EXPECT_EQ(g.admit(2000), RejectReason::kNone);
  EXPECT_EQ(g.admit(1500), RejectReason::kTimeBackwards);
  EXPECT_EQ(g.admit(2000), RejectReason::kNone);  // equal times (IMU and mag of one instant) pass
  EXPECT_EQ(g.last_ns(), 2000);
}

TEST(TimeGate, RejectsASingleFarAheadSpikeAndGoesOn) {
  TimeGate g;
  EXPECT_EQ(g.admit(1'000'000'000), RejectReason::kNone);
  EXPECT_EQ(g.admit(1'000'000'000 + TimeGate::kFarAheadNs * 100), RejectReason::kTimeFarAhead);
  EXPECT_EQ(g.admit(1'000'000'000 + TimeGate::kFarAheadNs * 100 + 1), RejectReason::kTimeFarAhead);
  EXPECT_EQ(g.admit(1'005'000'000), RejectReason::kNone);  // the stream's own time again
  EXPECT_EQ(g.admit(1'000'000'000 + TimeGate::kFarAheadNs * 100 + 2), RejectReason::kTimeFarAhead);
  EXPECT_EQ(g.last_ns(), 1'005'000'000);
}

TEST(TimeGate, AcceptsAFarJumpThatTheNextRecordConfirms) {
  TimeGate g;
  const std::int64_t later = 1'000'000'000 + 3 * TimeGate::kFarAheadNs;
  EXPECT_EQ(g.admit(1'000'000'000), RejectReason::kNone);
  EXPECT_EQ(g.admit(later), RejectReason::kTimeFarAhead);
  EXPECT_EQ(g.admit(later + 5'000'000), RejectReason::kTimeFarAhead);
  // The third record on the new time: a real gap, the stream moved on.
  EXPECT_EQ(g.admit(later + 10'000'000), RejectReason::kNone);
  EXPECT_EQ(g.admit(later + 15'000'000), RejectReason::kNone);
  EXPECT_EQ(g.admit(1'010'000'000), RejectReason::kTimeBackwards);
}

TEST(TimeGate, GarbageTimestampsDoNotOverflow) {
  TimeGate g;
  EXPECT_EQ(g.admit(std::numeric_limits<std::int64_t>::min() + 1), RejectReason::kNone);
  EXPECT_EQ(g.admit(std::numeric_limits<std::int64_t>::max()), RejectReason::kTimeFarAhead);
}
