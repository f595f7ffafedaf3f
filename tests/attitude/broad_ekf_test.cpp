// BROAD accuracy of the ekf cores (one parameter set: the defaults).
// All eight trials: test_attitude_broad --gtest_also_run_disabled_tests --gtest_filter='*AllEight*'
#include <cstdio>

#include <gtest/gtest.h>

#include "broad_harness.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"
#include "stamped_core.hpp"

namespace {

using insd::attitude::testing::broad_folder;
using insd::attitude::testing::BroadScore;
using insd::attitude::testing::score_broad_trial;

constexpr double kBroadRate_hz = 285.714286;

template <class Core>
BroadScore run(const char* label, const char* trial) {
  insd::attitude::testing::StampedCore<Core> f(kBroadRate_hz);
  const BroadScore s = score_broad_trial(broad_folder(trial), f);
  std::printf("%-10s %-36s total %6.2f heading %6.2f inclination %6.2f deg (%zu)\n", label, trial,
              s.total_deg, s.heading_deg, s.inclination_deg, s.scored);
  return s;
}

TEST(QuaternionEkfBroad, FastTranslationWithinMeasuredAccuracy) {
  const BroadScore s = run<insd::attitude::Mekf>("ekf", "16_undisturbed_fast_translation_B");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 1.84);  // measured 1.67
}

TEST(QuaternionEkfBroad, StationaryMagnetWithinMeasuredAccuracy) {
  const BroadScore s = run<insd::attitude::Mekf>("ekf", "30_disturbed_stationary_magnet_C");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 2.42);  // measured 2.20
}

TEST(EulerEkfBroad, SlowRotationWithinMeasuredAccuracy) {
  const BroadScore s = run<insd::attitude::EulerEkf>("ekf-euler", "02_undisturbed_slow_rotation_B");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 2.34);  // measured 2.13
}

template <class Core>
void all_eight(const char* label) {
  double t = 0.0, h = 0.0, i = 0.0;
  for (const char* trial : insd::attitude::testing::kBroadTrials) {
    const BroadScore s = run<Core>(label, trial);
    t += s.total_deg;
    h += s.heading_deg;
    i += s.inclination_deg;
  }
  std::printf("%s mean total %.2f heading %.2f inclination %.2f deg\n", label, t / 8, h / 8, i / 8);
}

TEST(QuaternionEkfBroad, DISABLED_AllEightTrials) { all_eight<insd::attitude::Mekf>("ekf"); }
TEST(EulerEkfBroad, DISABLED_AllEightTrials) { all_eight<insd::attitude::EulerEkf>("ekf-euler"); }

}  // namespace
