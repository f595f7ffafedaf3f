// BROAD accuracy of the ekf cores (one parameter set: the defaults).
// All eight trials: test_attitude_broad --gtest_also_run_disabled_tests --gtest_filter='*AllEight*'
#include <gtest/gtest.h>

#include "broad_harness.hpp"
#include "insd/attitude/euler_ekf.hpp"
#include "insd/attitude/mekf.hpp"

namespace {

using insd::attitude::testing::BroadScore;
using insd::attitude::testing::run_all_broad_trials;
using insd::attitude::testing::run_broad_trial;

TEST(QuaternionEkfBroad, FastTranslationWithinMeasuredAccuracy) {
  const BroadScore s = run_broad_trial<insd::attitude::Mekf>("ekf", "16_undisturbed_fast_translation_B");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 1.84);  // measured 1.67
}

TEST(QuaternionEkfBroad, StationaryMagnetWithinMeasuredAccuracy) {
  const BroadScore s = run_broad_trial<insd::attitude::Mekf>("ekf", "30_disturbed_stationary_magnet_C");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 2.42);  // measured 2.20
}

TEST(EulerEkfBroad, SlowRotationWithinMeasuredAccuracy) {
  const BroadScore s = run_broad_trial<insd::attitude::EulerEkf>("ekf-euler", "02_undisturbed_slow_rotation_B");
  ASSERT_GT(s.scored, 1000u);
  EXPECT_LT(s.total_deg, 2.34);  // measured 2.13
}

TEST(QuaternionEkfBroad, DISABLED_AllEightTrials) { run_all_broad_trials<insd::attitude::Mekf>("ekf"); }
TEST(EulerEkfBroad, DISABLED_AllEightTrials) { run_all_broad_trials<insd::attitude::EulerEkf>("ekf-euler"); }

}  // namespace
