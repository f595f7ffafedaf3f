// InsEstimator behaviour on synthetic data: alignment (static, in motion), validity before and
// after the first fix, ZUPT, NHC, dead reckoning, gating, failover, options.
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "insd/config/validate.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic.hpp"

namespace insd::ins::testing {
namespace {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// What the runtime's validation finds in `doc` against the INS's declared options.
std::vector<config::Issue> validation_issues(const char* doc) {
  std::vector<config::Issue> issues;
  (void)config::validate(toml::parse(doc), ins_options(), "test.toml", "[estimator.ekf.ins]", issues);
  return issues;
}
const Vector3d kField(22.0, 3.0, 40.0);  // NED, uT: declination atan2(3, 22) = 7.8 deg

struct Feed {
  double imu_hz = 100.0;
  double gnss_hz = 5.0;      // 0: none
  double gnss_from_s = 0.0;
  double gnss_until_s = 1e9;
  double mag_hz = 0.0;       // 0: no magnetometer
  SensorErrors err{};
};

// Feeds [t0, t1) of the trajectory into the estimator in timestamp order.
void feed(InsEstimator& est, const Trajectory& traj, double t0, double t1, const Feed& f) {
  const int n = static_cast<int>(std::lround((t1 - t0) * f.imu_hz));
  const int gnss_every = f.gnss_hz > 0.0 ? static_cast<int>(std::lround(f.imu_hz / f.gnss_hz)) : 0;
  const int mag_every = f.mag_hz > 0.0 ? static_cast<int>(std::lround(f.imu_hz / f.mag_hz)) : 0;
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i / f.imu_hz;
    if (mag_every > 0 && i % mag_every == 0) est.on_mag(mag_at(traj, t, kField));
    if (gnss_every > 0 && i % gnss_every == 0 && t >= f.gnss_from_s && t < f.gnss_until_s) {
      GnssFix fix = fix_at(traj, t - est.params().gnss_latency_s);  // epoch before reception
      fix.t_ns = to_ns(t);
      est.on_gnss(fix);
    }
    est.on_imu(imu_at(traj, t, f.err));
  }
}

SiteInfo site_with_field() {
  SiteInfo s;
  s.field_ned_uT = navmath::to_array(kField);
  s.declination_rad = std::atan2(kField.y(), kField.x());
  return s;
}

Trajectory still(double roll, double pitch, double yaw) {
  return [=](double) {
    Kinematics k;
    k.rpy_rad = {roll, pitch, yaw};
    return k;
  };
}

Trajectory drive(double yaw, double rest_s, double a, double v_max) { return move(yaw, yaw, rest_s, a, v_max); }

double yaw_of(const NavState& n) { return n.euler_rad[2]; }

TEST(InsEstimator, StaticAlignmentLevelsAndTakesHeadingFromMagnetometer) {
  InsEstimator est;
  est.configure(InsParams{}, site_with_field());
  const double roll = navmath::deg_to_rad(4.0), pitch = navmath::deg_to_rad(-3.0),
               yaw = navmath::deg_to_rad(130.0);
  Feed f;
  f.gnss_hz = 0.0;
  f.mag_hz = 50.0;
  feed(est, still(roll, pitch, yaw), 0.0, 3.0, f);
  NavState n;
  est.output(n);
  ASSERT_TRUE(n.validity & kNavAttitudeValid);
  EXPECT_TRUE(n.validity & kNavHeadingValid);
  EXPECT_NEAR(n.euler_rad[0], roll, navmath::deg_to_rad(0.1));
  EXPECT_NEAR(n.euler_rad[1], pitch, navmath::deg_to_rad(0.1));
  EXPECT_NEAR(navmath::wrap_pi(yaw_of(n) - yaw), 0.0, navmath::deg_to_rad(0.5));
  // no fix yet: attitude only
  EXPECT_FALSE(n.validity & kNavPositionValid);
  EXPECT_TRUE(std::isnan(n.lat_deg));
  EXPECT_TRUE(n.health & kHealthAtRest);
}

TEST(InsEstimator, StaticAlignmentWithoutMagnetometerTakesHeadingFromCourseOnceMoving) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const double yaw = navmath::deg_to_rad(-120.0);
  const Trajectory traj = drive(yaw, 5.0, 1.0, 8.0);
  Feed f;
  feed(est, traj, 0.0, 4.0, f);
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.validity & kNavAttitudeValid);
  EXPECT_FALSE(n.validity & kNavHeadingValid);
  EXPECT_TRUE(n.health & kHealthInitialising);
  EXPECT_TRUE(n.health & kHealthNoMag);
  feed(est, traj, 4.0, 20.0, f);
  est.output(n);
  EXPECT_TRUE(n.validity & kNavHeadingValid);
  EXPECT_NEAR(navmath::wrap_pi(yaw_of(n) - yaw), 0.0, navmath::deg_to_rad(1.0));
  EXPECT_FALSE(n.health & kHealthInitialising);
}

