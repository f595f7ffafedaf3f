// The mavlink sink end to end on this host: over UDP on the loopback and over a serial link
// through a pseudo-terminal, decoded by node-mavlink; and a link that is missing or closed is
// reported once per outage and reopened with back-off while the sink keeps consuming.
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "../support/output_record.hpp"
#include "insd/mavlink_sink/mavlink_sink.hpp"
#include "nav_fixture.hpp"
#include "node_decoder.hpp"
#include "pty.hpp"

namespace insd::mavlink_test {
namespace {

using mavlink_sink::MavlinkSink;

Status configure(MavlinkSink& sink, const std::string& text) {
  return test::configure_from_text(sink, text, "sink[0] mavlink");
}

// One second of a 100 Hz estimator (data time from t0_ns), yawing 90 deg, rolled 30 deg,
// climbing; the first record is still initialising.
void feed_one_second(MavlinkSink& sink, std::int64_t t0_ns) {
  for (int i = 0; i < 100; ++i) {
    OutputRecord r = test::output_of(valid_nav(t0_ns + i * 10'000'000LL, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {1.0 * i, 2.0, -3.0}));
    if (i == 0 && t0_ns == 0) r.nav.health = kHealthInitialising;
    sink.consume(r);
  }
}

void check_stream(const DecodeResult& r, std::size_t odometry_expected) {
  EXPECT_EQ(r.summary.number("crc_errors"), 0);
  EXPECT_EQ(r.summary.number("invalid"), 0);
  const auto odometry = r.named("ODOMETRY");
  EXPECT_EQ(odometry.size(), odometry_expected);
  EXPECT_GE(r.named("HEARTBEAT").size(), 1u);
  for (const Decoded& d : odometry) {
    EXPECT_EQ(d.number("frame_id"), 20);
    EXPECT_EQ(d.number("child_frame_id"), 12);
    EXPECT_EQ(d.number("compid"), 197);
    EXPECT_EQ(d.number("reset_counter"), 7);
    EXPECT_NEAR(d.number("vx"), 4.0, 1e-5);
  }
  // Sequence numbers run on without a gap across both messages.
  for (std::size_t i = 1; i < r.packets.size(); ++i)
    EXPECT_EQ(static_cast<int>(r.packets[i].number("seq")), (static_cast<int>(r.packets[i - 1].number("seq")) + 1) % 256);
}

// A UDP socket on the loopback standing in for the flight controller (or mavlink-router).
struct UdpReceiver {
  int fd = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  std::uint16_t port = 0;
  UdpReceiver() {
    EXPECT_GE(fd, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    socklen_t len = sizeof(addr);
    EXPECT_EQ(getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len), 0);
    port = ntohs(addr.sin_port);
  }
  ~UdpReceiver() { close(fd); }
  std::vector<std::uint8_t> received() const {
    std::vector<std::uint8_t> bytes;
    std::uint8_t datagram[512];
    for (ssize_t n; (n = recv(fd, datagram, sizeof(datagram), 0)) > 0;) bytes.insert(bytes.end(), datagram, datagram + n);
    return bytes;
  }
  std::string options() const { return "transport = \"udp\"\nhost = \"127.0.0.1\"\nport = " + std::to_string(port) + "\n"; }
};

TEST(MavlinkSink, UdpOnLoopbackAt30Hz) {
  UdpReceiver rx;
  MavlinkSink sink;
  ASSERT_TRUE(configure(sink, rx.options() + "rate_hz = 30.0\n"));
  EXPECT_EQ(sink.wanted_kinds(), kind_bit(RecordKind::kNav));  // no GNSS records unless GPS_INPUT is on
  ASSERT_TRUE(sink.start());
  feed_one_second(sink, 0);
  sink.flush();
  const DecodeResult r = decode_with_node(rx.received());
  check_stream(r, 30);  // 100 estimates over 0.99 s at 30 Hz (the initialising one not sent)
  EXPECT_TRUE(r.named("GPS_INPUT").empty()) << "GPS_INPUT is off by default";
  const auto odometry = r.named("ODOMETRY");
  ASSERT_FALSE(odometry.empty());
  EXPECT_EQ(odometry.front().number("time_usec"), 10'000);  // the first valid estimate, t = 10 ms
  EXPECT_EQ(odometry.back().number("x"), 98.0);
  EXPECT_EQ(sink.counters().outages, 0u);
  sink.stop();
}

TEST(MavlinkSink, GpsInputWhenTurnedOnWithTheReceiversGeometry) {
  UdpReceiver rx;
  MavlinkSink sink;
  ASSERT_TRUE(configure(sink, rx.options() + "rate_hz = 30.0\ngps_input = true\ngps_input_rate_hz = 5.0\ngps_id = 1\n"));
  EXPECT_NE(sink.wanted_kinds() & kind_bit(RecordKind::kGnss), 0u);
  ASSERT_TRUE(sink.start());
  OutputRecord fix;
  fix.kind = RecordKind::kGnss;
  fix.gnss = GnssFix{};
  fix.gnss.hdop = 0.8f;
  fix.gnss.satellites = 14;
  sink.consume(fix);
  for (int i = 0; i < 100; ++i) {
    OutputRecord r = test::output_of(valid_nav(i * 10'000'000LL, 0.0, 0.0, 0.0, {4.0, 0.0, 0.0}, {0.04 * i, 0.0, 0.0}));
    r.nav.lat_deg = 47.0;
    r.nav.lon_deg = 8.0 + 1e-7 * i;
    r.nav.alt_msl_m = 400.0;
    sink.consume(r);
  }
  const DecodeResult r = decode_with_node(rx.received());
  check_stream(r, 30);
  const auto gps = r.named("GPS_INPUT");
  // 5 Hz on the estimate's clock (dds::RateGate: slots 200 ms apart, each open a quarter period
  // early): t = 0, 150, 350, 550, 750, 950 ms of the 0.99 s fed.
  ASSERT_EQ(gps.size(), 6u);
  for (const Decoded& d : gps) {
    EXPECT_EQ(d.number("gps_id"), 1);
    EXPECT_EQ(d.number("fix_type"), 3);
    EXPECT_EQ(d.number("lat"), 470000000);
    EXPECT_NEAR(d.number("alt"), 400.0, 1e-4);
    EXPECT_NEAR(d.number("hdop"), 0.8, 1e-6);
    EXPECT_EQ(d.number("satellites_visible"), 14);
  }
  for (std::size_t i = 2; i < gps.size(); ++i)
    EXPECT_EQ(gps[i].number("lon") - gps[i - 1].number("lon"), 20) << "200 ms apart on the estimate's clock";
  EXPECT_EQ(sink.gps_inputs_sent(), 6u);
  sink.stop();
}

TEST(MavlinkSink, SerialThroughAPty) {
  Pty pty;
  MavlinkSink sink;
  ASSERT_TRUE(configure(sink, "transport = \"serial\"\ndevice = \"" + pty.slave + "\"\nbaud = 115200\nrate_hz = 10.0\n"));
  ASSERT_TRUE(sink.start());
  feed_one_second(sink, 0);
  const DecodeResult r = decode_with_node(pty.drain());
  check_stream(r, 10);
  EXPECT_EQ(sink.counters().frames_sent, sink.odometry_sent() + sink.heartbeats_sent());
  sink.stop();
}

TEST(MavlinkSink, MissingOrClosedLinkReportedOnceAndRetried) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("insd_mavlink_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path device = dir / "ttyFC";  // not there yet: the flight controller is unplugged
  MavlinkSink sink;
  ASSERT_TRUE(configure(sink, "transport = \"serial\"\ndevice = \"" + device.string() +
                                  "\"\nrate_hz = 50.0\nretry_min_s = 0.05\nretry_max_s = 0.1\n"));
  ASSERT_TRUE(sink.start());
  feed_one_second(sink, 0);
  EXPECT_EQ(sink.counters().outages, 1u);   // reported once, not per frame
  EXPECT_EQ(sink.counters().frames_sent, 0u);
  EXPECT_GT(sink.counters().frames_dropped_down, 40u);
  EXPECT_LT(sink.counters().open_attempts, 10u);  // backed off, not retried on every frame

  // Plugged in: the next attempt after the back-off opens it.
  auto pty = std::make_unique<Pty>();
  std::filesystem::create_symlink(pty->slave, device);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  feed_one_second(sink, 1'000'000'000);
  EXPECT_EQ(sink.counters().recoveries, 1u);
  const DecodeResult up = decode_with_node(pty->drain());
  EXPECT_EQ(up.summary.number("crc_errors"), 0);
  EXPECT_GE(up.named("ODOMETRY").size(), 49u);

  // Pulled out: writes fail (EIO), reported once more, and it comes back on a new port.
  // The device's name goes with it, as udev removes a USB adapter's: a name dangling into
  // /dev/pts would reach whichever program (a test beside this one) opens a pty next.
  pty->close_master();
  std::filesystem::remove(device);
  feed_one_second(sink, 2'000'000'000);
  EXPECT_EQ(sink.counters().outages, 2u);
  auto pty2 = std::make_unique<Pty>();
  std::filesystem::create_symlink(pty2->slave, device);
  std::this_thread::sleep_for(std::chrono::milliseconds(150));
  feed_one_second(sink, 3'000'000'000);
  EXPECT_EQ(sink.counters().recoveries, 2u);
  EXPECT_GE(decode_with_node(pty2->drain()).named("ODOMETRY").size(), 49u);
  sink.stop();
  std::filesystem::remove_all(dir);
}

TEST(MavlinkSink, SerialNeedsADeviceAndATermiosBaud) {
  MavlinkSink sink;
  EXPECT_FALSE(configure(sink, "transport = \"serial\"\n"));
  EXPECT_FALSE(configure(sink, "transport = \"serial\"\ndevice = \"/dev/null\"\nbaud = 12345\n"));
}

}  // namespace
}  // namespace insd::mavlink_test
