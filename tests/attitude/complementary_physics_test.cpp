// The complementary filter on the physics it must survive, not on the trials it was tuned on
// (issue 16): synthetic runs with a consumer MEMS IMU (gyro bias 1-2 deg/s, scale error 1-3 %),
//   (a) fast rotations (400 deg/s) separated by short pauses, too short for the rest detector;
//   (b) a magnet standing in the room (constant in NED) for 40 s, then gone, while the body turns;
//   (c) a magnet fixed to the sensor (constant in the body) from 30 s on;
//   (d) ten minutes of motion with no rest: the bias can only be learnt in motion.
// Errors are BROAD's (eval/attitude_error.hpp): heading and inclination RMSE over the run.
// Every bound is the figure measured after the change plus ~15 %; the figures before it are in the
// comments (the old defaults: proportional tilt/heading nudges with a 500 s integral, a gate that
// adopted any field disturbed for 30 s as the new reference).
#include <cmath>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "insd/attitude/complementary_filter.hpp"
#include "insd/eval/attitude_error.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "synthetic_imu.hpp"

namespace {

using insd::attitude::ComplementaryFilter;
using insd::attitude::testing::SensorModel;
using insd::attitude::testing::SyntheticImu;
using insd::navmath::deg_to_rad;
using insd::navmath::rad_to_deg;
using insd::navmath::to_eigen;

// A consumer MEMS IMU (BMI160 / ICM-20948 class, datasheet figures) at 200 Hz: gyro noise density
// 0.008 deg/s/sqrt(Hz), accelerometer 180 ug/sqrt(Hz), magnetometer 0.3 uT rms; the turn-on gyro
// bias and scale error of an uncalibrated part (issue 16: 0.5-2 deg/s, 1-3 %).
SensorModel consumer_mems() {
  SensorModel m;
  m.rate_hz = 200.0;
  m.gyro_noise_rad_s = deg_to_rad(0.008) * std::sqrt(m.rate_hz / 2.0);
  m.accel_noise_m_s2 = 180e-6 * 9.81 * std::sqrt(m.rate_hz / 2.0);
  m.mag_noise_uT = 0.3;
  m.gyro_bias_rad_s = Eigen::Vector3d(1.5, -1.0, 2.0) * (M_PI / 180.0);
  m.gyro_scale_error = Eigen::Vector3d(0.02, -0.015, 0.03);
  m.field_ned_uT = Eigen::Vector3d(20.0, 0.0, 45.0);
  return m;
}

struct Score {
  double heading_deg = 0.0, inclination_deg = 0.0;  // RMSE over the scored samples
  double heading_max_deg = 0.0;
};

// Runs `seconds` of the script; body_rate(t) gives the true body rate, disturb(t, sim) may set the
// simulator's disturbance fields. Scores every sample from `score_from_s` on.
Score run_scenario(double seconds, double score_from_s,
                   const std::function<Eigen::Vector3d(double)>& body_rate,
                   const std::function<void(double, SyntheticImu&)>& disturb = {},
                   ComplementaryFilter* out = nullptr) {
  SyntheticImu sim(consumer_mems(), insd::navmath::quat_from_euler(0.1, -0.05, 0.7));
  ComplementaryFilter f;
  insd::ImuSample imu;
  insd::MagSample mag;
  const double dt = sim.dt_s();
  const int n = static_cast<int>(std::lround(seconds / dt));
  double se_h = 0.0, se_i = 0.0, max_h = 0.0;
  int scored = 0;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    if (disturb) disturb(t, sim);
    sim.step(body_rate(t), imu, mag);
    f.update_imu(to_eigen(imu.gyro_rad_s), to_eigen(imu.accel_m_s2), dt);
    f.update_mag(to_eigen(mag.mag_uT), dt);
    if (t < score_from_s) continue;
    const auto e = insd::eval::broad_attitude_error(f.q_nb(), sim.q_nb());
    se_h += e.heading_rad * e.heading_rad;
    se_i += e.inclination_rad * e.inclination_rad;
    max_h = std::max(max_h, e.heading_rad);
    ++scored;
  }
  Score s;
  s.heading_deg = rad_to_deg(std::sqrt(se_h / scored));
  s.inclination_deg = rad_to_deg(std::sqrt(se_i / scored));
  s.heading_max_deg = rad_to_deg(max_h);
  if (out != nullptr) *out = f;
  return s;
}

void print(const char* name, const Score& s) {
  std::printf("complementary %-28s heading %6.2f (max %6.2f) inclination %6.2f deg\n", name,
              s.heading_deg, s.heading_max_deg, s.inclination_deg);
}

// Smooth motion on all three axes, never at rest (peak ~100 deg/s).
Eigen::Vector3d wander(double t) {
  return deg_to_rad(1.0) * Eigen::Vector3d(60.0 * std::sin(0.31 * t) + 20.0 * std::sin(1.7 * t),
                                            45.0 * std::sin(0.23 * t + 1.0) + 15.0 * std::sin(1.3 * t),
                                            70.0 * std::sin(0.17 * t + 2.0) + 25.0 * std::sin(0.9 * t));
}

// (a) 1 s turns at 400 deg/s about a changing axis, 1 s pauses (shorter than rest_time_s).
Eigen::Vector3d fast_turns(double t) {
  if (t < 2.0) return Eigen::Vector3d::Zero();
  const double u = t - 2.0;
  const int cycle = static_cast<int>(u / 2.0);
  if (u - 2.0 * cycle >= 1.0) return Eigen::Vector3d::Zero();
  static const Eigen::Vector3d kAxes[] = {{0, 0, 1}, {1, 0, 0}, {0, 0, -1}, {0, 1, 0},
                                          {1, 1, 1}, {0, -1, 0}, {-1, 0, 1}, {0, 0, 1}};
  return deg_to_rad(400.0) * kAxes[cycle % 8].normalized() * ((cycle / 8) % 2 == 0 ? 1.0 : -1.0);
}