TEST(InsEstimator, AlignsInMotionFromGnssWhenNeverAtRest) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const double yaw = navmath::deg_to_rad(60.0);
  const Trajectory traj = [yaw](double t) {  // already rolling at 1 m/s, accelerating at 1 m/s^2
    Kinematics k = drive(yaw, 0.0, 1.0, 1e9)(t + 1.0);
    k.p_ned_m -= drive(yaw, 0.0, 1.0, 1e9)(1.0).p_ned_m;
    return k;
  };
  Feed f;
  f.err.gyro_bias_rad_s = {0.0, 0.0, 0.0};
  feed(est, traj, 0.0, 0.8, f);
  EXPECT_FALSE(est.aligned());  // below align_speed_m_s
  feed(est, traj, 0.8, 5.0, f);
  ASSERT_TRUE(est.aligned());
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.validity & kNavPositionValid);
  EXPECT_NEAR(navmath::wrap_pi(yaw_of(n) - yaw), 0.0, navmath::deg_to_rad(1.0));
  EXPECT_NEAR(n.euler_rad[0], 0.0, navmath::deg_to_rad(1.0));
  EXPECT_NEAR(n.euler_rad[1], 0.0, navmath::deg_to_rad(1.0));
  const Kinematics k = traj(5.0 - 0.01);
  EXPECT_LT((navmath::to_eigen(n.v_ned_m_s) - k.v_ned_m_s).norm(), 0.2);
}

// Rolling at 1 m/s and accelerating: the course is usable (2 m/s) at the 7th fix. Each fix is
// off by +/-8 m north and +/-9 m up, alternating, so the last fix alone is 8 / 9 m off while the
// second's six fixes, each moved forward by the GNSS velocity, average to the truth. With
// `msl_only` the fixes carry the altitude above mean sea level alone (a receiver without the
// geoid separation). Returns the first output after alignment and the position error (NED, m).
struct AlignedStart {
  NavState nav;
  Vector3d err_ned_m = Vector3d::Constant(kNaN);
  int fixes = 0;
};
AlignedStart align_in_motion_on_alternating_fixes(bool msl_only) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = [](double t) {
    Kinematics k = drive(0.0, 0.0, 1.0, 1e9)(t + 1.0);
    k.p_ned_m -= drive(0.0, 0.0, 1.0, 1e9)(1.0).p_ned_m;
    return k;
  };
  const double lag_s = est.params().gnss_latency_s;
  AlignedStart out;
  double t_aligned = -1.0;
  for (int i = 0; i < 300 && t_aligned < 0.0; ++i) {
    const double t = i / 100.0;
    if (i % 20 == 0) {
      GnssFix fix = fix_at(traj, t - lag_s);
      const double sign = (out.fixes++ % 2 == 0) ? 1.0 : -1.0;
      fix.lat_deg += navmath::rad_to_deg(sign * 8.0 / wgs84::kA_m);
      fix.alt_hae_m += sign * 9.0;
      fix.alt_msl_m += sign * 9.0;
      if (msl_only) fix.alt_hae_m = kNaN;
      fix.t_ns = to_ns(t);
      est.on_gnss(fix);
      if (est.aligned()) t_aligned = t;
    }
    est.on_imu(imu_at(traj, t));
  }
  if (t_aligned < 0.0) return out;
  est.output(out.nav);
  const GnssFix truth = fix_at(traj, t_aligned);
  out.err_ned_m = wgs84::ned_from_geodetic(
      {navmath::deg_to_rad(truth.lat_deg), navmath::deg_to_rad(truth.lon_deg), truth.alt_hae_m},
      {navmath::deg_to_rad(out.nav.lat_deg), navmath::deg_to_rad(out.nav.lon_deg), out.nav.alt_m});
  return out;
}

