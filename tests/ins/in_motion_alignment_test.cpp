// InMotionAlignment on its own: the acceleration from two GNSS velocities is removed from the
// integrated specific force before leveling, the baseline must be 0.3-1.05 s, and the first
// position is the average of the last second's fixes moved forward by the GNSS velocity.
#include "insd/ins/in_motion_alignment.hpp"

#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"

namespace insd::ins {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kG = 9.8;
constexpr std::int64_t kSecond_ns = 1'000'000'000;

// A level body heading north, accelerating north at a_m_s2 for 1 s from 3 m/s: FRD specific
// force (a, 0, -g) integrated at 100 Hz, a fix with velocity at the start and at the end.
struct LevelAcceleration {
  InMotionAlignment align;
  Vector2d v_end{0.0, 0.0};
  explicit LevelAcceleration(double a_m_s2) {
    align.mark(0, Vector2d(3.0, 0.0), {}, false, 1.0, 1.0);
    for (int i = 0; i < 100; ++i) align.integrate(Vector3d(a_m_s2, 0.0, -kG), 0.01);
    v_end = Vector2d(3.0 + a_m_s2, 0.0);
  }
};

TEST(InMotionAlignment, RemovesTheGnssAccelerationBeforeLeveling) {
  LevelAcceleration run(2.0);
  InMotionAlignment::Solution sol;
  ASSERT_TRUE(run.align.solve(kSecond_ns, run.v_end, 2.0, Vector3d::Zero(), sol));
  EXPECT_NEAR(sol.accel_ned_m_s2.x(), 2.0, 1e-9);
  EXPECT_NEAR(sol.yaw_rad, 0.0, 1e-12);
  // Leveling the raw specific force would read atan(2 / 9.8) = 11.5 deg of pitch.
  EXPECT_NEAR(navmath::rad_to_deg(sol.level.pitch_rad), 0.0, 0.05);
  EXPECT_NEAR(navmath::rad_to_deg(sol.level.roll_rad), 0.0, 0.05);
}

TEST(InMotionAlignment, RemovesAKnownAccelerometerBias) {
  LevelAcceleration run(0.0);
  InMotionAlignment::Solution with_bias, without;
  // A bias of 0.17 m/s^2 along x tilts the leveling by about 1 deg unless it is removed.
  ASSERT_TRUE(run.align.solve(kSecond_ns, run.v_end, 2.0, Vector3d(0.17, 0.0, 0.0), with_bias));
  ASSERT_TRUE(run.align.solve(kSecond_ns, run.v_end, 2.0, Vector3d::Zero(), without));
  EXPECT_NEAR(std::abs(navmath::rad_to_deg(with_bias.level.pitch_rad - without.level.pitch_rad)),
              navmath::rad_to_deg(std::atan(0.17 / kG)), 0.01);
}

TEST(InMotionAlignment, NeedsTheSpeedAndABaselineOfAtLeastAThirdOfASecond) {
  LevelAcceleration run(1.0);
  InMotionAlignment::Solution sol;
  EXPECT_FALSE(run.align.solve(kSecond_ns, run.v_end, 5.0, Vector3d::Zero(), sol));  // too slow
  EXPECT_FALSE(run.align.solve(kSecond_ns / 5, run.v_end, 2.0, Vector3d::Zero(), sol));
  EXPECT_FALSE(run.align.solve(2 * kSecond_ns, run.v_end, 2.0, Vector3d::Zero(), sol));
  InMotionAlignment empty;
  EXPECT_FALSE(empty.solve(kSecond_ns, run.v_end, 2.0, Vector3d::Zero(), sol));
}

TEST(InMotionAlignment, AveragesTheLastSecondsFixesMovedOnByTheirVelocity) {
  // Five fixes at 5 Hz of a vehicle going east at 10 m/s, each 0.2 s apart (2 m), all exact:
  // moved forward, every one lands on the newest fix.
  const double lat0 = navmath::deg_to_rad(45.0), lon0 = navmath::deg_to_rad(7.0);
  const double m_per_rad_lon = 6378137.0 * std::cos(lat0);
  InMotionAlignment align;
  const Vector2d v(0.0, 10.0);
  for (int i = 0; i < 5; ++i) {
    const double lon = lon0 + 2.0 * i / m_per_rad_lon;
    align.mark(i * kSecond_ns / 5, v, {lat0, lon, 100.0}, true, 25.0, 100.0);
  }
  const double lon_now = lon0 + 10.0 / m_per_rad_lon;
  const InMotionAlignment::AveragedFix avg =
      align.average_recent({kSecond_ns, {lat0, lon_now, 100.0}, true, 25.0, 100.0, 0.0}, v, 0.05);
  EXPECT_NEAR((avg.antenna.lon_rad - lon_now) * m_per_rad_lon, 0.0, 0.05);
  EXPECT_NEAR((avg.antenna.lat_rad - lat0) * 6378137.0, 0.0, 0.05);
  // Six fixes of 25 m^2 each (the velocity noise over a second adds little): about 25 / 6.
  EXPECT_LT(avg.var_h_m2, 25.0 / 5.0);
  EXPECT_GT(avg.var_h_m2, 25.0 / 6.0);
  // A geoid term is common to every fix: it is not averaged down.
  const InMotionAlignment::AveragedFix msl = align.average_recent(
      {kSecond_ns, {lat0, lon_now, 100.0}, true, 25.0, 100.0, 900.0}, v, 0.05);
  EXPECT_NEAR(msl.var_v_m2 - avg.var_v_m2, 900.0, 1e-9);
}

}  // namespace
}  // namespace insd::ins
