// An estimator that throws or outputs NaN: contained, counted, and the supervisor fails over.
#include <gtest/gtest.h>

#include "service_harness.hpp"

using namespace insd;
using namespace insd::test;

namespace {

std::string faulty_primary(const std::string& fault, const std::string& fallback = "steady_est") {
  return with_plugins("[[source]]\nplugin = \"fault_source\"\nname = \"imu\"\nsamples = 3000\n"
                      "\n[estimator]\nprimary = \"fault_est\"\n" +
                      (fallback.empty() ? "" : "fallback = \"" + fallback + "\"\n") +
                      "[estimator.fault_est]\nfault = \"" + fault + "\"\nfault_at = 1000\n");
}

}  // namespace

class PrimaryFaults : public ::testing::TestWithParam<const char*> {};

TEST_P(PrimaryFaults, FailOverToTheFallbackAndThePipelineGoesOn) {
  const RunResult r = run_service(faulty_primary(GetParam()));
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.imu.size(), 3000u);  // every record still flows
  ASSERT_GT(r.nav.size(), 1400u);  // 15 s of data at 100 Hz
  for (const NavState& n : r.nav) ASSERT_TRUE(finite_attitude(n)) << n.t_ns;
  EXPECT_EQ(r.nav[300].active, 0);
  EXPECT_EQ(r.nav.back().active, 1);
  EXPECT_STREQ(r.nav.back().estimator, "steady_est");
  EXPECT_EQ(r.nav.back().failover_reason, static_cast<int>(FailoverReason::kNonFinite));
  // The fallback goes on from where the published attitude was: yaw keeps integrating.
  EXPECT_NEAR(r.nav.back().euler_rad[2], 0.1 * 2999.0 / 200.0, 0.05);
  expect_balanced_books(r);
}
INSTANTIATE_TEST_SUITE_P(Estimator, PrimaryFaults, ::testing::Values("throw_on_imu", "throw_in_output", "nan_output"));

TEST(EstimatorFaults, ExceptionsAreCountedInTheDiagnostics) {
  const RunResult r = run_service(faulty_primary("throw_on_imu"));
  ASSERT_FALSE(r.diag.empty());
  EXPECT_GT(r.diag.back().primary_faults, 0u);
  EXPECT_EQ(r.diag.back().fallback_faults, 0u);
}

TEST(EstimatorFaults, WithoutAFallbackTheOutputSaysNumericalFaultAndTheRunGoesOn) {
  const RunResult r = run_service(faulty_primary("throw_on_imu", ""));
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  ASSERT_GT(r.nav.size(), 1400u);
  EXPECT_TRUE(finite_attitude(r.nav[300]));
  EXPECT_TRUE(r.nav.back().health & kHealthNumericalFault);
  EXPECT_EQ(r.imu.size(), 3000u);
  expect_balanced_books(r);
}