TEST(InsEstimator, InMotionAlignmentStartsFromTheAverageOfTheLastSecondsFixes) {
  const AlignedStart a = align_in_motion_on_alternating_fixes(false);
  // The 7th fix (t = 1.2 s, epoch speed 2.15 m/s) aligns; the last second's six fixes (2nd to 7th)
  // alternate in sign, so their errors cancel.
  ASSERT_EQ(a.fixes, 7);
  ASSERT_TRUE(a.nav.validity & kNavPositionValid);
  EXPECT_LT(std::abs(a.err_ned_m.x()), 1.0);
  EXPECT_LT(std::abs(a.err_ned_m.y()), 0.3);
  EXPECT_LT(std::abs(a.err_ned_m.z()), 1.0);
  // The variance is the average's, a sixth of one fix's (HDOP 0.9 x UERE 5.5 m = 4.95 m; twice
  // that vertically).
  EXPECT_LT(a.nav.pos_var_m2[0], 4.95 * 4.95 / 5.0);
  EXPECT_GT(a.nav.pos_var_m2[0], 4.95 * 4.95 / 7.0);
  EXPECT_LT(a.nav.pos_var_m2[2], 9.9 * 9.9 / 5.0);
}

TEST(InsEstimator, AnAltitudeAboveSeaLevelOnlyKeepsItsGeoidUncertaintyThroughTheAverage) {
  // The same start from fixes without the geoid separation: the mean-sea-level altitudes
  // average like the others, but their common error (the unknown geoid, 30 m) does not average
  // away: the variance keeps it whole, or the filter would trust a height off by tens of metres.
  const AlignedStart a = align_in_motion_on_alternating_fixes(true);
  ASSERT_EQ(a.fixes, 7);
  ASSERT_TRUE(a.nav.validity & kNavPositionValid);
  EXPECT_LT(std::abs(a.err_ned_m.z()), 1.0) << "the six altitudes still average";
  EXPECT_GT(a.nav.pos_var_m2[2], 30.0 * 30.0);
  EXPECT_LT(a.nav.pos_var_m2[2], 30.0 * 30.0 + 9.9 * 9.9 / 5.0);
  EXPECT_LT(a.nav.pos_var_m2[0], 4.95 * 4.95 / 5.0) << "the horizontal is unaffected";
}

TEST(InsEstimator, AStaticStartTakesTheSeaLevelAltitudeOfAFixWithoutTheEllipsoidalOne) {
  // At rest with a fix that has only the altitude above mean sea level: the position starts at
  // that altitude, with the geoid's uncertainty, rather than at no altitude at all.
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = still(0.0, 0.0, 0.0);
  GnssFix fix = fix_at(traj, 0.0);
  fix.alt_msl_m = 512.0;
  fix.alt_hae_m = kNaN;
  for (int i = 0; i < 300; ++i) {
    const double t = i / 100.0;
    if (i == 50) {
      fix.t_ns = to_ns(t);
      est.on_gnss(fix);
    }
    est.on_imu(imu_at(traj, t));
  }
  ASSERT_TRUE(est.aligned());
  NavState n;
  est.output(n);
  ASSERT_TRUE(n.validity & kNavPositionValid);
  EXPECT_NEAR(n.alt_m, 512.0, 0.5);
  EXPECT_GT(n.pos_var_m2[2], 30.0 * 30.0);
}

