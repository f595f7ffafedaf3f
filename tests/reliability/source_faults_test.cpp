// Sources that throw, fail or send NaN/Inf/absurd values or timestamps out of order: contained,
// counted, never seen by an estimator; a required source that fails stops the service.
#include <gtest/gtest.h>

#include <cmath>

#include "service_harness.hpp"

using namespace insd;
using namespace insd::test;

namespace {

std::string one_source(const std::string& fault, const std::string& extra = "", int bad = 20) {
  return with_plugins(imu_fault_source("samples = 2000\nfault = \"" + fault + "\"\nfault_at = 500\nfault_samples = " +
                                       std::to_string(bad) + "\n" + extra));
}

}  // namespace

class BadValues : public ::testing::TestWithParam<const char*> {};

TEST_P(BadValues, AreRejectedBeforeAnyEstimatorAndCountedAsMalformed) {
  const RunResult r = run_service(one_source(GetParam()));
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  // The 20 bad samples never reach the sinks (which get exactly what the estimators got).
  EXPECT_EQ(r.imu.size(), 2000u - 20u);
  for (const ImuSample& s : r.imu) {
    EXPECT_TRUE(std::isfinite(s.gyro_rad_s[0]) && std::isfinite(s.accel_m_s2[2]));
    EXPECT_LT(std::abs(s.gyro_rad_s[0]), 1.0);
  }
  for (const NavState& n : r.nav) ASSERT_TRUE(finite_attitude(n));
  const StreamStats& st = r.source(0);
  EXPECT_EQ(st.rejected, 20u);
  EXPECT_EQ(st.malformed, 20u);
  EXPECT_EQ(st.time_rejected, 0u);
  EXPECT_EQ(st.records_in, 2000u);
  expect_balanced_books(r);
}
INSTANTIATE_TEST_SUITE_P(Source, BadValues, ::testing::Values("nan", "inf", "absurd"));

class BadTimes : public ::testing::TestWithParam<const char*> {};

// A run of 20 timestamps a second behind, or a burst of 2 far ahead (more in a row would be
// a real step of the stream's clock, accepted: TimeGate).
TEST_P(BadTimes, AreRejectedSoTheEstimatorNeverSeesTimeGoBack) {
  const std::uint64_t bad = std::string(GetParam()) == "backwards" ? 20 : 2;
  const RunResult r = run_service(one_source(GetParam(), "", static_cast<int>(bad)));
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.imu.size(), 2000u - bad);
  for (std::size_t i = 1; i < r.imu.size(); ++i) ASSERT_GE(r.imu[i].t_ns, r.imu[i - 1].t_ns) << i;
  for (std::size_t i = 1; i < r.nav.size(); ++i) ASSERT_GE(r.nav[i].t_ns, r.nav[i - 1].t_ns) << i;
  const StreamStats& st = r.source(0);
  EXPECT_EQ(st.time_rejected, bad);
  EXPECT_EQ(st.rejected, bad);
  EXPECT_EQ(st.malformed, 0u);
  expect_balanced_books(r);
  // The data's end is where it should be: the spike did not drag lockstep's clock ahead.
  ASSERT_FALSE(r.nav.empty());
  EXPECT_LT(r.nav.back().t_ns, 1'000'000'000 + 11'000'000'000);
}
INSTANTIATE_TEST_SUITE_P(Source, BadTimes, ::testing::Values("backwards", "far_ahead"));

TEST(SourceFaults, ARequiredSourceThatThrowsAtStartStopsTheServiceWithAnError) {
  for (const char* fault : {"throw_at_start", "error_at_start"}) {
    const RunResult r = run_service(one_source(fault, "fast = false"), 20.0);
    ASSERT_TRUE(r.built);
    EXPECT_EQ(r.exit_code, 1) << fault;
    EXPECT_TRUE(r.accounting.sources[0].flags & kStreamFailed) << fault;
    expect_balanced_books(r);
  }
}

TEST(SourceFaults, ANonRequiredSourceThatFailsIsFlaggedAndTheRestGoesOn) {
  const RunResult r = run_service(with_plugins(R"(
[[source]]
plugin = "fault_source"
name = "imu"
samples = 1000

[[source]]
plugin = "fault_source"
name = "spare"
required = false
fault = "throw_mid_run"
fault_at = 100

[estimator]
primary = "steady_est"
)"));
  ASSERT_TRUE(r.built);
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_EQ(r.imu.size(), 1000u + 100u);  // all of the good one, what the spare sent before failing
  ASSERT_FALSE(r.diag.empty());
  EXPECT_TRUE(r.source(1).flags & kStreamFailed);
  EXPECT_FALSE(r.source(0).flags & kStreamFailed);
  EXPECT_GT(r.nav.size(), 400u);  // 5 s of data at 100 Hz
  expect_balanced_books(r);
}
