// bench_px4: what the px4_dds sink costs its sink thread per estimate.
//
//   BM_FillVehicleOdometry / BM_FillAuxGlobalPosition: the conversion alone.
//   BM_ConsumeNavState/no_reader: consume() of an estimate that goes out (both topics: fill +
//     dds_write), no reader matched (Cyclone serialises and drops).
//   BM_ConsumeNavState/fastdds_reader: the same with px4-fastdds-echo (Fast DDS, as PX4's agent)
//     subscribed in another process over loopback: the sink thread's real load per sample.
//
// Run: build/release/bin/bench_px4 (from the build tree, or set INSD_SOURCE_DIR/INSD_BIN_DIR).
#include <benchmark/benchmark.h>

#include "insd/px4/px4_messages.hpp"
#include "px4_test_support.hpp"

namespace {

using namespace insd;
using namespace std::chrono_literals;

void BM_FillVehicleOdometry(benchmark::State& state) {
  const NavState n = px4::test::nav_at(1, 90.0, 0.0, 30.0, 2.0);
  px4_msgs_msg_dds__VehicleOdometry_ m{};
  for (auto _ : state) {
    px4::fill_vehicle_odometry(n, 1, 2, m);
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_FillVehicleOdometry);

void BM_FillAuxGlobalPosition(benchmark::State& state) {
  const NavState n = px4::test::nav_at(1, 90.0, 0.0, 30.0, 2.0);
  px4_msgs_msg_dds__AuxGlobalPosition_ m{};
  for (auto _ : state) {
    benchmark::DoNotOptimize(px4::fill_aux_global_position(n, 1, 2, 1, m));
    benchmark::DoNotOptimize(m);
  }
}
BENCHMARK(BM_FillAuxGlobalPosition);

void BM_ConsumeNavState(benchmark::State& state, bool with_reader) {
  const std::string ns = dds::test::unique_namespace(with_reader ? "bench_r" : "bench_n");
  auto sink = px4::test::started_px4_sink(px4::test::px4_options(ns, 1000.0));
  std::unique_ptr<dds::test::Child> echo;
  if (with_reader) {
    echo = dds::test::spawn_process({dds::test::env_or("INSD_BIN_DIR", INSD_TEST_BIN_DIR) + "/px4-fastdds-echo",
                                     "--domain", std::to_string(dds::test::test_domain()), "--namespace", ns});
    const auto end = std::chrono::steady_clock::now() + 20s;
    while (sink->matched_subscriptions(px4::Px4TopicId::kVisualOdometry) == 0 && std::chrono::steady_clock::now() < end) {
      std::this_thread::sleep_for(20ms);
    }
    if (sink->matched_subscriptions(px4::Px4TopicId::kVisualOdometry) == 0) {
      state.SkipWithError("px4-fastdds-echo did not match (host build only)");
      return;
    }
  }
  NavState n = px4::test::nav_at(0, 90.0, 0.0, 30.0, 2.0);
  std::int64_t t = 0;
  for (auto _ : state) {
    t += 2'000'000;  // above the 1 kHz gate: every estimate goes out
    n.t_ns = t;
    sink->consume(px4::test::record_of(n));
  }
  state.counters["written"] = static_cast<double>(sink->counts().written);
  state.counters["failures"] = static_cast<double>(sink->counts().write_failures);
  if (echo) echo->interrupt_and_wait();
}
BENCHMARK_CAPTURE(BM_ConsumeNavState, no_reader, false)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ConsumeNavState, fastdds_reader, true)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