TEST(InsEstimator, FirstFixIsTheOriginAndPositionFollowsGnss) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = drive(0.3, 3.0, 1.0, 5.0);
  Feed f;
  feed(est, traj, 0.0, 30.0, f);
  NavState n;
  est.output(n);
  ASSERT_TRUE(n.validity & kNavPositionValid);
  // origin = first fix (taken at t = 0 minus the latency: still at rest at the start)
  const wgs84::Geodetic o = wgs84::geodetic_from_ned(kTestOrigin, traj(0.0).p_ned_m);
  EXPECT_NEAR(n.origin_lat_deg, navmath::rad_to_deg(o.lat_rad), 1e-9);
  EXPECT_NEAR(n.origin_lon_deg, navmath::rad_to_deg(o.lon_rad), 1e-9);
  const Vector3d truth = traj(30.0 - 0.01).p_ned_m;
  EXPECT_LT((navmath::to_eigen(n.p_ned_m) - truth).norm(), 0.2);
  EXPECT_TRUE(std::isfinite(n.pos_var_m2[0]));
}

TEST(InsEstimator, UsesFixedOriginFromSite) {
  InsEstimator est;
  SiteInfo site;
  site.origin_lat_deg = navmath::rad_to_deg(kTestOrigin.lat_rad) + 0.001;  // ~111 m south of it
  site.origin_lon_deg = navmath::rad_to_deg(kTestOrigin.lon_rad);
  site.origin_alt_m = kTestOrigin.alt_m;
  est.configure(InsParams{}, site);
  Feed f;
  feed(est, still(0.0, 0.0, 0.0), 0.0, 5.0, f);
  NavState n;
  est.output(n);
  ASSERT_TRUE(n.validity & kNavPositionValid);
  EXPECT_NEAR(n.p_ned_m[0], -wgs84::meridian_radius_m(kTestOrigin.lat_rad) * navmath::deg_to_rad(0.001), 0.5);
}

TEST(InsEstimator, ZeroVelocityUpdatesHoldAStationaryVehicleAndLearnGyroBias) {
  // A gyro bias tilts the solution and leaks gravity into velocity; at rest ZUPT + ZARU stop it.
  Feed f;
  f.gnss_hz = 0.0;
  f.err.gyro_bias_rad_s = {0.004, -0.003, 0.002};
  InsParams with{}, without{};
  // The non-holonomic constraint also holds a still vehicle back (tilt shows as vertical body
  // velocity): off in both, so the comparison is of ZUPT/ZARU alone.
  with.nhc = without.nhc = false;
  without.zupt = false;
  InsEstimator a, b;
  a.configure(with, SiteInfo{});
  b.configure(without, SiteInfo{});
  feed(a, still(0.0, 0.0, 0.5), 0.0, 30.0, f);
  feed(b, still(0.0, 0.0, 0.5), 0.0, 30.0, f);
  const Vector3d va = a.filter().x.nav.v_ned_m_s, vb = b.filter().x.nav.v_ned_m_s;
  EXPECT_LT(va.norm(), 0.02);
  EXPECT_GT(vb.norm(), 1.0);  // ~ g * b * t^2 / 2
  EXPECT_LT((a.filter().x.gyro_bias_rad_s - f.err.gyro_bias_rad_s).head<2>().norm(), 2e-4);
}

