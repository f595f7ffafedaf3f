// bench_px4_latency: how long a px4_dds sample takes from the sink thread to a subscriber, beside
// what Cyclone's own ddsperf measures on the same machine in the same run.
//
//   1. px4_dds -> a subscriber in another process: this process is insd's sink thread
//      (Px4Sink::consume, as insd's sink thread calls it: fill, serialise, dds_write of both
//      topics). The subscriber is px4-fastdds-echo (Fast DDS, as PX4's uXRCE-DDS agent), then
//      this binary again as a Cyclone subscriber (`--cyclone-subscriber`: the same DDS as
//      ddsperf, so the two rows differ by what insd adds). Best effort, loopback, rate_hz (50).
//      The estimate's time is "now" when it is handed over, so VehicleOdometry.timestamp_sample
//      (us of CLOCK_REALTIME) is the hand-over instant; the subscriber notes CLOCK_REALTIME when
//      its listener takes the sample. Latency = take - hand-over (1 us resolution: the message's).
//   2. ddsperf ping/pong on a domain of its own, same QoS (best effort), 128-byte samples (the
//      VehicleOdometry is 112 bytes of payload), the same rate: Cyclone on both ends; round trip / 2
//      is Cyclone's one-way latency on this machine.
// Prints the medians and tails, and the ratio of the medians. The machine's load is in both.
//
// Run: build/release/bin/bench_px4_latency [samples [rate_hz]] (default 500 at 50 Hz, px4_dds's
// default rate: 2 x 10 s, + 6 s of ddsperf at the same rate).
#include <time.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <regex>
#include <sstream>

#include "insd/dds/topics.hpp"
#include "insd/px4/px4_topics.hpp"
#include "px4_test_support.hpp"

namespace {

using namespace insd;
using namespace std::chrono_literals;

struct Spread {
  double median = 0.0, p90 = 0.0, p99 = 0.0, max = 0.0;
  std::size_t n = 0;
};

Spread spread_of(std::vector<double> v) {
  Spread s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  auto at = [&](double q) { return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))]; };
  return {at(0.5), at(0.9), at(0.99), v.back(), v.size()};
}

volatile std::sig_atomic_t g_stop = 0;

// The Cyclone subscriber (this binary with --cyclone-subscriber DOMAIN NAMESPACE): a reader of
// vehicle_visual_odometry with PX4's reader QoS on the loopback, its listener printing
// `recv odom <CLOCK_REALTIME ns> <timestamp_sample>` per sample, until SIGINT.
int cyclone_subscriber(int domain, const std::string& ns) {
  std::signal(SIGINT, [](int) { g_stop = 1; });
  const dds_entity_t d = dds_create_domain(static_cast<dds_domainid_t>(domain), ("file://" + dds::test::loopback_config()).c_str());
  const dds_entity_t participant = dds_create_participant(static_cast<dds_domainid_t>(domain), nullptr, nullptr);
  const std::string name = px4::px4_topic_name(ns, "vehicle_visual_odometry", 0);
  const dds_entity_t topic = dds_create_topic(participant, &px4_msgs_msg_dds__VehicleOdometry__desc, name.c_str(), nullptr, nullptr);
  dds_qos_t* qos = dds::make_qos(dds::QosSettings{.reliable = false, .keep_all = false, .depth = 100});
  dds_listener_t* listener = dds_create_listener(nullptr);
  dds_lset_data_available(listener, [](dds_entity_t reader, void*) {
    px4_msgs_msg_dds__VehicleOdometry_ m{};
    void* samples[1] = {&m};
    dds_sample_info_t info;
    while (dds_take(reader, samples, &info, 1, 1) == 1) {
      const long long taken_ns = static_cast<long long>(dds::realtime_now_ns());
      if (info.valid_data) std::printf("recv odom %lld %llu\n", taken_ns, static_cast<unsigned long long>(m.timestamp_sample));
    }
    std::fflush(stdout);
  });
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, listener);
  dds_delete_qos(qos);
  dds_delete_listener(listener);
  if (d < 0 || reader < 0) return 1;
  while (g_stop == 0) std::this_thread::sleep_for(20ms);
  dds_delete(d);
  return 0;
}

