// bench_dds: what publishing on DDS costs and how late a sample arrives in another process.
//
//   BM_ConsumeImu / BM_ConsumeNavState / BM_ConsumeDiagnostics: CPU time of one consume() (convert
//     + dds_write) with a subscriber attached in another process, i.e. the sink thread's load.
//   BM_LoopbackLatency/<rate_hz>: the sink publishes IMU samples at that rate for a few seconds;
//     insd-echo --stats in another process reports, per sample, acquisition stamp -> reception
//     (the stamp is CLOCK_REALTIME at acquisition, the same clock as the reception time).
//     Counters p50_us, p99_us, max_us; received/sent.
//   .../secure: the same with DDS Security on both sides (test PKI made at start, nav_state and
//     imu encrypted and signed; governance of deploy/dds-security/make-test-pki.sh), for its cost.
//   BM_DdsperfRoundTrip/<rate_hz>: Cyclone's own ddsperf ping/pong over the same loopback config in
//     the same run, for comparison: its round trip (two one-way trips) p50/p99/max.
//
// Run: build-<x>/bin/bench_dds (set INSD_SOURCE_DIR/INSD_BIN_DIR or run from the build tree).
#include <signal.h>

#include <cstdio>
#include <fstream>

#include <benchmark/benchmark.h>

#include "../dds_security/security_support.hpp"