double cross_track_after_outage(bool nhc) {
  InsParams p{};
  p.nhc = nhc;
  InsEstimator est;
  est.configure(p, SiteInfo{});
  const double yaw = navmath::deg_to_rad(30.0);
  const Trajectory traj = drive(yaw, 3.0, 1.0, 10.0);
  Feed f;
  f.gnss_until_s = 60.0;  // then 30 s without GNSS
  f.err.accel_bias_m_s2 = {0.0, 0.03, 0.0};
  f.err.gyro_bias_rad_s = {0.0, 0.0, 0.0005};
  feed(est, traj, 0.0, 60.0, f);
  // The accelerometer's bias shifts as the outage begins (its temperature, say): what GNSS taught
  // of it no longer holds, and the sideways velocity drifts unless the constraint holds it. (A
  // bias GNSS had seen alone is learnt well enough now that both runs ended within 0.03 m, once the
  // velocity carried the heading-times-tilt error: add_heading_tilt_noise.)
  f.err.accel_bias_m_s2.y() += 0.02;
  feed(est, traj, 60.0, 90.0, f);
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.health & kHealthDeadReckoning);
  const Vector3d err = navmath::to_eigen(n.p_ned_m) - traj(90.0 - 0.01).p_ned_m;
  const Vector3d side(-std::sin(yaw), std::cos(yaw), 0.0);
  return std::abs(err.dot(side));
}

// Flies east at 5 m/s with the nose north (sideways, as a multirotor does), magnetometer and GNSS
// throughout, configured through the plugin path with the given vehicle; returns the errors at
// the end: heading (deg) and velocity (m/s).
struct SidewaysErrors {
  double heading_deg, velocity_m_s;
};
SidewaysErrors fly_sideways(VehicleKind vehicle, const char* options = "") {
  InsEstimator est;
  SiteInfo site = site_with_field();
  site.vehicle = vehicle;
  const toml::table table = toml::parse(options);
  EXPECT_TRUE(est.configure(PluginConfig{table, "test", "", site}).is_ok());
  const double heading = 0.0, course = navmath::deg_to_rad(90.0);
  const Trajectory traj = move(heading, course, 3.0, 1.0, 5.0);
  Feed f;
  f.mag_hz = 50.0;
  feed(est, traj, 0.0, 40.0, f);
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.validity & kNavPositionValid);
  const Vector3d dv = navmath::to_eigen(n.v_ned_m_s) - traj(40.0 - 0.01).v_ned_m_s;
  return {navmath::rad_to_deg(std::abs(navmath::wrap_pi(yaw_of(n) - heading))), dv.norm()};
}

TEST(InsEstimator, AMultirotorFlyingSidewaysIsNotPulledTowardsItsNose) {
  for (VehicleKind v : {VehicleKind::kMultirotor, VehicleKind::kGeneric}) {
    const SidewaysErrors e = fly_sideways(v);
    EXPECT_LT(e.heading_deg, 1.0) << to_string(v);
    EXPECT_LT(e.velocity_m_s, 0.1) << to_string(v);
  }
  // The ground vehicle's constraint, forced onto the same flight, is what pulls it.
  const SidewaysErrors forced = fly_sideways(VehicleKind::kMultirotor, "nhc = \"on\"");
  EXPECT_GT(std::max(forced.heading_deg / 1.0, forced.velocity_m_s / 0.1), 5.0)
      << forced.heading_deg << " deg, " << forced.velocity_m_s << " m/s";
}

TEST(InsOptions, TheVehicleDecidesTheGroundModelsAndAnOptionForcesThem) {
  struct Case {
    const char* doc;
    VehicleKind vehicle;
    bool nhc, course_heading;
  };
  for (const Case& c : {Case{"", VehicleKind::kGround, true, true}, Case{"", VehicleKind::kGeneric, false, false},
                        Case{"", VehicleKind::kMultirotor, false, false},
                        Case{"nhc = \"on\"", VehicleKind::kMultirotor, true, false},
                        Case{"nhc = \"off\"\ncourse_heading = \"off\"", VehicleKind::kGround, false, false},
                        Case{"course_heading = \"on\"", VehicleKind::kGeneric, false, true}}) {
    InsParams p{};
    ASSERT_TRUE(load_ins_params(toml::parse(c.doc), c.vehicle, p).is_ok()) << c.doc;
    EXPECT_EQ(p.nhc, c.nhc) << c.doc << " / " << to_string(c.vehicle);
    EXPECT_EQ(p.course_heading, c.course_heading) << c.doc << " / " << to_string(c.vehicle);
  }
  // What the choices do not allow is the runtime's validation's to reject (the loader checks
  // nothing again): against the declared table, the message names the choices.
  const std::vector<config::Issue> issues = validation_issues("nhc = \"yes\"");
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_NE(issues[0].message.find("\"auto\", \"on\", \"off\""), std::string::npos) << issues[0].format();
}

