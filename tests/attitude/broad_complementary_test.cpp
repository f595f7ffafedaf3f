// BROAD accuracy of the complementary filter (one parameter set: the defaults).
// The figures for all eight trials: test_attitude_broad --gtest_also_run_disabled_tests
//   --gtest_filter='*AllEightTrials*'
#include <cstdio>

#include <gtest/gtest.h>

#include "broad_harness.hpp"
#include "insd/attitude/complementary_filter.hpp"
#include "stamped_core.hpp"

namespace {

using insd::attitude::testing::broad_folder;
using insd::attitude::testing::BroadScore;
using insd::attitude::testing::score_broad_trial;

constexpr double kBroadRate_hz = 285.714286;

BroadScore run(const char* trial) {
  insd::attitude::testing::StampedCore<insd::attitude::ComplementaryFilter> f(kBroadRate_hz);
  const BroadScore s = score_broad_trial(broad_folder(trial), f);
  std::printf("complementary %-36s total %6.2f heading %6.2f inclination %6.2f deg (%zu)\n", trial,
              s.total_deg, s.heading_deg, s.inclination_deg, s.scored);
  return s;
}

TEST(ComplementaryBroad, SlowRotationWithinMeasuredAccuracy) {
  const BroadScore s = run("02_undisturbed_slow_rotation_B");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 1.62);  // measured 1.41 (1.72 before issue 16)
}

TEST(ComplementaryBroad, StationaryMagnetWithinMeasuredAccuracy) {
  const BroadScore s = run("30_disturbed_stationary_magnet_C");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 4.67);  // measured 4.06 (5.73 before issue 16)
}

TEST(ComplementaryBroad, DISABLED_AllEightTrials) {
  double sum_total = 0.0, sum_heading = 0.0, sum_incl = 0.0;
  for (const char* trial : insd::attitude::testing::kBroadTrials) {
    const BroadScore s = run(trial);
    sum_total += s.total_deg;
    sum_heading += s.heading_deg;
    sum_incl += s.inclination_deg;
  }
  std::printf("complementary mean total %.2f heading %.2f inclination %.2f deg\n", sum_total / 8,
              sum_heading / 8, sum_incl / 8);
}

}  // namespace
