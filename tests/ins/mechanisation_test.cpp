// Strapdown mechanisation against synthetic trajectories with perfect (or known-biased) sensors.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "insd/ins/strapdown.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic.hpp"

namespace insd::ins::testing {
namespace {

namespace wgs84 = navmath::wgs84;
using Eigen::Vector3d;

NavSolution start_of(const Trajectory& traj) {
  const Kinematics k = traj(0.0);
  NavSolution s;
  const wgs84::Geodetic g = wgs84::geodetic_from_ned(kTestOrigin, k.p_ned_m);
  s.lat_rad = g.lat_rad;
  s.lon_rad = g.lon_rad;
  s.alt_m = g.alt_m;
  s.v_ned_m_s = k.v_ned_m_s;
  s.q_nb = navmath::quat_from_euler(k.rpy_rad);
  return s;
}

// Integrates the mechanisation over [0, t_end] at rate_hz from the sensors' readings at the
// middle of each step.
NavSolution run(const Trajectory& traj, double t_end, double rate_hz, const SensorErrors& err = {},
                const Vector3d& bias_removed_g = Vector3d::Zero(),
                const Vector3d& bias_removed_a = Vector3d::Zero()) {
  NavSolution s = start_of(traj);
  const double dt = 1.0 / rate_hz;
  const int n = static_cast<int>(std::lround(t_end * rate_hz));
  for (int i = 0; i < n; ++i) {
    const ImuSample m = imu_at(traj, (i + 0.5) * dt, err);
    mechanise(s, navmath::to_eigen(m.gyro_rad_s) - bias_removed_g,
              navmath::to_eigen(m.accel_m_s2) - bias_removed_a, dt);
  }
  return s;
}

Vector3d ned_of(const NavSolution& s) {
  return wgs84::ned_from_geodetic(kTestOrigin, {s.lat_rad, s.lon_rad, s.alt_m});
}

TEST(Strapdown, StaysAtRestWithPerfectSensors) {
  const Trajectory still = [](double) {
    Kinematics k;
    k.rpy_rad = {0.05, -0.03, 1.0};
    return k;
  };
  const NavSolution s = run(still, 120.0, 100.0);
  EXPECT_LT(ned_of(s).norm(), 0.05);  // an unaided INS with a 1 mg bias would be 70 m off
  EXPECT_LT(s.v_ned_m_s.norm(), 1e-3);
  EXPECT_LT(navmath::angle_between(s.q_nb, navmath::quat_from_euler(0.05, -0.03, 1.0)), 1e-6);
}

TEST(Strapdown, StaticDriftIsWhatTheAccelerometerBiasExplains) {
  const Trajectory still = [](double) { return Kinematics{}; };  // level, facing north
  SensorErrors err;
  err.accel_bias_m_s2 = {0.01, 0.0, 0.0};
  const double t = 20.0;
  const NavSolution s = run(still, t, 100.0, err);
  const double expected = 0.5 * 0.01 * t * t;  // Schuler feedback is negligible over 20 s
  EXPECT_NEAR(ned_of(s).x(), expected, 0.02 * expected);
  EXPECT_LT(std::abs(ned_of(s).y()), 0.02 * expected);
  EXPECT_NEAR(s.v_ned_m_s.x(), 0.01 * t, 0.02 * 0.01 * t);
}

TEST(Strapdown, FollowsConstantAcceleration) {
  const double a = 1.5;
  const Trajectory accel = [a](double t) {
    Kinematics k;
    k.p_ned_m = {0.5 * a * t * t, 0.0, 0.0};
    k.v_ned_m_s = {a * t, 0.0, 0.0};
    k.a_ned_m_s2 = {a, 0.0, 0.0};
    return k;
  };
  const double t = 20.0;
  const NavSolution s = run(accel, t, 200.0);
  EXPECT_LT((ned_of(s) - Vector3d(0.5 * a * t * t, 0.0, 0.0)).norm(), 0.05);  // of 300 m
  EXPECT_LT((s.v_ned_m_s - Vector3d(a * t, 0.0, 0.0)).norm(), 0.005);
}

TEST(Strapdown, ClosesAConstantRateTurn) {
  const double v = 10.0, radius = 50.0, w = v / radius;  // clockwise seen from above
  const Trajectory circle = [=](double t) {
    Kinematics k;
    const double yaw = w * t;
    // Starts at the origin heading north, centre to the east.
    k.p_ned_m = {radius * std::sin(yaw), radius * (1.0 - std::cos(yaw)), 0.0};
    k.v_ned_m_s = {v * std::cos(yaw), v * std::sin(yaw), 0.0};
    k.a_ned_m_s2 = {-v * w * std::sin(yaw), v * w * std::cos(yaw), 0.0};
    k.rpy_rad = {0.0, 0.0, yaw};
    k.rpy_rate_rad_s = {0.0, 0.0, w};
    return k;
  };
  const double lap = 2.0 * std::numbers::pi / w;
  const NavSolution s = run(circle, lap, 200.0);
  EXPECT_LT(ned_of(s).norm(), 0.1);                                        // back at the start
  EXPECT_LT((s.v_ned_m_s - Vector3d(v, 0.0, 0.0)).norm(), 0.01);           // heading north again
  EXPECT_NEAR(navmath::wrap_pi(navmath::euler_from_quat(s.q_nb).z()), 0.0, 5e-4);
}

TEST(Strapdown, LocalOffsetAndDisplaceAreInverse) {
  NavSolution s;
  s.lat_rad = 0.7;
  s.lon_rad = -1.2;
  s.alt_m = 350.0;
  NavSolution moved = s;
  const Vector3d d(120.0, -80.0, 4.0);
  displace(moved, d);
  EXPECT_LT((local_offset_ned(s, moved.lat_rad, moved.lon_rad, moved.alt_m) - d).norm(), 1e-6);
  // and agrees with the exact NED of navmath to first order over 150 m
  const Vector3d exact = wgs84::ned_from_geodetic({s.lat_rad, s.lon_rad, s.alt_m},
                                                  {moved.lat_rad, moved.lon_rad, moved.alt_m});
  EXPECT_LT((exact - d).norm(), 0.01);
}

}  // namespace
}  // namespace insd::ins::testing