TEST(InsEstimator, NonHolonomicConstraintCutsSidewaysDriftInAnOutage) {
  const double with = cross_track_after_outage(true);
  const double without = cross_track_after_outage(false);
  std::printf("cross-track after the outage: %.3f m with the constraint, %.3f m without\n", with, without);
  EXPECT_LT(with, 0.5 * without) << "with " << with << " m, without " << without << " m";
}

TEST(InsEstimator, DeadReckoningCovarianceGrowsAndRecoversWithGnss) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = drive(1.0, 3.0, 1.0, 10.0);
  Feed f;
  f.gnss_until_s = 40.0;
  feed(est, traj, 0.0, 40.0, f);
  NavState n;
  est.output(n);
  EXPECT_FALSE(n.health & kHealthDeadReckoning);
  double prev = n.pos_var_m2[0] + n.pos_var_m2[1];
  const double at_loss = prev;
  for (int k = 0; k < 20; ++k) {
    feed(est, traj, 40.0 + k, 41.0 + k, f);
    est.output(n);
    const double now = n.pos_var_m2[0] + n.pos_var_m2[1];
    EXPECT_GT(now, prev) << "second " << k;
    prev = now;
  }
  EXPECT_TRUE(n.health & kHealthDeadReckoning);
  EXPECT_GT(prev, 2.0 * at_loss);
  f.gnss_until_s = 1e9;
  feed(est, traj, 60.0, 65.0, f);
  est.output(n);
  EXPECT_FALSE(n.health & kHealthDeadReckoning);
  EXPECT_LT(n.pos_var_m2[0] + n.pos_var_m2[1], prev);
}

TEST(InsEstimator, RejectsAnOutlierFixAndReportsItsTestRatio) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  const Trajectory traj = drive(0.0, 3.0, 1.0, 10.0);
  Feed f;
  feed(est, traj, 0.0, 30.0, f);
  NavState before;
  est.output(before);
  GnssFix bad = fix_at(traj, 30.0);
  bad.lat_deg += 0.005;  // ~550 m north
  bad.t_ns = to_ns(30.0);
  est.on_gnss(bad);
  NavState after;
  est.output(after);
  EXPECT_GT(after.gnss_pos_test_ratio, 1.0f);
  EXPECT_TRUE(after.health & kHealthGnssRejected);
  EXPECT_LT(std::abs(after.p_ned_m[0] - before.p_ned_m[0]), 1.0);
}

TEST(InsEstimator, IgnoresFixesWithoutPositionAndBadImuSamples) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  GnssFix none;
  none.t_ns = 1;
  est.on_gnss(none);  // fix_type kNone, NaN position
  ImuSample bad;
  bad.t_ns = 2;
  bad.gyro_rad_s = {kNaN, 0.0, 0.0};
  est.on_imu(bad);
  EXPECT_EQ(est.dropped_samples(), 1u);
  NavState n;
  est.output(n);
  EXPECT_FALSE(n.validity & kNavPositionValid);
}

TEST(InsEstimator, FixTypeNotGgaQualityDecidesWhetherAFixHasAPosition) {
  // A source that fills GnssFix directly (the simulator), or a receiver sending RMC without GGA,
  // leaves gga_quality at 0: the fix type alone says whether the fix carries a position.
  const Trajectory traj = still(0.0, 0.0, 0.0);
  for (const FixType type : {FixType::k3D, FixType::kNone}) {
    InsEstimator est;
    est.configure(InsParams{}, SiteInfo{});
    for (int i = 0; i < 300; ++i) {
      const double t = i * 0.01;
      if (i % 20 == 0) {
        GnssFix fix = fix_at(traj, t);
        fix.gga_quality = 0;
        fix.fix_type = type;
        est.on_gnss(fix);
      }
      est.on_imu(imu_at(traj, t));
    }
    NavState n;
    est.output(n);
    EXPECT_EQ((n.validity & kNavPositionValid) != 0, type == FixType::k3D)
        << "fix type " << static_cast<int>(type);
  }
}

