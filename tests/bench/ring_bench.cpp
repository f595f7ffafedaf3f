// Ring benchmarks: insd's SpscRing against boost::lockfree::spsc_queue, in the same binary.
//   build/release/bin/bench_ring
// Push+pop on one thread (the cost per record with the cache lines hot), and throughput between
// two threads (the real use: a source thread and the estimator thread).
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdint>
#include <thread>

#include <boost/lockfree/spsc_queue.hpp>

#include "insd/core/spsc_ring.hpp"
#include "insd/records.hpp"

namespace {

constexpr std::size_t kCapacity = 1024;

template <class T>
void BM_InsdRingPushPop(benchmark::State& state) {
  insd::core::SpscRing<T> ring(kCapacity);
  T value{};
  for (auto _ : state) {
    ring.try_push(value);
    ring.try_pop(value);
    benchmark::DoNotOptimize(value);
  }
  state.SetItemsProcessed(state.iterations());
}

template <class T>
void BM_BoostSpscPushPop(benchmark::State& state) {
  boost::lockfree::spsc_queue<T, boost::lockfree::capacity<kCapacity>> q;
  T value{};
  for (auto _ : state) {
    q.push(value);
    q.pop(value);
    benchmark::DoNotOptimize(value);
  }
  state.SetItemsProcessed(state.iterations());
}

constexpr std::uint64_t kPerRun = 1 << 20;

template <class Push, class Pop>
void two_threads(benchmark::State& state, Push&& push, Pop&& pop) {
  for (auto _ : state) {
    std::thread producer([&] {
      for (std::uint64_t i = 0; i < kPerRun; ++i)
        while (!push(i)) {
        }
    });
    std::uint64_t got = 0, v = 0;
    while (got < kPerRun)
      if (pop(v)) ++got;
    producer.join();
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kPerRun));
}

void BM_InsdRingTwoThreads(benchmark::State& state) {
  insd::core::SpscRing<std::uint64_t> ring(kCapacity);
  two_threads(state, [&](std::uint64_t i) { return ring.has_space() && ring.try_push(i); },
              [&](std::uint64_t& v) { return ring.try_pop(v); });
}

void BM_BoostSpscTwoThreads(benchmark::State& state) {
  boost::lockfree::spsc_queue<std::uint64_t, boost::lockfree::capacity<kCapacity>> q;
  two_threads(state, [&](std::uint64_t i) { return q.push(i); }, [&](std::uint64_t& v) { return q.pop(v); });
}

}  // namespace

BENCHMARK_TEMPLATE(BM_InsdRingPushPop, std::uint64_t);
BENCHMARK_TEMPLATE(BM_BoostSpscPushPop, std::uint64_t);
BENCHMARK_TEMPLATE(BM_InsdRingPushPop, insd::SensorRecord);
BENCHMARK_TEMPLATE(BM_BoostSpscPushPop, insd::SensorRecord);
BENCHMARK(BM_InsdRingTwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BoostSpscTwoThreads)->UseRealTime()->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
