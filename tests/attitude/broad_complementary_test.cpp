// BROAD accuracy of the complementary filter (one parameter set: the defaults).
// The figures for all eight trials: test_attitude_broad --gtest_also_run_disabled_tests
//   --gtest_filter='*AllEightTrials*'
#include <gtest/gtest.h>

#include "broad_harness.hpp"
#include "insd/attitude/complementary_filter.hpp"

namespace {

using insd::attitude::testing::BroadScore;

BroadScore run(const char* trial) {
  return insd::attitude::testing::run_broad_trial<insd::attitude::ComplementaryFilter>("complementary", trial);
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
  insd::attitude::testing::run_all_broad_trials<insd::attitude::ComplementaryFilter>("complementary");
}

}  // namespace
