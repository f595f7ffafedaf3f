// The INS's rest on the seed's chips (itg3200-adxl345): the zero-rate update learns the gyro's
// bias, not the end of a turn in place, and the turn the scale-factor term acts on is filter
// state (a reset forgets it).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include "insd/ins/ins_filter.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic.hpp"

namespace insd::ins::testing {
namespace {

using Eigen::Vector3d;
constexpr double kDt_s = 0.01;  // 100 Hz

InsParams seed_chip_params() {
  InsParams p;
  EXPECT_TRUE(load_ins_params(toml::parse("imu_model = \"itg3200-adxl345\""), VehicleKind::kGround, p).is_ok());
  return p;
}

InsSite seed_site() {
  InsSite s;
  s.origin_lat_deg = navmath::rad_to_deg(kTestOrigin.lat_rad);
  s.origin_lon_deg = navmath::rad_to_deg(kTestOrigin.lon_rad);
  s.origin_alt_m = kTestOrigin.alt_m;
  return s;
}

void feed(InsFilter& f, const Trajectory& traj, double t_s) {
  const ImuSample s = imu_at(traj, t_s);
  f.on_imu(s.t_ns, navmath::to_eigen(s.gyro_rad_s), navmath::to_eigen(s.accel_m_s2));
}

// 20 s at rest, a turn in place (1.5 s up to 6 deg/s, 8 s at it, 1.5 s down), then at rest: the
// seed's yaw holds. The end of the turn slows through the rest test's 2 deg/s.
Kinematics turn_in_place(double t) {
  constexpr double kRate = 6.0 * std::numbers::pi / 180.0, t0 = 20.0, ramp = 1.5, hold = 8.0;
  const double u = t - t0;
  double rate = 0.0, yaw = 0.0;
  if (u <= 0.0) {
  } else if (u < ramp) {
    rate = kRate * u / ramp;
    yaw = 0.5 * kRate * u * u / ramp;
  } else if (u < ramp + hold) {
    rate = kRate;
    yaw = 0.5 * kRate * ramp + kRate * (u - ramp);
  } else if (u < 2 * ramp + hold) {
    const double d = u - ramp - hold;
    rate = kRate * (1.0 - d / ramp);
    yaw = 0.5 * kRate * ramp + kRate * hold + kRate * d - 0.5 * kRate * d * d / ramp;
  } else {
    yaw = kRate * (ramp + hold);
  }
  Kinematics k;
  k.rpy_rad.z() = yaw;
  k.rpy_rate_rad_s.z() = rate;
  return k;
}

TEST(InsRestUpdates, TheZeroRateUpdateDoesNotLearnTheEndOfATurnAsBias) {
  InsFilter f;
  f.configure(seed_chip_params(), seed_site());
  const Trajectory traj = turn_in_place;
  double bias_before_turn = 0.0, worst_change = 0.0;
  bool rest_during_ramp_down = false;
  for (int i = 1; i <= 6000; ++i) {
    const double t = i * kDt_s;
    feed(f, traj, t);
    const double bz = f.state().kf.x.gyro_bias_rad_s.z();
    if (t < 20.0) bias_before_turn = bz;
    if (t > 20.0) worst_change = std::max(worst_change, std::abs(bz - bias_before_turn));
    if (t > 29.5 && t < 31.0 && f.state().at_rest) rest_during_ramp_down = true;
  }
  ASSERT_TRUE(f.state().aligned);
  // The rest test declared rest while the turn still slowed (what the gate is for)...
  EXPECT_TRUE(rest_during_ramp_down);
  // ...yet the vertical bias (truly zero) moved by less than 0.05 deg/s; fused, the turn's tail
  // moved it by 0.26 deg/s and the heading 3 deg off in the following rest (measured).
  EXPECT_LT(navmath::rad_to_deg(worst_change), 0.05);
  // The heading after the turn is the turn's (no bias to integrate afterwards).
  const double yaw_est = navmath::euler_from_quat(f.state().kf.x.nav.q_nb).z();
  const double yaw_error_deg = navmath::rad_to_deg(navmath::wrap_pi(yaw_est - turn_in_place(60.0).rpy_rad.z()));
  std::printf("bias change %.4f deg/s, heading error after 30 s at rest %.3f deg\n",
              navmath::rad_to_deg(worst_change), yaw_error_deg);
  EXPECT_NEAR(yaw_error_deg, 0.0, 0.5);
}

TEST(InsRestUpdates, AResetForgetsTheTurnRateTheScaleFactorActsOn) {
  InsFilter f;
  f.configure(seed_chip_params(), seed_site());
  const Trajectory traj = turn_in_place;
  for (int i = 1; i <= 2500; ++i) feed(f, traj, i * kDt_s);  // into the turn
  ASSERT_TRUE(f.state().aligned);
  EXPECT_GT(f.state().turn_rate_b_rad_s.norm(), 0.05);  // about the turn's 0.105 rad/s
  f.reinitialise(InsHandover{});
  EXPECT_EQ(f.state().turn_rate_b_rad_s, Vector3d::Zero());
}

// The seed's pitch holds: 30 s level, tilted nose-up to 90 deg over 3 s, 40 s at rest there.
Kinematics pitch_up(double t) {
  constexpr double t0 = 30.0, ramp = 3.0, kUp = std::numbers::pi / 2.0;
  Kinematics k;
  const double u = std::clamp((t - t0) / ramp, 0.0, 1.0);
  k.rpy_rad.y() = kUp * 0.5 * (1.0 - std::cos(std::numbers::pi * u));
  if (u > 0.0 && u < 1.0) k.rpy_rate_rad_s.y() = kUp * 0.5 * std::numbers::pi * std::sin(std::numbers::pi * u) / ramp;
  return k;
}

// The largest tilt error (deg) over the last 20 s of the nose-up rest, for an accelerometer with a
// calibrated ADXL345's bias and scale errors (1.3 % on z: the fresh seed draw's 2.6 sigma).
double nose_up_tilt_error_deg(const InsParams& params) {
  InsFilter f;
  f.configure(params, seed_site());
  const Vector3d scale(-0.0013, 0.002, 0.013), bias(0.02, -0.07, -0.03);
  double worst = 0.0;
  for (int i = 1; i <= 7300; ++i) {
    const double t = i * kDt_s;
    ImuSample s = imu_at(pitch_up, t);
    const Vector3d accel = navmath::to_eigen(s.accel_m_s2).cwiseProduct(Vector3d::Ones() + scale) + bias;
    f.on_imu(s.t_ns, navmath::to_eigen(s.gyro_rad_s), accel);
    if (t > 53.0) {
      const Vector3d down_true = navmath::quat_from_euler(pitch_up(t).rpy_rad).conjugate() * Vector3d::UnitZ();
      const Vector3d down_est = f.state().kf.x.nav.q_nb.conjugate() * Vector3d::UnitZ();
      worst = std::max(worst, navmath::rad_to_deg(std::atan2(down_true.cross(down_est).norm(), down_true.dot(down_est))));
    }
  }
  EXPECT_TRUE(f.state().aligned);
  return worst;
}

TEST(InsRestUpdates, ANoseUpRestKeepsItsTiltWhenTheAccelerometerHasScaleErrors) {
  const InsParams with_scale = seed_chip_params();
  ASSERT_GT(with_scale.accel_scale_sigma, 0.0);  // the chip's tolerance: scale states on
  InsParams without = with_scale;
  without.accel_scale_sigma = 0.0;
  const double err = nose_up_tilt_error_deg(with_scale), err_without = nose_up_tilt_error_deg(without);
  std::printf("nose-up tilt error: %.3f deg with scale states, %.3f deg without\n", err, err_without);
  // A scale error reads s g as a bias along whichever axis gravity is on: the bias learnt level is
  // wrong nose-up, and a filter sure of it puts the difference into the tilt.
  EXPECT_LT(err, 0.5);
  EXPECT_LT(err, 0.7 * err_without);
}

}  // namespace
}  // namespace insd::ins::testing
