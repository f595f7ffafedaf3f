// The GNSS measurement models and the rejection policy, each on its own.
#include "insd/ins/gnss_updates.hpp"

#include <gtest/gtest.h>

#include "insd/ins/gnss_rejection_policy.hpp"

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
