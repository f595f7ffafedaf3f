// The main of every insd GoogleTest binary (insd_add_test links it instead of GTest::gtest_main):
// GoogleTest's own, plus the skip policy (skip_policy.hpp) with the allow-list of this tree.
#include <gtest/gtest.h>

#include "skip_policy.hpp"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ::testing::UnitTest::GetInstance()->listeners().Append(
      new insd::test::SkipPolicy(insd::test::running_under_ci(), INSD_SKIP_ALLOWLIST));
  return RUN_ALL_TESTS();
}
