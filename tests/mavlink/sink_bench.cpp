// Per-sample cost of the MAVLink output on the sink thread: building the ODOMETRY payload from a
// NavState, framing it (truncation + CRC), and the whole consume() of the sink sending it by UDP
// to a socket on the loopback (rate_hz = 100, so every estimate is sent). Figures are printed by
// Google Benchmark; compare them with each other, measured in one run.
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <string>

#include <benchmark/benchmark.h>
#include <toml++/toml.h>

#include "insd/mavlink/frame.hpp"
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

void BM_SinkConsumeUdpLoopback(benchmark::State& state) {
  const int rx = socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  bind(rx, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
  socklen_t len = sizeof(addr);
  getsockname(rx, reinterpret_cast<sockaddr*>(&addr), &len);
  const toml::table options = toml::parse("port = " + std::to_string(ntohs(addr.sin_port)) + "\nrate_hz = 100.0\n");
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
  sink.stop();
  close(rx);
}
BENCHMARK(BM_SinkConsumeUdpLoopback);

}  // namespace

BENCHMARK_MAIN();