TEST(ComplementaryPhysics, FastRotationsWithShortPauses) {
  const Score s = run_scenario(62.0, 2.0, fast_turns);
  print("fast rotations, pauses", s);
  EXPECT_LT(s.heading_deg, 13.4);      // measured 11.61 (before: 24.95)
  EXPECT_LT(s.inclination_deg, 5.85);  // measured 5.08 (before: 14.54)
}

TEST(ComplementaryPhysics, StationaryMagnetNearTheSensor) {
  // Before: heading 37.50 / 35.69 / 35.76, inclination 8.92 deg.
  const double measured_heading_deg[] = {18.15, 13.85, 13.85};
  int i = 0;
  for (const double uT : {10.0, 30.0, 50.0}) {
    // Mostly horizontal and across north: the worst case for heading.
    const Eigen::Vector3d d = uT * Eigen::Vector3d(-0.3, 0.9, 0.3).normalized();
    const Score s = run_scenario(150.0, 5.0, wander, [&](double t, SyntheticImu& sim) {
      sim.disturbance_ned_uT = (t >= 40.0 && t < 80.0) ? d : Eigen::Vector3d::Zero();
    });
    char name[64];
    std::snprintf(name, sizeof name, "stationary magnet %2.0f uT", uT);
    print(name, s);
    EXPECT_LT(s.heading_deg, 1.15 * measured_heading_deg[i++]) << uT << " uT";
    EXPECT_LT(s.inclination_deg, 3.85) << uT << " uT";  // measured 3.32
  }
}

TEST(ComplementaryPhysics, MagnetFixedToTheSensor) {
  const Score s = run_scenario(150.0, 5.0, wander, [](double t, SyntheticImu& sim) {
    sim.disturbance_body_uT = t >= 30.0 ? Eigen::Vector3d(8.0, -6.0, 5.0) : Eigen::Vector3d::Zero();
  });
  print("magnet on the sensor", s);
  // Heading: what an uncorrected hard iron of 11 uT leaves on a 20 uT horizontal field, rejected
  // most of the time (measured 38.70, before: 41.41: the old filter is not better, nor much worse).
  EXPECT_LT(s.heading_deg, 44.5);
  EXPECT_LT(s.inclination_deg, 3.85);  // measured 3.33 (before: 8.93)
}

TEST(ComplementaryPhysics, LearnsBiasInLongMotionWithoutRest) {
  ComplementaryFilter f;
  const Score s = run_scenario(600.0, 300.0, wander, {}, &f);
  const double bias_err_deg_s =
      rad_to_deg((f.state().gyro_bias_rad_s - consumer_mems().gyro_bias_rad_s).norm());
  print("long motion, no rest", s);
  std::printf("  bias error after 600 s %.3f deg/s\n", bias_err_deg_s);
  EXPECT_LT(s.heading_deg, 5.55);      // measured 4.81 (before: 18.19)
  EXPECT_LT(s.inclination_deg, 2.6);   // measured 2.24 (before: 7.86)
  EXPECT_LT(bias_err_deg_s, 0.47);     // measured 0.404 of a 2.7 deg/s bias (before: 2.24)
}

// A field that stays disturbed (moved to another room) is rejected for mag_reject_max_s, then
// re-acquired without a jump in heading: the heading walks to the new field at the re-acquisition
// gain, never faster than tau_mag_s allows.
TEST(ComplementaryPhysics, RejectsForBoundedTimeThenReacquiresSmoothly) {
  SensorModel m;  // noise-free, no bias: only the gate acts
  m.rate_hz = 100.0;
  SyntheticImu sim(m, insd::navmath::quat_from_euler(0.0, 0.0, 0.3));
  ComplementaryFilter f;
  insd::ImuSample imu;
  insd::MagSample mag;
  // The new field: 30 % stronger and its horizontal part 40 deg to the east of the old one.
  const Eigen::Vector3d new_field(26.0 * std::cos(0.7), 26.0 * std::sin(0.7), 58.5);
  double heading_at_50_s = 0.0, max_step_rad = 0.0, previous = 0.0;
  for (int k = 0; k < 30000; ++k) {
    const double t = k * sim.dt_s();
    sim.disturbance_ned_uT = t >= 5.0 ? Eigen::Vector3d(new_field - m.field_ned_uT) : Eigen::Vector3d::Zero();
    sim.step(Eigen::Vector3d::Zero(), imu, mag);
    f.update_imu(to_eigen(imu.gyro_rad_s), to_eigen(imu.accel_m_s2), sim.dt_s());
    f.update_mag(to_eigen(mag.mag_uT), sim.dt_s());
    const double yaw = insd::navmath::euler_from_quat(f.q_nb()).z();
    if (k > 0) max_step_rad = std::max(max_step_rad, std::abs(insd::navmath::wrap_pi(yaw - previous)));
    previous = yaw;
    if (k == 5000) heading_at_50_s = yaw;
  }
  // Rejected for the first 60 s of the disturbance: heading held where the gyro keeps it.
  EXPECT_NEAR(heading_at_50_s, 0.3, deg_to_rad(0.1));
  // Then the new field wins: 0.3 - 0.7 = -0.4 rad (the sensor now reads 40 deg less).
  EXPECT_NEAR(previous, -0.4, deg_to_rad(1.0));
  // No jump: a step of at most dt / (2 tau_mag) of the 40 deg error (0.0125 deg at 100 Hz).
  EXPECT_LT(rad_to_deg(max_step_rad), 0.0145);
}

}  // namespace
