// The INS core without the runtime's records (InsFilter), and what its adapter keeps outside the
// filter state (InsEstimator): a reset is the state's defaults plus what is configured.
#include "insd/ins/ins_filter.hpp"

#include <cmath>
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/angles.hpp"
#include "synthetic.hpp"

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

// UTC is the runtime's (core/utc_mapping.hpp): the INS publishes none of its own, so no two
// owners can disagree by the receiver's latency.
TEST(InsEstimator, LeavesUtcToTheRuntime) {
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
  NavState out;
  out.utc_ns = 123;
  out.validity = kNavUtcFromGnss;
  est.output(out);
  EXPECT_EQ(out.utc_ns, 0);
  EXPECT_EQ(out.validity & kNavUtcFromGnss, 0u);
}

// A fix says how old it is on arrival (GnssFix::latency_ns, its source's); only a fix that does
// not say is aged by the configured gnss_latency_s. 30 s north at 10 m/s, fixes at 5 Hz received
// 50 ms after their epoch.
NavState drive_north(double option_latency_s, std::int64_t declared_latency_ns) {
  InsParams p;
  p.gnss_latency_s = option_latency_s;
  InsEstimator est;
  est.configure(p, SiteInfo{});
  const testing::Trajectory traj = [](double t) {
    testing::Kinematics k;
    k.p_ned_m = {10.0 * t, 0.0, 0.0};
    k.v_ned_m_s = {10.0, 0.0, 0.0};
    return k;
  };
  for (int i = 0; i < 3000; ++i) {
    const double t = i / 100.0;
    if (i % 20 == 0) {
      GnssFix fix = testing::fix_at(traj, t - 0.05);
      fix.t_ns = testing::to_ns(t);
      fix.latency_ns = declared_latency_ns;
      est.on_gnss(fix);
    }
    est.on_imu(testing::imu_at(traj, t));
  }
  NavState out;
  est.output(out);
  return out;
}

double north_offset_m(const NavState& a, const NavState& b) {
  return navmath::deg_to_rad(a.lat_deg - b.lat_deg) * 6'378'137.0;
}

TEST(InsEstimator, AgesAFixByItsDeclaredLatencyElseByTheOption) {
  const NavState by_option = drive_north(0.05, -1);
  const NavState declared = drive_north(0.3, 50'000'000);  // the option does not apply
  const NavState wrong_option = drive_north(0.3, -1);      // 0.25 s too old: 2.5 m ahead
  ASSERT_TRUE(by_option.validity & kNavPositionValid);
  EXPECT_NEAR(north_offset_m(declared, by_option), 0.0, 1e-6);
  EXPECT_NEAR(declared.v_ned_m_s[0], by_option.v_ned_m_s[0], 1e-6);
  EXPECT_GT(std::fabs(north_offset_m(wrong_option, by_option)), 1.0);
}

}  // namespace
}  // namespace insd::ins
