// A test binary for test_skip_policy: one case that passes and three that skip, run with
// --gtest_filter, with and without CI, through insd's gtest main (probe_allowlist.txt).
#include <gtest/gtest.h>

TEST(Probe, Passes) { EXPECT_EQ(1 + 1, 2); }
TEST(Probe, AllowListedSkip) { GTEST_SKIP() << "allowed: the probe has no such hardware"; }
TEST(Probe, AllowListedCaseOtherMessage) { GTEST_SKIP() << "a prerequisite the allow-list does not name"; }
TEST(Probe, UnlistedSkip) { GTEST_SKIP() << "prerequisite missing"; }
