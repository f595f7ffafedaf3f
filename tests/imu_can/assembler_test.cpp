// Assembly of the mbed's frames into samples: complete samples, lost, reordered and duplicated
// frames, counter wrap and mbed restart, magnetometer frames, and error-frame classification.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "insd/imu_io/mbed_assembler.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

using imu_io::CanBusState;
using imu_io::MbedFrameAssembler;

constexpr std::int64_t kStart_ns = 5'000'000'000;
constexpr std::uint32_t kPeriod_us = 10'000;  // 100 Hz

struct Harness {
  MbedFrameAssembler a;
  std::vector<SensorRecord> out;
  std::int64_t rx_ns = kStart_ns;
  void feed(const can_frame& f) {
    MbedFrameAssembler::Output o;
    a.on_frame(f, rx_ns, o);
    out.insert(out.end(), o.records, o.records + o.n);
  }
  void feed(const std::vector<can_frame>& frames) {
    for (const auto& f : frames) feed(f);
  }
  // Sample n at 100 Hz, received 300 us after it was taken.
  static MbedSample sample(std::uint16_t n) {
    MbedSample s;
    s.counter = n;
    s.time_us = 1'000'000u + n * kPeriod_us;
    s.gyro_rad_s = {0.001 * n, 0.0, 0.0};
    return s;
  }
  void feed_sample(std::uint16_t n) {
    rx_ns = kStart_ns + static_cast<std::int64_t>(n) * kPeriod_us * 1000 + 300'000;
    feed(frames_of(sample(n)));
  }
  std::vector<ImuSample> imu() const {
    std::vector<ImuSample> v;
    for (const auto& r : out)
      if (r.kind == RecordKind::kImu) v.push_back(r.imu);
    return v;
  }
};

TEST(MbedAssembler, ThreeFramesWithOneCounterMakeOneSample) {
  Harness h;
  auto s = Harness::sample(7);
  s.gyro_rad_s = {0.5, -1.0, 2.0};
  s.accel_m_s2 = {0.0, 0.1, -9.81};
  const auto frames = frames_of(s);
  h.feed(frames[0]);
  h.feed(frames[1]);
  EXPECT_TRUE(h.out.empty()) << "no sample before its accelerometer frame";
  h.feed(frames[2]);
  ASSERT_EQ(h.out.size(), 1u);
  const ImuSample& imu = h.out[0].imu;
  EXPECT_EQ(imu.counter, 7u);
  EXPECT_NEAR(imu.gyro_rad_s[1], -1.0, 0.0005);
  EXPECT_NEAR(imu.accel_m_s2[2], -9.81, 0.0025);
  EXPECT_EQ(imu.flags, kImuGyroValid | kImuAccelValid);
  EXPECT_LE(imu.t_ns, h.rx_ns) << "a sample is never stamped after it was received";
}

TEST(MbedAssembler, FramesOfOneSampleMayArriveInAnyOrder) {
  Harness h;
  auto frames = frames_of(Harness::sample(1));
  std::reverse(frames.begin(), frames.end());
  h.feed(frames);
  ASSERT_EQ(h.imu().size(), 1u);
  EXPECT_NEAR(h.imu()[0].gyro_rad_s[0], 0.001, 0.0005);
}

TEST(MbedAssembler, CountsLostSamplesFromCounterGaps) {
  Harness h;
  for (std::uint16_t n : std::initializer_list<std::uint16_t>{10, 11, 14, 15}) h.feed_sample(n);
  const auto imu = h.imu();
  ASSERT_EQ(imu.size(), 4u);
  EXPECT_EQ(h.a.stream().lost_samples, 2u);
  EXPECT_EQ(imu[2].counter - imu[1].counter, 3u);
}

