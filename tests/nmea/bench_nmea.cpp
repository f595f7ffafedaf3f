// Throughput of the NMEA path: bytes through the framer, sentences through the assembler.
//   build-<you>/bin/bench_nmea --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <string>
#include <vector>

#include "insd/nmea/fix_assembler.hpp"
#include "insd/nmea/line_framer.hpp"
#include "insd/nmea/mtk.hpp"

namespace {

// A minute of 10 Hz epochs of a typical receiver (GGA, GSA, RMC, VTG; shapes of gpsd's MTK
// captures), each with its own time so every epoch closes into a fix.
std::vector<std::string> make_epochs() {
  std::vector<std::string> out;
  for (int i = 0; i < 600; ++i) {
    char t[32];  // room for any int, so the compiler can prove no truncation
    std::snprintf(t, sizeof t, "1021%02d.%d00", i / 10, i % 10);
    const std::string time(t);
    out.push_back(insd::nmea::nmea_command("GPGGA," + time + ",5129.0623,N,00632.2910,E,1,4,1.31,29.7,M,47.4,M,,") +
                  insd::nmea::nmea_command("GPGSA,A,2,20,17,23,14,,,,,,,,,1.62,1.31,0.95") +
                  insd::nmea::nmea_command("GPRMC," + time + ",A,5129.0623,N,00632.2910,E,0.23,30.68,210211,,,A") +
                  insd::nmea::nmea_command("GPVTG,30.68,T,,M,0.23,N,0.43,K,A"));
  }
  return out;
}
const std::vector<std::string> kEpochs = make_epochs();

void BM_FramerBytes(benchmark::State& state) {
  insd::nmea::LineFramer framer;
  std::size_t lines = 0, bytes = 0, i = 0;
  for (auto _ : state) {
    const std::string& epoch = kEpochs[i++ % kEpochs.size()];
    framer.push(epoch, [&](std::string_view) { ++lines; });
    bytes += epoch.size();
  }
  benchmark::DoNotOptimize(lines);
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes));
}
BENCHMARK(BM_FramerBytes);

void BM_AssembleEpochs(benchmark::State& state) {
  insd::nmea::FixAssembler assembler;
  insd::nmea::LineFramer framer;
  std::int64_t t = 0;
  std::size_t fixes = 0, i = 0;
  for (auto _ : state) {
    t += 100'000'000;
    framer.push(kEpochs[i++ % kEpochs.size()], t, [&](std::string_view line, std::int64_t t0) { fixes += assembler.feed(line, t0).has_value(); });
    fixes += assembler.poll(t + 200'000'000).has_value();
  }
  if (static_cast<benchmark::IterationCount>(fixes) + 1 < state.iterations()) state.SkipWithError("epochs did not all give a fix");
  benchmark::DoNotOptimize(fixes);
  state.counters["epochs/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_AssembleEpochs);

}  // namespace

BENCHMARK_MAIN();
