// Throughput of the sim source in lockstep: simulated seconds produced per wall second, with
// the default sensor errors, direct GPS fixes or GPS through NMEA text and the parser.
#include <benchmark/benchmark.h>

#include "sim_fixture.hpp"

namespace {

class NullContext final : public insd::SourceContext {
 public:
  bool push(const insd::SensorRecord& r) override {
    benchmark::DoNotOptimize(r);
    ++pushed;
    return true;
  }
  void count_malformed(std::uint64_t) override {}
  void advance_watermark(std::int64_t) override {}
  bool stop_requested() const override { return false; }
  bool lockstep() const override { return true; }
  std::uint16_t source_id() const override { return 0; }
  std::int64_t now_ns() const override { return insd::monotonic_ns(); }
  std::size_t pushed = 0;
};

void run_sim(benchmark::State& state, const char* gps) {
  insd::sim::SimSource sim;
  const insd::Status st = insd::sim::testing::configure(
      sim, std::string("speed = \"max\"\nduration_s = 60.0\n") + gps);
  if (!st) {
    state.SkipWithError(st.message().c_str());
    return;
  }
  std::size_t records = 0;
  for (auto _ : state) {
    NullContext ctx;
    benchmark::DoNotOptimize(sim.run(ctx));
    records += ctx.pushed;
  }
  state.counters["sim_s_per_s"] =
      benchmark::Counter(60.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["records_per_s"] =
      benchmark::Counter(static_cast<double>(records), benchmark::Counter::kIsRate);
}

void BM_SimDirectGps(benchmark::State& state) { run_sim(state, "gps_via_nmea = false\n"); }
void BM_SimNmeaGps(benchmark::State& state) { run_sim(state, "gps_via_nmea = true\n"); }

BENCHMARK(BM_SimDirectGps)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimNmeaGps)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
