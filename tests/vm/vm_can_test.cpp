// imu_can's kernel layer against a real SocketCAN stack: vcan0 in the test VM (tests/vm/README.md).
// The frames are put on the bus by a second CAN_RAW socket, the way the mbed's controller would
// deliver them; they are read by the plugin's own SocketCanSource and MbedFrameAssembler.
#include <gtest/gtest.h>
#include <linux/can/error.h>

#include <time.h>

#include <vector>

#include "insd/imu_io/mbed_assembler.hpp"
#include "insd/imu_io/socketcan.hpp"
#include "vm_bus.hpp"

namespace insd::imu_io {
namespace {

using vmtest::CanSender;
using vmtest::kCanInterface;

std::int64_t monotonic_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

class VmCan : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(vmtest::run(std::string("ip link set ") + kCanInterface + " up"), 0) << "vcan0 missing in the VM";
    ASSERT_TRUE(sender_.ok()) << sender_.error();
    ASSERT_TRUE(source_.open()) << source_.error();
  }

  // The next frame within max_ms, feeding the assembler and keeping every record it emits.
  CanReadStatus next(CanRx& rx, int max_ms = 1000) {
    CanReadStatus st = CanReadStatus::kTimeout;
    for (int waited = 0; waited < max_ms && st == CanReadStatus::kTimeout; waited += 50) st = source_.next(rx, 50);
    if (st == CanReadStatus::kFrame) {
      MbedFrameAssembler::Output out;
      assembler_.on_frame(rx.frame, rx.t_ns, out);
      for (int i = 0; i < out.n; ++i) records_.push_back(out.records[i]);
    }
    return st;
  }

  std::vector<ImuSample> imu_samples() const {
    std::vector<ImuSample> v;
    for (const SensorRecord& r : records_)
      if (r.kind == RecordKind::kImu) v.push_back(r.imu);
    return v;
  }

  CanSender sender_;
  SocketCanSource source_{kCanInterface, 50};
  MbedFrameAssembler assembler_;
  std::vector<SensorRecord> records_;
  const insd_mbed::Vector3 gyro_{0, 0.125f, -0.5f, 1.0f};
  const insd_mbed::Vector3 accel_{0, 0.5f, -1.0f, -9.805f};
  const insd_mbed::Vector3 mag_{0, 20.0f, -3.5f, 40.25f};
};

TEST_F(VmCan, MbedFramesArriveAsSamplesWithKernelTimestamps) {
  const std::int64_t before_ns = monotonic_ns();
  for (std::uint16_t n = 0; n < 5; ++n) ASSERT_TRUE(sender_.send_sample(n, 1000u * n, gyro_, accel_, &mag_));
  CanRx rx;
  for (int i = 0; i < 20; ++i) {
    ASSERT_EQ(next(rx), CanReadStatus::kFrame) << "frame " << i << ": " << source_.error();
    EXPECT_TRUE(rx.kernel_timestamp) << "frame " << i << " has no SO_TIMESTAMPNS stamp";
    EXPECT_GE(rx.t_ns, before_ns);
    EXPECT_LE(rx.t_ns, monotonic_ns());
  }
  const std::vector<ImuSample> imu = imu_samples();
  ASSERT_EQ(imu.size(), 5u);
  EXPECT_EQ(assembler_.stream().mag_samples, 5u);
  for (std::uint32_t i = 0; i < imu.size(); ++i) {
    EXPECT_EQ(imu[i].counter, i);
    EXPECT_NEAR(imu[i].gyro_rad_s[0], 0.125, 1e-3);
    EXPECT_NEAR(imu[i].gyro_rad_s[1], -0.5, 1e-3);
    EXPECT_NEAR(imu[i].gyro_rad_s[2], 1.0, 1e-3);
    EXPECT_NEAR(imu[i].accel_m_s2[2], -9.805, 5e-3);
  }
  for (const SensorRecord& r : records_) {
    if (r.kind == RecordKind::kMag) {
      EXPECT_NEAR(r.mag.mag_uT[2], 40.25, 0.05);
    }
  }
  EXPECT_EQ(assembler_.stream().lost_samples, 0u);
}