TEST(MbedAssembler, AbandonsASampleWithALostFrameInsteadOfMergingIt) {
  Harness h;
  h.feed_sample(1);
  auto broken = frames_of(Harness::sample(2));
  broken.erase(broken.begin() + 1);  // its gyro frame was lost
  h.feed(broken);
  h.feed_sample(3);
  const auto imu = h.imu();
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[1].counter, 3u);
  EXPECT_NEAR(imu[1].gyro_rad_s[0], 0.003, 0.0005) << "sample 3 keeps its own gyro";
  EXPECT_EQ(h.a.stream().incomplete, 1u);
  EXPECT_EQ(h.a.stream().lost_samples, 1u);
}

TEST(MbedAssembler, DropsAFrameThatArrivesAfterItsSampleWasPassed) {
  Harness h;
  auto late = frames_of(Harness::sample(1));
  h.feed(late[0]);
  h.feed(late[1]);
  h.feed_sample(2);  // sample 2 completes first: sample 1 is abandoned
  h.feed(late[2]);   // its accelerometer frame comes too late
  const auto imu = h.imu();
  ASSERT_EQ(imu.size(), 1u);
  EXPECT_EQ(imu[0].counter, 2u);
  EXPECT_EQ(h.a.stream().out_of_order, 1u);
}

TEST(MbedAssembler, InterleavedSamplesCompleteInCounterOrder) {
  Harness h;
  const auto a = frames_of(Harness::sample(1)), b = frames_of(Harness::sample(2));
  h.feed(a[0]);
  h.feed(b[0]);
  h.feed(a[1]);
  h.feed(b[1]);
  h.feed(a[2]);
  h.feed(b[2]);
  const auto imu = h.imu();
  ASSERT_EQ(imu.size(), 2u);
  EXPECT_EQ(imu[0].counter, 1u);
  EXPECT_EQ(imu[1].counter, 2u);
  EXPECT_LE(imu[0].t_ns, imu[1].t_ns);
}

TEST(MbedAssembler, DropsADuplicateFrame) {
  Harness h;
  auto frames = frames_of(Harness::sample(4));
  auto bad_gyro = frames[1];
  bad_gyro.data[2] ^= 0x40;  // a second gyro frame with the same counter and other data
  h.feed(frames[0]);
  h.feed(frames[1]);
  h.feed(bad_gyro);
  h.feed(frames[2]);
  ASSERT_EQ(h.imu().size(), 1u);
  EXPECT_EQ(h.a.stream().duplicates, 1u);
  EXPECT_NEAR(h.imu()[0].gyro_rad_s[0], 0.004, 0.0005);
}

TEST(MbedAssembler, CounterWrapContinuesTheThirtyTwoBitCounter) {
  Harness h;
  for (std::uint16_t n : std::initializer_list<std::uint16_t>{65534, 65535, 0, 1}) h.feed_sample(n);
  const auto imu = h.imu();
  ASSERT_EQ(imu.size(), 4u);
  EXPECT_EQ(imu[2].counter, 65536u);
  EXPECT_EQ(imu[3].counter, 65537u);
  EXPECT_EQ(h.a.stream().lost_samples, 0u);
  for (std::size_t i = 1; i < imu.size(); ++i) EXPECT_GE(imu[i].t_ns, imu[i - 1].t_ns);
}

TEST(MbedAssembler, AJumpOfTheCounterIsAResyncNotThousandsOfLostSamples) {
  Harness h;
  h.feed_sample(100);
  h.feed_sample(30000);  // the mbed restarted with another counter
  EXPECT_EQ(h.a.stream().resyncs, 1u);
  EXPECT_EQ(h.a.stream().lost_samples, 0u);
  EXPECT_EQ(h.imu().size(), 2u);
}

