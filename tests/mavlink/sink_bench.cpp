// Per-sample cost of the MAVLink output on the sink thread: building the ODOMETRY and GPS_INPUT
// payloads from a NavState, framing them (truncation + CRC), and the whole consume() of the sink
// sending by UDP to a socket on the loopback (rate_hz = 100, so every estimate is sent; with
// GPS_INPUT on at 50 Hz, every other estimate sends one too). Figures are printed by
// Google Benchmark; compare them with each other, measured in one run.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include <benchmark/benchmark.h>
#include <toml++/toml.h>

#include "insd/mavlink/frame.hpp"
#include "insd/mavlink_sink/gps_input.hpp"
#include "insd/mavlink_sink/mavlink_sink.hpp"
#include "insd/mavlink_sink/odometry.hpp"
#include "nav_fixture.hpp"

namespace {

using namespace insd;

void BM_OdometryPayload(benchmark::State& state) {
  const NavState nav = mavlink_test::valid_nav(1'000'000, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {10.0, 20.0, -15.0});
  for (auto _ : state) benchmark::DoNotOptimize(mavlink_sink::odometry_payload(nav));
}
BENCHMARK(BM_OdometryPayload);

void BM_OdometryPayloadAndFrame(benchmark::State& state) {
  const NavState nav = mavlink_test::valid_nav(1'000'000, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {10.0, 20.0, -15.0});
  std::array<std::uint8_t, mavlink::kMaxFrameLength> out{};
  std::uint8_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(mavlink::encode(mavlink_sink::odometry_payload(nav), mavlink::Address{1, 197}, seq++, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_OdometryPayloadAndFrame);

void BM_GpsInputPayloadAndFrame(benchmark::State& state) {
  NavState nav = mavlink_test::valid_nav(1'000'000, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {10.0, 20.0, -15.0});
  nav.lat_deg = 47.4;
  nav.lon_deg = 8.5;
  nav.alt_msl_m = 500.0;
  nav.utc_ns = 1'704'067'200'000'000'000;
  GnssFix fix;
  fix.hdop = 0.9f;
  fix.satellites = 12;
  std::array<std::uint8_t, mavlink::kMaxFrameLength> out{};
  std::uint8_t seq = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        mavlink::encode(mavlink_sink::gps_input_payload(nav, &fix, 0), mavlink::Address{1, 197}, seq++, out));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GpsInputPayloadAndFrame);

void BM_SinkConsumeUdpLoopback(benchmark::State& state, bool gps_input) {
  const int rx = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(rx, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(rx, reinterpret_cast<sockaddr*>(&addr), &len);
  const toml::table options = toml::parse("port = " + std::to_string(ntohs(addr.sin_port)) + "\nrate_hz = 100.0\n" +
                                          (gps_input ? "gps_input = true\ngps_input_rate_hz = 50.0\n" : ""));
  mavlink_sink::MavlinkSink sink;
  (void)sink.configure(PluginConfig{options, "sink[0] mavlink", "", SiteInfo{}});
  (void)sink.start();
  OutputRecord r;
  r.kind = RecordKind::kNav;
  r.nav = mavlink_test::valid_nav(0, 30.0, 0.0, 90.0, {0.0, 4.0, -2.0}, {10.0, 20.0, -15.0});
  std::uint8_t drain[512];
  for (auto _ : state) {
    r.nav.t_ns += 10'000'000;  // 100 Hz: every one is due
    sink.consume(r);
    state.PauseTiming();
    while (recv(rx, drain, sizeof(drain), 0) > 0) {
    }
    state.ResumeTiming();
  }
  state.counters["frames_sent"] = static_cast<double>(sink.counters().frames_sent);
  state.counters["gps_input"] = static_cast<double>(sink.gps_inputs_sent());
  sink.stop();
  close(rx);
}
BENCHMARK_CAPTURE(BM_SinkConsumeUdpLoopback, odometry, false);
BENCHMARK_CAPTURE(BM_SinkConsumeUdpLoopback, odometry_and_gps_input_50hz, true);

}  // namespace

BENCHMARK_MAIN();
