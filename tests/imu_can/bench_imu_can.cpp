// Throughput of the CAN decode path: frames through the assembler, and candump line parsing.
// Run: build/release/bin/bench_imu_can
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "insd/imu_io/candump.hpp"
#include "insd/imu_io/mbed_assembler.hpp"
#include "mbed_traffic.hpp"

namespace {

void BM_AssembleSample(benchmark::State& state) {
  std::vector<std::vector<can_frame>> samples;
  for (std::uint16_t n = 0; n < 1024; ++n) {
    auto s = insd::test::mbed_sample(n, n * 5000u);
    if (n % 4 == 0) s.mag_uT = insd::Vec3{20.0, 1.0, 44.0};
    samples.push_back(insd::test::frames_of(s));
  }
  insd::imu_io::MbedFrameAssembler a;
  insd::imu_io::MbedFrameAssembler::Output out;
  std::int64_t rx = 1'000'000'000;
  std::size_t i = 0;
  for (auto _ : state) {
    for (const can_frame& f : samples[i++ % samples.size()]) {
      rx += 1'250'000;
      a.on_frame(f, rx, out);
    }
    benchmark::DoNotOptimize(out.n);
  }
  state.SetItemsProcessed(state.iterations());  // samples
}
BENCHMARK(BM_AssembleSample);

void BM_ParseCandumpLine(benchmark::State& state) {
  const std::string line = "(1700000000.123456) can0 101#EFBE0A00F6FF1E00";
  insd::imu_io::CandumpLine out;
  std::string why;
  for (auto _ : state) benchmark::DoNotOptimize(insd::imu_io::parse_candump_line(line, out, why));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ParseCandumpLine);

}  // namespace

BENCHMARK_MAIN();