// Position variances after 10 s at rest with 5 Hz fixes of the given reported DOPs.
Vector3d position_variance_with_dops(float hdop, float vdop) {
  const Trajectory traj = still(0.0, 0.0, 0.0);
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  for (int i = 0; i < 1000; ++i) {
    const double t = i * 0.01;
    if (i % 20 == 0) {
      GnssFix fix = fix_at(traj, t);
      fix.hdop = hdop;
      fix.vdop = vdop;
      est.on_gnss(fix);
    }
    est.on_imu(imu_at(traj, t));
  }
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.validity & kNavPositionValid);
  return navmath::to_eigen(n.pos_var_m2);
}

TEST(InsEstimator, ReceiverReportedDopsSetTheWeightOfEachFix) {
  const Vector3d good = position_variance_with_dops(0.9f, kNaN);
  const Vector3d poor = position_variance_with_dops(4.0f, kNaN);
  const Vector3d good_vdop = position_variance_with_dops(0.9f, 0.9f);
  EXPECT_GT(poor.x(), 2.0 * good.x());  // a worse HDOP counts for less
  EXPECT_GT(poor.z(), 2.0 * good.z());  // no VDOP: the vertical follows HDOP
  EXPECT_LT(good_vdop.z(), 0.7 * good.z());  // a reported VDOP replaces the assumed 2 x HDOP
  EXPECT_NEAR(good_vdop.x(), good.x(), 1e-9);
}

TEST(InsEstimator, ReinitialisesFromAnotherEstimate) {
  InsEstimator est;
  est.configure(InsParams{}, SiteInfo{});
  NavState from;
  from.validity = kNavAttitudeValid | kNavHeadingValid | kNavVelocityValid | kNavPositionValid;
  from.q_nb = navmath::to_array(navmath::quat_from_euler(0.0, 0.0, 1.2));
  from.v_ned_m_s = {3.0, 4.0, 0.0};
  from.lat_deg = 30.0;
  from.lon_deg = 10.0;
  from.alt_m = 50.0;
  from.pos_var_m2 = {4.0, 4.0, 9.0};
  est.reinitialise(from);
  NavState n;
  est.output(n);
  EXPECT_TRUE(n.validity & kNavPositionValid);
  EXPECT_NEAR(n.lat_deg, 30.0, 1e-12);
  EXPECT_NEAR(n.euler_rad[2], 1.2, 1e-9);
  EXPECT_NEAR(n.v_ned_m_s[1], 4.0, 1e-12);
}