// px4_dds -> the subscriber started by `subscriber_args` (it gets --domain N --namespace NS
// appended), `samples` estimates at rate_hz after a warm-up of 25.
struct Run {
  Spread latency_us;
  Spread consume_us;      // wall time of consume() on the sink thread, same samples
  Spread consume_cpu_us;  // its CPU time (the rest of the wall time: preempted or waiting)
};

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e6 + static_cast<double>(ts.tv_nsec) / 1e3;
}

Run px4_to_subscriber(std::vector<std::string> subscriber_args, int samples, int rate_hz) {
  const std::string ns = dds::test::unique_namespace("latency" + std::to_string(subscriber_args.size()));
  auto sink = px4::test::started_px4_sink(px4::test::px4_options(ns, 1000.0));
  subscriber_args.insert(subscriber_args.end(), {"--domain", std::to_string(dds::test::test_domain()), "--namespace", ns});
  auto echo = dds::test::spawn_process(subscriber_args);
  const auto end = std::chrono::steady_clock::now() + 20s;
  while (sink->matched_subscriptions(px4::Px4TopicId::kVisualOdometry) == 0 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(20ms);
  if (sink->matched_subscriptions(px4::Px4TopicId::kVisualOdometry) == 0) {
    std::fprintf(stderr, "bench_px4_latency: %s never matched\n", subscriber_args[0].c_str());
    std::exit(1);
  }
  NavState n = px4::test::nav_at(0, 90.0, 0.0, 30.0, 2.0);
  std::uint64_t first_measured_us = 0;
  std::vector<double> consume_us, consume_cpu_us;
  auto next = std::chrono::steady_clock::now();
  const auto period = std::chrono::microseconds(1'000'000 / rate_hz);
  for (int i = -25; i < samples; ++i) {
    next += period;
    std::this_thread::sleep_until(next);
    n.t_ns = dds::monotonic_now_ns();
    // The warm-up's last sample is a period older than the first measured one.
    if (i == 0) first_measured_us = static_cast<std::uint64_t>(dds::realtime_now_ns() / 1000) - 1'000'000 / rate_hz / 4;
    const double cpu0_us = thread_cpu_us();
    sink->consume(px4::test::record_of(n));
    if (i >= 0) {
      consume_us.push_back(static_cast<double>(dds::monotonic_now_ns() - n.t_ns) / 1000.0);
      consume_cpu_us.push_back(thread_cpu_us() - cpu0_us);
    }
  }
  std::this_thread::sleep_for(500ms);
  echo->interrupt_and_wait();
  std::vector<double> latency_us;
  for (const std::string& l : echo->lines()) {
    unsigned long long taken_ns = 0, sample_us = 0;
    if (std::sscanf(l.c_str(), "recv odom %llu %llu", &taken_ns, &sample_us) != 2 || sample_us < first_measured_us) continue;
    latency_us.push_back(static_cast<double>(taken_ns) / 1000.0 - static_cast<double>(sample_us));
  }
  if (latency_us.size() < static_cast<std::size_t>(samples) * 9 / 10)
    std::fprintf(stderr, "bench_px4_latency: only %zu of %d samples received\n", latency_us.size(), samples);
  return {spread_of(latency_us), spread_of(consume_us), spread_of(consume_cpu_us)};
}

// ddsperf ping/pong (best effort, 128 B, rate_hz) for `seconds`: the per-second round-trip lines'
// 50 %, 90 % and 99 % values, halved; the median of each over the seconds.
Spread ddsperf_one_way(int seconds, int rate_hz) {
  const std::string domain = std::to_string(dds::test::test_domain() + 1);
  setenv("CYCLONEDDS_URI", ("file://" + dds::test::loopback_config()).c_str(), 1);
  auto pong = dds::test::spawn_process({"/usr/bin/ddsperf", "-u", "-i", domain, "-D", std::to_string(seconds + 3), "pong"},
                                       true, true);
  std::this_thread::sleep_for(500ms);
  auto ping = dds::test::spawn_process(
      {"/usr/bin/ddsperf", "-u", "-i", domain, "-D", std::to_string(seconds), "ping", std::to_string(rate_hz) + "Hz", "size", "128"}, true, true);
  ping->wait_for(std::chrono::seconds(seconds + 10));
  pong->interrupt_and_wait();
  const std::regex line(R"(size 128 mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us 90% ([0-9.]+)us 99% ([0-9.]+)us max ([0-9.]+)us cnt ([0-9]+))");
  std::vector<double> p50, p90, p99, mx;
  std::size_t count = 0;
  for (const std::string& l : ping->lines()) {
    std::smatch m;
    if (!std::regex_search(l, m, line)) continue;
    p50.push_back(std::stod(m[1]) / 2.0);
    p90.push_back(std::stod(m[2]) / 2.0);
    p99.push_back(std::stod(m[3]) / 2.0);
    mx.push_back(std::stod(m[4]) / 2.0);
    count += std::stoul(m[5]);
  }
  if (p50.empty()) {
    std::fprintf(stderr, "bench_px4_latency: ddsperf gave no round trips (is cyclonedds-tools installed?)\n");
    std::exit(1);
  }
  return {spread_of(p50).median, spread_of(p90).median, spread_of(p99).median, spread_of(mx).max, count};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--cyclone-subscriber") {
    int domain = 0;
    std::string ns;
    for (int i = 2; i + 1 < argc; i += 2) {
      if (std::string(argv[i]) == "--domain") domain = std::atoi(argv[i + 1]);
      if (std::string(argv[i]) == "--namespace") ns = argv[i + 1];
    }
    return cyclone_subscriber(domain, ns);
  }
  const int samples = argc > 1 ? std::max(50, std::atoi(argv[1])) : 500;
  const int rate_hz = argc > 2 ? std::clamp(std::atoi(argv[2]), 1, 1000) : 50;
  const Run fastdds = px4_to_subscriber(
      {dds::test::env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/px4-fastdds-echo", "--receipt", "1"}, samples, rate_hz);
  const Run cyclone = px4_to_subscriber({"/proc/self/exe", "--cyclone-subscriber"}, samples, rate_hz);
  const Spread perf = ddsperf_one_way(6, rate_hz);
  std::printf("sample-to-subscriber latency on the loopback, best effort, %d Hz (us)\n", rate_hz);
  std::printf("%-60s %8s %8s %8s %8s %6s\n", "", "median", "p90", "p99", "max", "n");
  auto row = [](const char* what, const Spread& s) {
    std::printf("%-60s %8.1f %8.1f %8.1f %8.1f %6zu\n", what, s.median, s.p90, s.p99, s.max, s.n);
  };
  row("px4_dds consume() -> Fast DDS listener (PX4's agent's DDS)", fastdds.latency_us);
  row("px4_dds consume() -> Cyclone listener", cyclone.latency_us);
  row("ddsperf ping/pong 128 B, Cyclone both ends (round trip / 2)", perf);
  row("  (consume() itself, wall, on the sink thread: Fast DDS run)", fastdds.consume_us);
  row("  (consume() itself, wall, on the sink thread: Cyclone run)", cyclone.consume_us);
  row("  (consume() itself, CPU: Fast DDS run)", fastdds.consume_cpu_us);
  row("  (consume() itself, CPU: Cyclone run)", cyclone.consume_cpu_us);
  std::printf("medians: px4_dds->Cyclone / ddsperf %.2f, px4_dds->Fast DDS / ddsperf %.2f\n",
              perf.median > 0.0 ? cyclone.latency_us.median / perf.median : 0.0,
              perf.median > 0.0 ? fastdds.latency_us.median / perf.median : 0.0);
  return 0;
}
