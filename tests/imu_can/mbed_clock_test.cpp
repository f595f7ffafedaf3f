// The mbed clock mapping: offset and drift estimated from (mbed time, receive time) pairs whose
// delay is random but never negative.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "insd/imu_io/mbed_clock.hpp"

namespace insd::test {
namespace {

using imu_io::MbedClockMapper;

struct MappingError {
  double max_early_ns = 0, max_late_ns = 0;
};

// The mbed's crystal is `ppm` fast; samples at 100 Hz; receive delay 200 us + exponential(1 ms).
MappingError simulate(MbedClockMapper& m, double ppm, double seconds, std::uint32_t mbed_start_us, std::int64_t host_start_ns,
             double score_after_s) {
  std::mt19937 rng(42);
  std::exponential_distribution<double> extra_delay(1.0 / 1e6);
  MappingError r;
  for (int i = 0; i < static_cast<int>(seconds * 100); ++i) {
    const std::int64_t host_sample_ns = host_start_ns + static_cast<std::int64_t>(i) * 10'000'000;
    const double mbed_elapsed_us = static_cast<double>(i) * 10'000.0 * (1.0 + ppm * 1e-6);
    const auto mbed_us = static_cast<std::uint32_t>(mbed_start_us + static_cast<std::uint64_t>(mbed_elapsed_us));
    const std::int64_t rx_ns = host_sample_ns + 200'000 + static_cast<std::int64_t>(extra_delay(rng));
    const std::int64_t mapped = m.map(mbed_us, rx_ns);
    EXPECT_LE(mapped, rx_ns);
    if (i >= score_after_s * 100) {
      const double err = static_cast<double>(mapped - host_sample_ns);
      r.max_early_ns = std::max(r.max_early_ns, -err);
      r.max_late_ns = std::max(r.max_late_ns, err);
    }
  }
  return r;
}

TEST(MbedClock, EstimatesTheMbedCrystalDrift) {
  MbedClockMapper m;
  simulate(m, 80.0, 20.0, 1'000'000, 7'000'000'000, 0.0);
  ASSERT_TRUE(m.fitted());
  // host seconds per mbed second - 1 = 1 / (1 + 80e-6) - 1 = -80 ppm
  EXPECT_NEAR(m.drift_ppm(), -80.0, 5.0);
}

TEST(MbedClock, MapsSampleTimesWithinTheMinimumDelayOfTheTruth) {
  MbedClockMapper m;
  const MappingError r = simulate(m, -40.0, 30.0, 500, 3'000'000'000, 5.0);
  // The lower envelope includes the 200 us fixed delay; scatter of block minima adds a little.
  EXPECT_LT(r.max_early_ns, 50'000.0);
  EXPECT_LT(r.max_late_ns, 400'000.0);
}

TEST(MbedClock, UnwrapsTheThirtyTwoBitMicrosecondCounter) {
  MbedClockMapper m;
  // Start 5 s before the wrap: 20 s of samples cross it.
  const MappingError r = simulate(m, 0.0, 20.0, 0xFFFFFFFFu - 5'000'000u, 9'000'000'000, 3.0);
  EXPECT_EQ(m.resets(), 0u);
  EXPECT_LT(r.max_late_ns, 400'000.0);
  EXPECT_LT(r.max_early_ns, 50'000.0);
}

TEST(MbedClock, StartsAgainWhenTheMbedClockGoesBackwards) {
  MbedClockMapper m;
  m.map(50'000'000, 1'000'000'000);
  m.map(50'010'000, 1'010'000'000);
  const std::int64_t mapped = m.map(1'000, 1'020'300'000);  // the mbed rebooted
  EXPECT_EQ(m.resets(), 1u);
  EXPECT_EQ(mapped, 1'020'300'000) << "a fresh start maps onto the first receive time";
}

TEST(MbedClock, StartsAgainFromTheNewestBlockWhenTheHostClockSteps) {
  // 100 Hz, a fixed 200 us delay, and the host clock stepping 1000 s forward at 10 s (a log
  // spliced from two runs, a clock set by hand): no oscillator drifts like the fit that spans the
  // step, so the mapper restarts from the block after it and maps onto the new host time.
  MbedClockMapper m;
  constexpr std::int64_t kStep_ns = 1'000'000'000'000;
  std::int64_t worst_late_ns = 0;
  for (int i = 0; i < 2500; ++i) {
    const std::int64_t host_sample_ns = 5'000'000'000 + static_cast<std::int64_t>(i) * 10'000'000 + (i >= 1000 ? kStep_ns : 0);
    const auto mbed_us = static_cast<std::uint32_t>(2'000'000 + i * 10'000);
    const std::int64_t rx_ns = host_sample_ns + 200'000;
    const std::int64_t mapped = m.map(mbed_us, rx_ns);
    ASSERT_LE(mapped, rx_ns);
    if (i >= 1300) worst_late_ns = std::max(worst_late_ns, std::abs(mapped - host_sample_ns));
  }
  EXPECT_GE(m.resets(), 1u);
  EXPECT_TRUE(m.fitted()) << "a new fit forms after the step";
  EXPECT_NEAR(m.drift_ppm(), 0.0, 1.0);
  EXPECT_LE(worst_late_ns, 200'000) << "three seconds after the step the mapping is on the new host time";
}

TEST(MbedClock, MapsWithinRangeWhateverTheReceiveTimes) {
  // Receive times months apart and out of order (the fuzzer's find): the mapped time stays an
  // int64 no later than its receive time.
  MbedClockMapper m;
  const std::int64_t rx_ns[] = {7'000'000'000, 10'000'000'000'000'000, 0, 4'000'000'000'000'000'000, 1'000};
  std::uint32_t mbed_us = 100;
  for (int round = 0; round < 20; ++round) {
    for (const std::int64_t rx : rx_ns) {
      mbed_us += 1'500'000;  // a block per frame
      EXPECT_LE(m.map(mbed_us, rx), rx);
      EXPECT_LE(std::abs(m.drift_ppm()), MbedClockMapper::kMaxDrift * 1e6);
    }
  }
}

}  // namespace
}  // namespace insd::test
