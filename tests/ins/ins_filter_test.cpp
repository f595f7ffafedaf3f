// The INS core without the runtime's records (InsFilter), and what its adapter keeps outside the
// filter state (InsEstimator): a reset is the state's defaults plus what is configured.
#include "insd/ins/ins_filter.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/angles.hpp"

namespace insd::ins {
namespace {

constexpr std::int64_t kTick_ns = 10'000'000;  // 100 Hz
const Eigen::Vector3d kLevelAtRest(0.0, 0.0, -9.81);

InsSite site_with_origin() {
  InsSite s;
  s.origin_lat_deg = 45.0;
  s.origin_lon_deg = 7.0;
  s.origin_alt_m = 300.0;
  return s;
}

TEST(InsFilter, TakesPlainSamplesAndRefusesUnusableOnes) {
  InsFilter f;
  f.configure(InsParams{}, InsSite{});
  EXPECT_TRUE(f.on_imu(kTick_ns, Eigen::Vector3d::Zero(), kLevelAtRest));
  EXPECT_FALSE(f.on_imu(kTick_ns, Eigen::Vector3d::Zero(), kLevelAtRest));  // repeated
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Eigen::Vector3d not_finite(nan, 0.0, 0.0);
  EXPECT_FALSE(f.on_imu(2 * kTick_ns, not_finite, kLevelAtRest));
  EXPECT_FALSE(f.on_mag(2 * kTick_ns, Eigen::Vector3d::Zero()));
  // A static alignment after align_static_s of rest; the first fix then positions it.
  for (int i = 2; i <= 200; ++i) f.on_imu(i * kTick_ns, Eigen::Vector3d::Zero(), kLevelAtRest);
  ASSERT_TRUE(f.state().aligned);
  GnssInput fix;
  fix.t_ns = 200 * kTick_ns;
  fix.lat_deg = 45.0;
  fix.lon_deg = 7.0;
  EXPECT_FALSE(f.on_gnss(fix));  // the receiver does not claim a position
  EXPECT_FALSE(f.state().position_known);
  fix.has_position = true;
  EXPECT_TRUE(f.on_gnss(fix));
  EXPECT_TRUE(f.state().position_known);
  EXPECT_NEAR(navmath::rad_to_deg(f.state().origin.lat_rad), 45.0, 1e-9);
}

TEST(InsFilter, AResetKeepsTheConfiguredOriginAndForgetsWhatWasLearnt) {
  InsFilter f;
  f.configure(InsParams{}, site_with_origin());
  for (int i = 1; i <= 200; ++i) f.on_imu(i * kTick_ns, Eigen::Vector3d::Zero(), kLevelAtRest);
  ASSERT_TRUE(f.state().aligned);
  f.reinitialise(InsHandover{});  // nothing usable handed over
  EXPECT_FALSE(f.state().aligned);
  EXPECT_FALSE(f.state().position_known);
  EXPECT_TRUE(f.state().origin_set);
  EXPECT_NEAR(navmath::rad_to_deg(f.state().origin.lat_rad), 45.0, 1e-12);
  EXPECT_NEAR(f.state().kf.x.nav.alt_m, 300.0, 1e-12);  // gravity evaluated at the origin
  EXPECT_EQ(f.state().t_imu_ns, 200 * kTick_ns);        // the IMU's timing carries on
}

TEST(InsEstimator, TheUtcMappingSurvivesAFailover) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  ImuSample imu;
  imu.accel_m_s2 = {0.0, 0.0, -9.81};
  imu.t_ns = kTick_ns;
  est.on_imu(imu);
  GnssFix fix;
  fix.t_ns = kTick_ns;
  fix.fix_type = FixType::k3D;
  fix.lat_deg = 45.0;
  fix.lon_deg = 7.0;
  fix.utc_ns = 1'700'000'000'000'000'000;
  fix.flags = kGnssHasUtcDate;
  est.on_gnss(fix);
  est.reinitialise(NavState{});
  NavState out;
  est.output(out);
  EXPECT_TRUE(out.validity & kNavUtcFromGnss);
  const auto latency_ns = static_cast<std::int64_t>(est.params().gnss_latency_s * 1e9);
  EXPECT_EQ(out.utc_ns, fix.utc_ns + latency_ns);  // the fix's epoch was latency before t_ns
}

}  // namespace
}  // namespace insd::ins
