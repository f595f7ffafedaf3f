// The rest-to-rest bridge (rest_bridge.hpp): a short motion between two rests measured by its own
// strapdown, its end velocity's expected share removed, blended with the local position by variance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "insd/ins/rest_bridge.hpp"

namespace insd::ins {
namespace {

using Eigen::Vector3d;

constexpr double kDt_s = 0.01;
constexpr double kG = 9.80665;
constexpr double kArw = 0.03 * 3.14159265358979 / 180.0;  // ITG-3200: 0.03 deg/s/sqrt(Hz)

// A level vehicle facing north (body FRD = NED) on a 1.00 m drive: 2 s at rest, 1 s at 0.25 m/s^2,
// 3 s at 0.25 m/s, 1 s at -0.25 m/s^2, then at rest. The gyro reads `gyro_error` (rad/s, body)
// once the motion starts, a turn rate `yaw_rate` during it. The local position reports
// `local_fraction` of the true displacement with a standard deviation growing to `local_sd_m`.
struct Drive {
  Vector3d gyro_error = Vector3d::Zero();
  double yaw_rate = 0.0;
  double cruise_s = 3.0;
  double local_fraction = 0.9;
  double local_sd_m = 0.06;

  // Runs it; returns whether the bridge closed, with its correction.
  bool run(Vector3d& correction) const {
    RestBridge bridge(kArw);
    const double t_end = 2.0 + 1.0 + cruise_s + 1.0 + 2.0;
    double v = 0.0, x = 0.0, yaw = 0.0;
    bool closed = false;
    for (double t = 0.0; t < t_end; t += kDt_s) {
      const double tm = t - 2.0;
      double a = 0.0;
      if (tm >= 0.0 && tm < 1.0) a = 0.25;
      else if (tm >= 1.0 + cruise_s && tm < 2.0 + cruise_s) a = -0.25;
      const bool moving = tm >= 0.0 && tm < 2.0 + cruise_s;
      RestBridge::Step s;
      s.dt_s = kDt_s;
      s.accel_m_s2 = Vector3d(a, 0.0, -kG);  // specific force, level: the ramp along x
      s.gyro_rad_s = moving ? Vector3d(gyro_error + Vector3d(0.0, 0.0, yaw_rate)) : Vector3d::Zero();
      yaw += moving ? yaw_rate * kDt_s : 0.0;
      s.q_nb = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
      s.gravity_down_m_s2 = kG;
      // The estimator's rest lets go 0.25 s into the motion and begins 0.3 s before its end.
      s.at_rest = tm < 0.25 || tm > 1.7 + cruise_s;
      v += a * kDt_s;
      x += v * kDt_s;
      const double grown = std::clamp(tm / (2.0 + cruise_s), 0.0, 1.0);
      s.local_ned_m = Vector3d(local_fraction * x, 0.0, 0.0);
      s.local_var_m2 = Vector3d::Constant(std::pow(local_sd_m * grown, 2));
      Vector3d c;
      if (bridge.step(s, c)) {
        correction = c;
        closed = true;
      }
    }
    return closed;
  }
};

TEST(RestBridge, ADriveTheLocalPositionReadShortIsBridgedBackTowardsOneMetre) {
  Drive d;  // the local position says 0.90 m, +-0.06 m; the strapdown sees the true 1.00 m
  Vector3d c;
  ASSERT_TRUE(d.run(c));
  // Weighted: the bridge's sigma over 7 s (0.03 m) against the local position's 0.06 m.
  EXPECT_GT(c.x(), 0.06);
  EXPECT_LT(c.x(), 0.10);
  EXPECT_NEAR(c.y(), 0.0, 1e-6);
  EXPECT_EQ(c.z(), 0.0);  // horizontal only
}

TEST(RestBridge, AConfidentLocalPositionIsLeftAlmostAsItIs) {
  Drive d;
  d.local_sd_m = 0.005;  // far below the bridge's own sigma
  Vector3d c;
  ASSERT_TRUE(d.run(c));
  EXPECT_LT(std::abs(c.x()), 0.01);
}

TEST(RestBridge, RemovesTheShareOfADriftingTiltThatTheEndVelocityShows) {
  // A pitch-rate error of 1 mrad/s from the start of the motion: the tilt grows, the strapdown's
  // velocity runs off as g e t^2 / 2, its displacement by g e t^3 / 6 (about 0.6 m here). The
  // local position is left out (sigma 10 m): the correction is the bridge's displacement.
  Drive d;
  d.gyro_error = Vector3d(0.0, 1e-3, 0.0);
  d.local_fraction = 0.0;
  d.local_sd_m = 10.0;
  Vector3d c;
  ASSERT_TRUE(d.run(c));
  // Without the end velocity's share the free strapdown is 0.3-0.9 m off; with it, within 0.1 m.
  EXPECT_NEAR(c.x(), 1.0, 0.1);
}

TEST(RestBridge, LeavesATurnToTheFilter) {
  Drive d;
  d.yaw_rate = 0.3;  // 17 deg/s through the motion: the gyro's scale error is no longer bounded
  Vector3d c;
  EXPECT_FALSE(d.run(c));
}

TEST(RestBridge, LeavesALongMotionToTheFilter) {
  Drive d;
  d.cruise_s = 70.0;  // beyond kMaxMotion_s: the strapdown alone has long drifted
  Vector3d c;
  EXPECT_FALSE(d.run(c));
}

}  // namespace
}  // namespace insd::ins
