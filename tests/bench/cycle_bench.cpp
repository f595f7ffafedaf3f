// Cost of one estimator cycle of the runtime itself (drain, calibrate, supervise, forward,
// publish), with the test estimator so the figure is the runtime's share, not a filter's.
//   build/release/bin/bench_cycle
#include <benchmark/benchmark.h>

#include <atomic>

#include "insd/core/estimator_stage.hpp"

namespace {

class Integrator final : public insd::Estimator {
 public:
  insd::Status configure(const insd::PluginConfig&) override { return insd::Status::ok(); }
  void on_imu(const insd::ImuSample& s) override { t_ = s.t_ns; }
  void on_mag(const insd::MagSample&) override {}
  void on_gnss(const insd::GnssFix&) override {}
  void output(insd::NavState& out) const override {
    out = insd::NavState{};
    out.t_ns = t_;
    out.health = 0;
  }
  void reinitialise(const insd::NavState&) override {}
  std::int64_t t_ = 0;
};

// One 100 Hz cycle of a 400 Hz IMU with a magnetometer: 8 records in, two sinks out.
void BM_EstimatorCycle(benchmark::State& state) {
  std::atomic<bool> stop{false};
  insd::core::SourceChannel src("imu", 0, 1024, false, stop);
  insd::core::SinkChannel sink_a("a", 4096, insd::kAllKinds), sink_b("b", 4096, insd::kind_bit(insd::RecordKind::kNav));
  insd::core::SourceChannel* sources[] = {&src};
  insd::core::SinkChannel* sinks[] = {&sink_a, &sink_b};
  Integrator primary, fallback;
  insd::core::Supervisor sup(insd::core::EstimatorSet::unguarded(&primary, "p", &fallback, "f"), insd::core::SupervisorParams{});
  insd::core::EstimatorStage stage(sources, sinks, &sup, insd::core::StageParams{}, stop);
  insd::DeadlineStats deadline{};
  std::int64_t t = 0;
  insd::OutputRecord out;
  for (auto _ : state) {
    for (int i = 0; i < 4; ++i) {
      insd::ImuSample imu{};
      imu.t_ns = t += 2'500'000;
      src.push(insd::SensorRecord::of(imu));
      insd::MagSample mag{};
      mag.t_ns = t;
      src.push(insd::SensorRecord::of(mag));
    }
    stage.drain(t);
    stage.publish(t, deadline);
    state.PauseTiming();
    while (sink_a.try_pop(out)) {
    }
    while (sink_b.try_pop(out)) {
    }
    state.ResumeTiming();
  }
}

}  // namespace

BENCHMARK(BM_EstimatorCycle);
BENCHMARK_MAIN();