TEST(MbedAssembler, AnnouncedMagnetometerFrameMakesAMagSampleAtTheSampleTime) {
  Harness h;
  auto s = Harness::sample(3);
  s.mag_uT = Vec3{21.0, -4.0, 43.5};
  h.feed(frames_of(s));
  ASSERT_EQ(h.out.size(), 2u);
  ASSERT_EQ(h.out[1].kind, RecordKind::kMag);
  EXPECT_EQ(h.out[1].mag.t_ns, h.out[0].imu.t_ns);
  EXPECT_NEAR(h.out[1].mag.mag_uT[2], 43.5, 0.025);
  EXPECT_EQ(h.out[1].mag.counter, 3u);
}

TEST(MbedAssembler, MagnetometerFrameLostBeforeTheNextSampleIsCounted) {
  Harness h;
  auto s = Harness::sample(3);
  s.mag_uT = Vec3{1.0, 2.0, 3.0};
  auto frames = frames_of(s);
  frames.pop_back();  // MAG lost
  h.feed(frames);
  h.feed_sample(4);
  EXPECT_EQ(h.imu().size(), 2u);
  EXPECT_EQ(h.a.stream().mag_samples, 0u);
  EXPECT_EQ(h.a.stream().mag_lost, 1u);
}

TEST(MbedAssembler, AnnouncedBarometerFrameMakesABaroSampleAtTheSampleTime) {
  Harness h;
  auto s = Harness::sample(5);
  s.mag_uT = Vec3{21.0, -4.0, 43.5};
  s.baro = {{100653.27, 25.08}};
  h.feed(frames_of(s));
  ASSERT_EQ(h.out.size(), 3u);
  EXPECT_EQ(h.out[1].kind, RecordKind::kMag);
  ASSERT_EQ(h.out[2].kind, RecordKind::kBaro);
  const BaroSample& b = h.out[2].baro;
  EXPECT_EQ(b.t_ns, h.out[0].imu.t_ns);
  EXPECT_NEAR(b.pressure_pa, 100653.27, 0.005) << "0.01 Pa steps";
  EXPECT_NEAR(b.temperature_degc, 25.08, 0.005);
  EXPECT_EQ(b.counter, 5u) << "the IMU sample's counter, as for the magnetometer";
  EXPECT_EQ(b.flags, kBaroValid);
  EXPECT_EQ(h.a.stream().baro_samples, 1u);
}

TEST(MbedAssembler, ABarometerFrameAfterTheImuFramesStillJoinsItsSample) {
  Harness h;
  auto s = Harness::sample(8);
  s.baro = {{95000.5, -10.0}};
  auto frames = frames_of(s);
  std::swap(frames[2], frames[3]);  // BARO before ACCEL: still its sample
  h.feed(frames);
  ASSERT_EQ(h.out.size(), 2u);
  EXPECT_EQ(h.out[0].kind, RecordKind::kImu);
  EXPECT_EQ(h.out[1].kind, RecordKind::kBaro);

  Harness late;
  s.counter = 9;
  frames = frames_of(s);
  late.feed(std::vector<can_frame>(frames.begin(), frames.begin() + 3));
  ASSERT_EQ(late.out.size(), 1u) << "the IMU sample leaves at once";
  late.feed(frames[3]);
  ASSERT_EQ(late.out.size(), 2u);
  EXPECT_EQ(late.out[1].kind, RecordKind::kBaro);
  EXPECT_EQ(late.out[1].baro.t_ns, late.out[0].imu.t_ns);
  late.feed(frames[3]);
  EXPECT_EQ(late.a.stream().baro_samples, 1u) << "a repeated frame is not a second reading";
}

TEST(MbedAssembler, BarometerFrameLostBeforeTheNextSampleIsCountedApartFromTheMagnetometer) {
  Harness h;
  auto s = Harness::sample(3);
  s.mag_uT = Vec3{1.0, 2.0, 3.0};
  s.baro = {{100000.0, 20.0}};
  auto frames = frames_of(s);
  frames.pop_back();  // BARO lost, MAG arrived
  h.feed(frames);
  h.feed_sample(4);
  EXPECT_EQ(h.imu().size(), 2u);
  EXPECT_EQ(h.a.stream().mag_samples, 1u);
  EXPECT_EQ(h.a.stream().mag_lost, 0u);
  EXPECT_EQ(h.a.stream().baro_samples, 0u);
  EXPECT_EQ(h.a.stream().baro_lost, 1u);
}