TEST(InsOptions, DefaultsMatchParams) {
  // Every declared default, loaded over a struct of different values, gives the struct's defaults.
  const OptionTable t = ins_options();
  std::string doc;
  for (std::size_t i = 0; i < t.size; ++i) {
    if (t.specs[i].default_toml != nullptr && t.specs[i].default_toml[0] != '\0') {
      doc += std::string(t.specs[i].key) + " = " + t.specs[i].default_toml + "\n";
    }
  }
  const toml::table table = toml::parse(doc);
  InsParams p{};
  // Scramble the struct first so that loading really has to put each value back.
  p.gyro_noise_rad_s_sqrt_hz = p.accel_noise_m_s2_sqrt_hz = p.gnss_uere_m = p.nhc_rate_hz = -1.0;
  p.odom_pull_time_s = -1.0;
  p.zupt = p.nhc = p.course_heading = p.mag_heading = false;
  p.gnss_reset_after_rejections = -1;
  ASSERT_TRUE(load_ins_params(table, VehicleKind::kGround, p).is_ok());
  const InsParams d{};
#define INSD_EXPECT_SAME(field) EXPECT_EQ(p.field, d.field) << #field
  INSD_EXPECT_SAME(gyro_noise_rad_s_sqrt_hz); INSD_EXPECT_SAME(accel_noise_m_s2_sqrt_hz);
  INSD_EXPECT_SAME(gyro_bias_walk_rad_s2_sqrt_hz); INSD_EXPECT_SAME(accel_bias_walk_m_s3_sqrt_hz);
  INSD_EXPECT_SAME(gyro_bias_init_rad_s); INSD_EXPECT_SAME(accel_bias_init_m_s2);
  INSD_EXPECT_SAME(gyro_bias_warm_rad_s); INSD_EXPECT_SAME(accel_bias_warm_m_s2);
  INSD_EXPECT_SAME(align_static_s); INSD_EXPECT_SAME(align_speed_m_s);
  INSD_EXPECT_SAME(align_tilt_sigma_deg); INSD_EXPECT_SAME(align_heading_sigma_deg);
  INSD_EXPECT_SAME(gnss_uere_m); INSD_EXPECT_SAME(gnss_vdop_per_hdop);
  INSD_EXPECT_SAME(gnss_vel_noise_m_s); INSD_EXPECT_SAME(gnss_latency_s);
  INSD_EXPECT_SAME(gnss_gate_scale); INSD_EXPECT_SAME(gnss_reset_after_rejections);
  INSD_EXPECT_SAME(gnss_timeout_s); INSD_EXPECT_SAME(zupt); INSD_EXPECT_SAME(zupt_noise_m_s);
  INSD_EXPECT_SAME(zaru_noise_rad_s); INSD_EXPECT_SAME(rest_window_s);
  INSD_EXPECT_SAME(rest_gyro_std_rad_s); INSD_EXPECT_SAME(rest_accel_std_m_s2);
  INSD_EXPECT_SAME(rest_accel_shift_m_s2); INSD_EXPECT_SAME(rest_max_speed_m_s);
  INSD_EXPECT_SAME(nhc); INSD_EXPECT_SAME(course_heading); INSD_EXPECT_SAME(nhc_noise_m_s); INSD_EXPECT_SAME(nhc_vertical_noise_m_s);
  INSD_EXPECT_SAME(nhc_rate_hz); INSD_EXPECT_SAME(mag_heading);
  INSD_EXPECT_SAME(mag_heading_noise_deg); INSD_EXPECT_SAME(mag_norm_tolerance);
  INSD_EXPECT_SAME(mag_dip_tolerance_deg); INSD_EXPECT_SAME(mag_rate_hz);
  INSD_EXPECT_SAME(odom_pull_time_s);
#undef INSD_EXPECT_SAME
  // No default: the GNSS source's wander (NaN = white) unless an option says otherwise.
  EXPECT_TRUE(std::isnan(p.gnss_error_tau_s) && std::isnan(p.gnss_error_sigma_m));
  EXPECT_EQ(p.lever_arm_m, d.lever_arm_m);
}

// The declared ranges and types reject these when the runtime validates a config (the loader
// re-checks nothing): each is one issue naming its key.
TEST(InsOptions, TheDeclarationRejectsOutOfRangeValuesAndWrongTypes) {
  for (const char* doc : {"gnss_uere_m = -3.0", "zupt = 1", "gnss_reset_after_rejections = 2.5",
                          "lever_arm_m = [0.0, 0.0, 80.0]", "lever_arm_m = [0.0, 0.0]"}) {
    const std::vector<config::Issue> issues = validation_issues(doc);
    ASSERT_EQ(issues.size(), 1u) << doc;
    const std::string key(doc, std::string(doc).find(' '));
    EXPECT_EQ(issues[0].key.rfind(key, 0), 0u) << issues[0].format();
  }
}

TEST(InsOptions, IntegersAreValidFloats) {
  InsParams p{};
  ASSERT_TRUE(load_ins_params(toml::parse("lever_arm_m = [0.5, -0.2, 1]"), VehicleKind::kGround, p).is_ok());
  EXPECT_EQ(p.lever_arm_m, Vector3d(0.5, -0.2, 1.0));
}

}  // namespace
}  // namespace insd::ins::testing