TEST_F(VmCan, KernelFilterKeepsForeignIdsOutOfUserSpace) {
  const std::uint8_t d[8] = {1, 2, 3, 4, 5, 6, 7, 8};
  ASSERT_TRUE(sender_.send(0x200, d, 8));                                   // another node's id
  ASSERT_TRUE(sender_.send(0x0FF, d, 8));                                   // just below the range
  ASSERT_TRUE(sender_.send(insd_mbed::kIdImuTime | CAN_EFF_FLAG, d, 8));    // extended id 0x100
  ASSERT_TRUE(sender_.send(insd_mbed::kIdImuGyro | CAN_RTR_FLAG, d, 0));    // remote request
  ASSERT_TRUE(sender_.send(insd_mbed::kIdMbedStatus, d, 8));                // ours: the only one through
  CanRx rx;
  ASSERT_EQ(next(rx), CanReadStatus::kFrame) << source_.error();
  EXPECT_EQ(rx.frame.can_id, insd_mbed::kIdMbedStatus);
  EXPECT_EQ(next(rx, 200), CanReadStatus::kTimeout) << "a further frame got through: id 0x" << std::hex << rx.frame.can_id;
  EXPECT_EQ(assembler_.stream().unknown_ids, 0u);
  EXPECT_EQ(assembler_.stream().malformed, 0u);
  EXPECT_EQ(assembler_.stream().status_frames, 1u);
}

TEST_F(VmCan, ErrorFramesOnTheBusAreCountedAsBusState) {
  std::uint8_t d[CAN_ERR_DLC] = {};
  d[1] = CAN_ERR_CRTL_RX_PASSIVE;
  ASSERT_TRUE(sender_.send(CAN_ERR_FLAG | CAN_ERR_CRTL, d, CAN_ERR_DLC));
  CanRx rx;
  ASSERT_EQ(next(rx), CanReadStatus::kFrame) << source_.error();
  EXPECT_NE(rx.frame.can_id & CAN_ERR_FLAG, 0u);
  EXPECT_EQ(assembler_.bus().error_frames, 1u);
  EXPECT_EQ(assembler_.bus().error_passive, 1u);
  EXPECT_EQ(assembler_.bus().state, CanBusState::kPassive);

  const std::uint8_t none[CAN_ERR_DLC] = {};
  ASSERT_TRUE(sender_.send(CAN_ERR_FLAG | CAN_ERR_BUSOFF, none, CAN_ERR_DLC));
  ASSERT_EQ(next(rx), CanReadStatus::kFrame) << source_.error();
  EXPECT_EQ(assembler_.bus().error_frames, 2u);
  EXPECT_EQ(assembler_.bus().bus_off, 1u);
  EXPECT_EQ(assembler_.bus().state, CanBusState::kBusOff);
  EXPECT_TRUE(imu_samples().empty());
}

TEST_F(VmCan, InterfaceDownThenUpIsReportedAndSurvived) {
  ASSERT_TRUE(sender_.send_sample(0, 0, gyro_, accel_));
  CanRx rx;
  for (int i = 0; i < 3; ++i) ASSERT_EQ(next(rx), CanReadStatus::kFrame) << source_.error();

  ASSERT_EQ(vmtest::run(std::string("ip link set ") + kCanInterface + " down"), 0);
  EXPECT_EQ(next(rx), CanReadStatus::kDown) << "the downed interface was not reported";
  // Still down: the source keeps re-opening; the kernel flags a socket bound to a downed
  // interface with ENETDOWN at bind, so each attempt reports down again, never a frame or an error.
  for (int i = 0; i < 3; ++i) {
    const CanReadStatus st = next(rx, 100);
    EXPECT_TRUE(st == CanReadStatus::kDown || st == CanReadStatus::kTimeout) << "while down: " << static_cast<int>(st);
  }
  ASSERT_EQ(vmtest::run(std::string("ip link set ") + kCanInterface + " up"), 0);

  // The mbed keeps sending; the first samples after the re-open come through.
  CanReadStatus st = CanReadStatus::kTimeout;
  for (std::uint16_t n = 1; n < 40 && st != CanReadStatus::kFrame; ++n) {
    sender_.send_sample(n, 1000u * n, gyro_, accel_);
    st = next(rx, 100);
  }
  ASSERT_EQ(st, CanReadStatus::kFrame) << "no frame after the interface came back: " << source_.error();
  EXPECT_GE(source_.reopens(), 1u);
}

TEST_F(VmCan, MissingFrameMakesItsSampleCountAsLost) {
  for (std::uint16_t n = 0; n < 6; ++n)
    ASSERT_TRUE(sender_.send_sample(n, 1000u * n, gyro_, accel_, nullptr, /*skip_gyro=*/n == 2));
  CanRx rx;
  for (int i = 0; i < 17; ++i) ASSERT_EQ(next(rx), CanReadStatus::kFrame) << "frame " << i << ": " << source_.error();
  const std::vector<ImuSample> imu = imu_samples();
  ASSERT_EQ(imu.size(), 5u);
  const std::uint32_t expected[] = {0, 1, 3, 4, 5};
  for (std::size_t i = 0; i < imu.size(); ++i) EXPECT_EQ(imu[i].counter, expected[i]);
  EXPECT_EQ(assembler_.stream().lost_samples, 1u);
  EXPECT_EQ(assembler_.stream().incomplete, 1u);
}

}  // namespace
}  // namespace insd::imu_io
