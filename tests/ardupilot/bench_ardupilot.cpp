// bench_ardupilot: what the ardupilot_dds sink costs its sink thread per estimate.
//
//   BM_FillOdomTransform: the conversion alone (NavState -> odom -> base_link in ArduPilot's frames).
//   BM_ConsumeNavState: consume() of an estimate that goes out (fill + dds_write on rt/ap/tf), no
//     reader matched (Cyclone serialises and drops), the rate gate open for every estimate.
// The other outputs' figures: bench_px4 (px4_dds), bench_mavlink (mavlink), bench_dds (dds).
#include <benchmark/benchmark.h>

#include "../dds/dds_test_support.hpp"
#include "../px4/px4_test_support.hpp"
#include "insd/ardupilot/ardupilot_sink.hpp"
#include "insd/ardupilot/ardupilot_tf.hpp"

namespace {

using namespace insd;

void BM_FillOdomTransform(benchmark::State& state) {
  const NavState n = px4::test::nav_at(1, 90.0, 0.0, 30.0, 2.0);
  geometry_msgs_msg_dds__TransformStamped_ ts{};
  tf2_msgs_msg_dds__TFMessage_ msg{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(ardupilot::fill_odom_transform(n, 1'700'000'000'000'000'000, ts, msg));
    benchmark::DoNotOptimize(ts);
  }
}
BENCHMARK(BM_FillOdomTransform);

void BM_ConsumeNavState(benchmark::State& state) {
  toml::table o;
  o.insert("domain", dds::test::test_domain());
  o.insert("rate_hz", 1000.0);
  o.insert("cyclone_config", dds::test::loopback_config());
  ardupilot::ArduPilotSink sink;
  if (!sink.configure(PluginConfig{o, "ardupilot_dds", "", {}}) || !sink.start()) {
    state.SkipWithError("the ardupilot_dds sink did not start");
    return;
  }
  NavState n = px4::test::nav_at(0, 90.0, 0.0, 30.0, 2.0);
  for (auto _ : state) {
    n.t_ns += 2'000'000;  // above the 1 kHz gate: every estimate goes out
    sink.consume(px4::test::record_of(n));
  }
  state.counters["written"] = static_cast<double>(sink.counts().written);
  sink.stop();
}
BENCHMARK(BM_ConsumeNavState)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
