// Real struct can_frames through a socketpair(AF_UNIX, SOCK_SEQPACKET) into the same read path
// the CAN_RAW socket uses (read_can_frame on an fd), and on through the source loop.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <thread>

#include "../imu_i2c/fake_source_context.hpp"
#include "insd/imu_io/can_acquisition.hpp"
#include "insd/imu_io/can_frame_source.hpp"
#include "insd/imu_io/monotonic_clock.hpp"
#include "mbed_traffic.hpp"

namespace insd::test {
namespace {

using imu_io::CanReadStatus;
using imu_io::CanRx;

struct SocketPair {
  int fds[2] = {-1, -1};
  SocketPair() { EXPECT_EQ(socketpair(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0, fds), 0); }
  ~SocketPair() {
    for (int fd : fds)
      if (fd >= 0) close(fd);
  }
  void send(const can_frame& f) const { ASSERT_EQ(write(fds[1], &f, sizeof f), static_cast<ssize_t>(sizeof f)); }
  void close_writer() {
    close(fds[1]);
    fds[1] = -1;
  }
};

TEST(CanFdReader, ReadsAFrameWithAMonotonicReceiveTime) {
  SocketPair p;
  imu_io::enable_rx_timestamps(p.fds[0]);
  const auto frames = frames_of(mbed_sample(9, 77));
  const std::int64_t before = imu_io::monotonic_now_ns();
  p.send(frames[1]);
  CanRx rx;
  std::string error;
  ASSERT_EQ(imu_io::read_can_frame(p.fds[0], 1000, rx, error), CanReadStatus::kFrame) << error;
  EXPECT_EQ(rx.frame.can_id, insd_mbed::kIdImuGyro);
  EXPECT_EQ(rx.frame.len, 8);
  EXPECT_EQ(0, std::memcmp(rx.frame.data, frames[1].data, 8));
  EXPECT_GE(rx.t_ns, before - 1'000'000) << "kernel stamp moved to CLOCK_MONOTONIC";
  EXPECT_LE(rx.t_ns, imu_io::monotonic_now_ns());
}

TEST(CanFdReader, TimesOutWhenNothingArrives) {
  SocketPair p;
  CanRx rx;
  std::string error;
  EXPECT_EQ(imu_io::read_can_frame(p.fds[0], 10, rx, error), CanReadStatus::kTimeout);
}

TEST(CanFdReader, ReportsADatagramOfTheWrongSizeAsMalformed) {
  SocketPair p;
  const char junk[5] = {1, 2, 3, 4, 5};
  ASSERT_EQ(write(p.fds[1], junk, sizeof junk), 5);
  unsigned char fd_frame[72] = {};  // a CAN FD frame is larger than a classic one
  ASSERT_EQ(write(p.fds[1], fd_frame, sizeof fd_frame), 72);
  CanRx rx;
  std::string error;
  EXPECT_EQ(imu_io::read_can_frame(p.fds[0], 100, rx, error), CanReadStatus::kMalformed);
  EXPECT_EQ(imu_io::read_can_frame(p.fds[0], 100, rx, error), CanReadStatus::kMalformed);
}

TEST(CanFdReader, ReportsTheEndWhenThePeerCloses) {
  SocketPair p;
  p.close_writer();
  CanRx rx;
  std::string error;
  EXPECT_EQ(imu_io::read_can_frame(p.fds[0], 100, rx, error), CanReadStatus::kEnd);
}

TEST(CanAcquisition, TurnsSocketTrafficWithErrorFramesIntoSamples) {
  SocketPair p;
  for (std::uint16_t n = 0; n < 20; ++n) {
    MbedSample s = mbed_sample(n, 1'000'000u + n * 5000u);
    if (n % 4 == 0) s.mag_uT = Vec3{20.0, 0.0, 45.0};
    if (n % 5 == 1) s.baro = {{100653.27 - n, 25.08}};  // samples 1, 6, 11, 16
    auto frames = frames_of(s);
    if (n == 7) frames.erase(frames.begin() + 2);  // a lost accelerometer frame
    for (const auto& f : frames) p.send(f);
    if (n == 10) {
      p.send(error_frame(CAN_ERR_CRTL, CAN_ERR_CRTL_RX_PASSIVE));
      p.send(error_frame(CAN_ERR_BUSOFF));
      p.send(error_frame(CAN_ERR_RESTARTED));
    }
  }
  p.send(status_frame(1000));
  can_frame bad = frames_of(mbed_sample(21, 0))[1];
  bad.len = 3;
  p.send(bad);
  p.close_writer();

  imu_io::FdCanSource source(p.fds[0]);
  imu_io::MbedFrameAssembler assembler;
  imu_io::CanSourceConfig config;
  config.stats_interval_s = 0.0;
  FakeSourceContext ctx;
  ASSERT_TRUE(imu_io::run_can_acquisition(ctx, source, assembler, config));

  ASSERT_EQ(ctx.imu.size(), 19u);
  EXPECT_EQ(ctx.mag.size(), 5u);
  std::vector<BaroSample> baro;
  for (const SensorRecord& r : ctx.records)
    if (r.kind == RecordKind::kBaro) baro.push_back(r.baro);
  ASSERT_EQ(baro.size(), 4u);
  for (std::size_t i = 0; i < baro.size(); ++i) {
    EXPECT_EQ(baro[i].counter, 1u + 5u * i);
    EXPECT_NEAR(baro[i].pressure_pa, 100653.27 - baro[i].counter, 0.005);
    EXPECT_EQ(baro[i].source_id, ctx.source_id());
  }
  EXPECT_EQ(assembler.stream().lost_samples, 1u);
  EXPECT_EQ(assembler.bus().bus_off, 1u);
  EXPECT_EQ(assembler.bus().error_passive, 1u);
  EXPECT_EQ(assembler.bus().restarts, 1u);
  EXPECT_EQ(ctx.malformed, 1u) << "the 3-byte frame reached the diagnostics";
  for (std::size_t i = 1; i < ctx.records.size(); ++i) EXPECT_GE(ctx.records[i].t_ns(), ctx.records[i - 1].t_ns());
  for (const auto& s : ctx.imu) EXPECT_EQ(s.source_id, ctx.source_id());
}

}  // namespace
}  // namespace insd::test