namespace {

using namespace insd::dds::test;
using namespace std::chrono_literals;

bool parse_stats(const std::string& line, double& p50, double& p99, double& max, double& received) {
  std::size_t at = 0;
  received = number_after(line, "\"received\":");
  p50 = number_after(line, "\"stamp_age_ms\":{\"p50\":", 0, &at);
  p99 = number_after(line, "\"p99\":", at, &at);
  max = number_after(line, "\"max\":", at);
  return !std::isnan(received) && !std::isnan(p50) && !std::isnan(p99) && !std::isnan(max);
}

// A sink on `ns`, or with `secure` on the test PKI's namespace as identity insd (all topics).
std::unique_ptr<insd::dds::DdsSink> bench_sink(const std::string& ns, bool secure = false) {
  toml::table o = secure ? secure_sink_options() : sink_options(ns);
  if (secure) o.erase("topics");
  return started_sink(o);
}

// insd-echo on the bench's namespace, as the authorised subscriber when `secure`.
std::unique_ptr<Child> bench_echo(const std::string& ns, bool secure, std::vector<std::string> args) {
  std::vector<std::string> all = {"--namespace", secure ? pki().ns : ns};
  if (secure) all.insert(all.end(), {"--security-dir", pki().dir, "--identity", "subscriber"});
  all.insert(all.end(), args.begin(), args.end());
  return spawn_echo(all);
}

// Waits until the sink's writer of `topic` has matched a reader (the handshake of a secure pair
// takes longer than plain discovery); false after `limit`.
bool wait_matched(const insd::dds::DdsSink& sink, const char* topic, std::chrono::milliseconds limit) {
  const auto id = insd::dds::topic_by_key(topic);
  const auto end = std::chrono::steady_clock::now() + limit;
  while (sink.matched_subscriptions(*id) == 0) {
    if (std::chrono::steady_clock::now() >= end) return false;
    std::this_thread::sleep_for(20ms);
  }
  return true;
}

// A secure run needs the PKI (openssl and Cyclone's security plugins): false and skipped without.
bool pki_ready(benchmark::State& state, bool secure) {
  if (!secure) return true;
  if (!pki().skip_reason.empty() || pki().dir.empty()) {
    state.SkipWithError(pki().skip_reason.empty() ? "no test PKI" : pki().skip_reason.c_str());
    return false;
  }
  return true;
}

void BM_LoopbackLatency(benchmark::State& state) {
  const auto rate_hz = static_cast<int>(state.range(0));
  const bool secure = state.range(1) != 0;
  if (!pki_ready(state, secure)) return;
  const std::string ns = unique_namespace("lat" + std::to_string(rate_hz));
  auto sink = bench_sink(ns, secure);
  constexpr double kSeconds = 5.0;
  for (auto _ : state) {
    auto echo = bench_echo(ns, secure, {"--topic", "imu", "--stats", "--json", "--duration", std::to_string(kSeconds + 2.0)});
    if (!wait_matched(*sink, "imu", 15s)) {
      state.SkipWithError("insd-echo never matched the imu writer");
      return;
    }
    std::this_thread::sleep_for(500ms);  // the reader side settles too
    const auto period = std::chrono::nanoseconds(1'000'000'000 / rate_hz);
    auto next = std::chrono::steady_clock::now();
    const auto end = next + std::chrono::milliseconds(static_cast<int>(kSeconds * 1000));
    std::uint32_t sent = 0;
    while (next < end) {
      std::this_thread::sleep_until(next);
      sink->consume(imu_record(mono_now_ns(), sent++));
      next += period;
    }
    echo->wait_for(10s);
    double p50 = 0, p99 = 0, max = 0, received = 0;
    bool found = false;
    for (const auto& l : echo->lines()) found = found || parse_stats(l, p50, p99, max, received);
    if (!found) {
      state.SkipWithError("insd-echo --stats reported nothing");
      return;
    }
    state.SetIterationTime(kSeconds);
    state.counters["p50_us"] = p50 * 1e3;
    state.counters["p99_us"] = p99 * 1e3;
    state.counters["max_us"] = max * 1e3;
    // The first samples went out before matching completed: received can be a little below sent.
    state.counters["received"] = received;
    state.counters["sent"] = sent;
  }
}
BENCHMARK(BM_LoopbackLatency)
    ->ArgNames({"rate_hz", "secure"})
    ->Args({100, 0})
    ->Args({1000, 0})
    ->Args({100, 1})
    ->Args({1000, 1})
    ->Iterations(1)
    ->UseManualTime()
    ->Unit(benchmark::kSecond);

// ddsperf's round-trip line: "... 50% 41.679us 90% 54.743us 99% 110.079us max 461.952us cnt 995".
void BM_DdsperfRoundTrip(benchmark::State& state) {
  const std::string rate = std::to_string(state.range(0)) + "Hz";
  const std::string domain = std::to_string(test_domain());
  const std::string uri = "CYCLONEDDS_URI=file://" + loopback_config();
  for (auto _ : state) {
    const std::string pong = "env " + uri + " ddsperf -i " + domain + " -D 7 pong >/dev/null 2>&1 &";
    if (std::system(pong.c_str()) != 0) {
      state.SkipWithError("cannot start ddsperf pong");
      return;
    }
    std::this_thread::sleep_for(500ms);
    const std::string ping = "env " + uri + " ddsperf -i " + domain + " -D 5 ping " + rate + " 2>/dev/null";
    FILE* p = popen(ping.c_str(), "r");
    if (p == nullptr) {
      state.SkipWithError("cannot run ddsperf ping (cyclonedds-tools installed?)");
      return;
    }
    double p50 = 0, p99 = 0, max = 0, cnt = 0;
    char buf[512];
    while (std::fgets(buf, sizeof buf, p) != nullptr) {
      const std::string line = buf;
      std::size_t at = 0;
      const double l50 = number_after(line, " 50% ", 0, &at);
      if (std::isnan(l50)) continue;
      const double l99 = number_after(line, " 99% ", at, &at);
      const double lmax = number_after(line, " max ", at, &at);
      const double lcnt = number_after(line, " cnt ", at);
      if (std::isnan(l99) || std::isnan(lmax) || std::isnan(lcnt)) continue;
      p50 = l50;  // keep the last full second
      p99 = l99;
      max = lmax;
      cnt = lcnt;
    }
    pclose(p);
    std::this_thread::sleep_for(2500ms);  // let pong run out
    if (cnt == 0) {
      state.SkipWithError("ddsperf reported no round trips");
      return;
    }
    state.SetIterationTime(5.0);
    state.counters["rtt_p50_us"] = p50;
    state.counters["rtt_p99_us"] = p99;
    state.counters["rtt_max_us"] = max;
    state.counters["roundtrips_last_s"] = cnt;
  }
}
BENCHMARK(BM_DdsperfRoundTrip)->Arg(100)->Arg(1000)->Iterations(1)->UseManualTime()->Unit(benchmark::kSecond);

// The CPU cost of one consume() with a live subscriber in another process.
template <typename MakeRecord>
void consume_cost(benchmark::State& state, const char* topic, MakeRecord make) {
  const bool secure = state.range(0) != 0;
  if (!pki_ready(state, secure)) return;
  const std::string ns = unique_namespace(std::string("cpu_") + topic);
  auto sink = bench_sink(ns, secure);
  auto echo = bench_echo(ns, secure, {"--topic", topic, "--stats", "--json", "--duration", "600"});
  if (!wait_matched(*sink, topic, 15s)) {
    state.SkipWithError("insd-echo never matched the writer");
    return;
  }
  std::uint32_t i = 0;
  for (auto _ : state) {
    sink->consume(make(mono_now_ns(), i++));
  }
  state.counters["write_failures"] = static_cast<double>(sink->counts().write_failures);
  kill(echo->pid, SIGTERM);
  echo->wait_for(5s);
}

void BM_ConsumeImu(benchmark::State& state) {
  consume_cost(state, "imu", [](std::int64_t t, std::uint32_t i) { return imu_record(t, i); });
}
void BM_ConsumeNavState(benchmark::State& state) {
  consume_cost(state, "nav_state", [](std::int64_t t, std::uint32_t) { return nav_record(t); });
}
void BM_ConsumeDiagnostics(benchmark::State& state) {
  consume_cost(state, "diagnostics", [](std::int64_t t, std::uint32_t) { return diag_record(t); });
}
BENCHMARK(BM_ConsumeImu)->ArgName("secure")->Arg(0)->Arg(1);
BENCHMARK(BM_ConsumeNavState)->ArgName("secure")->Arg(0)->Arg(1);
BENCHMARK(BM_ConsumeDiagnostics)->ArgName("secure")->Arg(0);

}  // namespace

BENCHMARK_MAIN();