TEST(MbedAssembler, RejectsWrongLengthRemoteAndExtendedFramesOnItsIds) {
  Harness h;
  auto frames = frames_of(Harness::sample(1));
  can_frame short_frame = frames[1];
  short_frame.len = 6;
  can_frame rtr = frames[1];
  rtr.can_id |= CAN_RTR_FLAG;
  can_frame ext = frames[1];
  ext.can_id |= CAN_EFF_FLAG;
  can_frame other{};
  other.can_id = 0x321;
  other.len = 8;
  h.feed(short_frame);
  h.feed(rtr);
  h.feed(ext);
  h.feed(other);
  EXPECT_EQ(h.a.stream().malformed, 3u);
  EXPECT_EQ(h.a.stream().unknown_ids, 1u);
  EXPECT_TRUE(h.out.empty());
}

TEST(MbedAssembler, ClassifiesErrorFramesIntoBusState) {
  Harness h;
  h.feed(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_WARNING));
  EXPECT_EQ(h.a.bus().state, CanBusState::kWarning);
  h.feed(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_TX_PASSIVE));
  EXPECT_EQ(h.a.bus().state, CanBusState::kPassive);
  h.feed(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_OVERFLOW));
  h.feed(error_frame(CAN_ERR_PROT | CAN_ERR_BUSERROR));
  h.feed(error_frame(CAN_ERR_ACK));
  h.feed(error_frame(CAN_ERR_BUSOFF));
  EXPECT_EQ(h.a.bus().state, CanBusState::kBusOff);
  h.feed(error_frame(CAN_ERR_RESTARTED));
  EXPECT_EQ(h.a.bus().state, CanBusState::kActive);
  const auto& b = h.a.bus();
  EXPECT_EQ(b.error_frames, 7u);
  EXPECT_EQ(b.error_warning, 1u);
  EXPECT_EQ(b.error_passive, 1u);
  EXPECT_EQ(b.controller_overflow, 1u);
  EXPECT_EQ(b.protocol_errors, 1u);
  EXPECT_EQ(b.bus_errors, 1u);
  EXPECT_EQ(b.no_ack, 1u);
  EXPECT_EQ(b.bus_off, 1u);
  EXPECT_EQ(b.restarts, 1u);
  EXPECT_TRUE(h.out.empty());
}

TEST(MbedAssembler, DecodesTheHeartbeat) {
  Harness h;
  h.feed(status_frame(4200, insd_mbed::kFaultMag, 3));
  h.feed(status_frame(5200, 0, 2));
  EXPECT_EQ(h.a.stream().status_frames, 2u);
  EXPECT_EQ(h.a.stream().mbed_tx_dropped, 5u);
  EXPECT_EQ(h.a.stream().last_status.uptime_ms, 5200u);
  EXPECT_EQ(h.a.stream().last_status.state, insd_mbed::kStateRunning);
  EXPECT_EQ(h.a.stream().last_status_t_ns, h.rx_ns);
}

TEST(MbedAssembler, PassesSaturationFlagsFromTheTimeFrame) {
  Harness h;
  auto frames = frames_of(Harness::sample(1));
  insd_mbed::SampleTime t;
  insd_mbed::decode_sample_time(frames[0].data, 8, t);
  t.gyro_saturated = true;
  insd_mbed::encode_sample_time(t, frames[0].data);
  h.feed(frames);
  ASSERT_EQ(h.imu().size(), 1u);
  EXPECT_TRUE(h.imu()[0].flags & kImuGyroSaturated);
  EXPECT_FALSE(h.imu()[0].flags & kImuAccelSaturated);
}

}  // namespace
}  // namespace insd::test
