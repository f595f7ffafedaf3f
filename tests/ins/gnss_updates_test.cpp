// The GNSS measurement models and the rejection policy, each on its own.
#include "insd/ins/gnss_updates.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/ins/gnss_rejection_policy.hpp"
#include "insd/ins/ins_options.hpp"

namespace insd::ins {
namespace {

ErrorStateFilter filter_at(double lat_rad, double lon_rad, double alt_m) {
  ErrorStateFilter kf;  // unit covariance, no correlations
  kf.x.nav.lat_rad = lat_rad;
  kf.x.nav.lon_rad = lon_rad;
  kf.x.nav.alt_m = alt_m;
  return kf;
}

TEST(GnssUpdates, APositionWithoutAltitudeUpdatesNorthAndEastOnly) {
  ErrorStateFilter kf = filter_at(0.7, 0.1, 100.0);
  // 1e-6 rad north (about 6.4 m) and 5 m up, but the fix has no altitude.
  const GnssPositionMeasurement z{{0.7 + 1e-6, 0.1, 105.0}, false, 4.0, 9.0};
  const UpdateResult r = update_gnss_position(kf, InsParams{}, z, 0.0);
  ASSERT_TRUE(r.accepted);
  EXPECT_GT(kf.x.nav.lat_rad, 0.7);
  EXPECT_DOUBLE_EQ(kf.x.nav.alt_m, 100.0);
  EXPECT_DOUBLE_EQ(kf.p(kPos + 2, kPos + 2), 1.0);

  ErrorStateFilter kf3 = filter_at(0.7, 0.1, 100.0);
  const GnssPositionMeasurement z3{{0.7 + 1e-6, 0.1, 105.0}, true, 4.0, 9.0};
  ASSERT_TRUE(update_gnss_position(kf3, InsParams{}, z3, 0.0).accepted);
  // Unit prior, 9 m^2 measurement: a tenth of the 5 m.
  EXPECT_NEAR(kf3.x.nav.alt_m, 100.5, 1e-6);
}

TEST(GnssUpdates, AnOldVelocityIsComparedWithTheVelocityAtItsEpoch) {
  // Now 2 m/s north after accelerating at 2 m/s^2: a fix 0.5 s old saying 1 m/s agrees.
  ErrorStateFilter kf = filter_at(0.7, 0.1, 100.0);
  kf.x.nav.v_ned_m_s = Eigen::Vector3d(2.0, 0.0, 0.0);
  const GnssVelocityMeasurement z{Eigen::Vector2d(1.0, 0.0), false, 0.0};
  const Eigen::Vector3d accel(2.0, 0.0, 0.0);
  const UpdateResult r =
      update_gnss_velocity(kf, InsParams{}, z, Eigen::Vector3d::Zero(), accel, 0.5);
  ASSERT_TRUE(r.accepted);
  EXPECT_NEAR(r.test_ratio, 0.0, 1e-12);
  EXPECT_NEAR(kf.x.nav.v_ned_m_s.x(), 2.0, 1e-12);
}

// The receiver's wander: the option, else the GNSS source's, else a multirotor's receiver class,
// else white; with it modelled a fix's sigma is its white part only.
TEST(GnssUpdates, TheWanderIsTheOptionsTheSourcesOrTheMultirotorsReceiverClass) {
  const toml::table none;
  InsParams uav{};
  SiteInfo site;
  site.vehicle = VehicleKind::kMultirotor;
  ASSERT_TRUE(load_ins_params(none, site, uav).is_ok());
  EXPECT_EQ(uav.gnss_error_tau_s, kConsumerGnssErrorTau_s);
  EXPECT_EQ(uav.gnss_error_sigma_m, kConsumerGnssErrorSigma_m);
  EXPECT_TRUE(gnss_error_modelled(uav));
  EXPECT_EQ(gnss_fix_uere_m(uav), kConsumerGnssWhiteUere_m);

  // The source knows its receiver better: NaN here, resolved from the site in InsFilter::configure.
  site.gnss_error_tau_s = 30.0;
  site.gnss_error_sigma_m = 2.5;
  InsParams sourced{};
  ASSERT_TRUE(load_ins_params(none, site, sourced).is_ok());
  EXPECT_TRUE(std::isnan(sourced.gnss_error_tau_s) && std::isnan(sourced.gnss_error_sigma_m));

  // An explicit option wins over both; tau 0 is white, and then the whole UERE is the fix's.
  InsParams white{};
  ASSERT_TRUE(load_ins_params(toml::parse("gnss_error_tau_s = 0.0"), site, white).is_ok());
  EXPECT_FALSE(gnss_error_modelled(white));
  EXPECT_EQ(gnss_fix_uere_m(white), white.gnss_uere_m);

  // Any other vehicle without a source's wander stays white, its fixes DOP x gnss_uere_m.
  for (VehicleKind v : {VehicleKind::kGround, VehicleKind::kGeneric}) {
    InsParams p{};
    ASSERT_TRUE(load_ins_params(none, v, p).is_ok());
    EXPECT_FALSE(gnss_error_modelled(p));
    EXPECT_EQ(gnss_fix_uere_m(p), p.gnss_uere_m);
    EXPECT_EQ(p.gnss_white_uere_m, p.gnss_uere_m);
  }
}

TEST(GnssRejectionPolicy, ResetsOnlyAfterTheConfiguredRunOfRejectedPositions) {
  GnssRejectionPolicy policy;
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(policy.position_rejected_calls_for_reset(5));
  policy.position_accepted();  // the run is broken: counting starts again
  for (int i = 0; i < 4; ++i) EXPECT_FALSE(policy.position_rejected_calls_for_reset(5));
  EXPECT_TRUE(policy.position_rejected_calls_for_reset(5));
  EXPECT_EQ(policy.rejections_in_row(), 0);
  EXPECT_FALSE(policy.position_rejected_calls_for_reset(5));
}

}  // namespace
}  // namespace insd::ins
