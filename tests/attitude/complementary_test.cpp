#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "insd/attitude/complementary_filter.hpp"
#include "insd/attitude/nav_output.hpp"
#include "insd/navmath/angles.hpp"
#include "stamped_core.hpp"
#include "synthetic_imu.hpp"

namespace {

using insd::attitude::ComplementaryFilter;
using insd::attitude::ComplementaryParams;
using insd::attitude::testing::SensorModel;
using insd::attitude::testing::SyntheticImu;
using insd::navmath::deg_to_rad;
using insd::navmath::rad_to_deg;
using insd::navmath::to_eigen;

// The plugin's feeding (stamped_core.hpp), with the rate and parameters of each test.
struct ComplementaryAdapter : insd::attitude::testing::StampedCore<ComplementaryFilter> {
  explicit ComplementaryAdapter(const ComplementaryParams& p = {}, double rate_hz = 285.714)
      : StampedCore(rate_hz, p) {}
};

void run_still(ComplementaryAdapter& f, SyntheticImu& sim, double seconds) {
  insd::ImuSample imu;
  insd::MagSample mag;
  const int n = static_cast<int>(seconds / sim.dt_s());
  for (int k = 0; k < n; ++k) {
    sim.step(Eigen::Vector3d::Zero(), imu, mag);
    f.on_imu(imu);
    f.on_mag(mag);
  }
}

double angle_deg(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return rad_to_deg(insd::navmath::angle_between(a, b));
}

TEST(ComplementaryFilter, AlignsFromFirstSamplesInFrdBody) {
  const Eigen::Quaterniond q_true = insd::navmath::quat_from_euler(0.2, -0.3, 2.0);
  SyntheticImu sim(SensorModel{}, q_true);
  ComplementaryAdapter f({}, 100.0);
  run_still(f, sim, 0.05);
  EXPECT_LT(angle_deg(f.q_nb(), q_true), 0.01);
}

TEST(ComplementaryFilter, AlignsWhenSensorZReadsPlusGAtRest) {
  // BROAD's sensor frame: z up at rest, so q_nb is a 180 deg roll from level plus the heading.
  const Eigen::Quaterniond q_true = insd::navmath::quat_from_euler(M_PI, 0.1, -1.0);
  SyntheticImu sim(SensorModel{}, q_true);
  ComplementaryAdapter f({}, 100.0);
  run_still(f, sim, 0.05);
  insd::ImuSample imu;
  insd::MagSample mag;
  sim.step(Eigen::Vector3d::Zero(), imu, mag);
  EXPECT_GT(imu.accel_m_s2[2], 9.0);
  EXPECT_LT(angle_deg(f.q_nb(), q_true), 0.01);
}

TEST(ComplementaryFilter, AppliesDeclinationToHeading) {
  ComplementaryParams p;
  p.declination_rad = deg_to_rad(10.0);
  const Eigen::Quaterniond q_mag = insd::navmath::quat_from_euler(0.0, 0.0, 0.5);
  SyntheticImu sim(SensorModel{}, q_mag);  // field points to magnetic north in the generator
  ComplementaryAdapter f(p, 100.0);
  run_still(f, sim, 1.0);
  const double yaw = insd::navmath::euler_from_quat(f.q_nb()).z();
  EXPECT_NEAR(rad_to_deg(yaw), rad_to_deg(0.5) + 10.0, 0.01);
}

TEST(ComplementaryFilter, TracksATurnWithNoisyBiasedSensors) {
  SensorModel m = insd::attitude::testing::seed_chips();
  const Eigen::Quaterniond q0 = insd::navmath::quat_from_euler(0.1, 0.2, 0.3);
  SyntheticImu sim(m, q0);
  ComplementaryAdapter f({}, m.rate_hz);
  run_still(f, sim, 5.0);
  insd::ImuSample imu;
  insd::MagSample mag;
  double worst_deg = 0.0;
  for (int k = 0; k < 2000; ++k) {  // 20 s turning about a tilted axis at ~46 deg/s
    sim.step(Eigen::Vector3d(0.3, -0.4, 0.6), imu, mag);
    f.on_imu(imu);
    f.on_mag(mag);
    worst_deg = std::max(worst_deg, angle_deg(f.q_nb(), sim.q_nb()));
  }
  EXPECT_LT(worst_deg, 3.0);
  run_still(f, sim, 20.0);
  EXPECT_LT(angle_deg(f.q_nb(), sim.q_nb()), 1.0);
}

TEST(ComplementaryFilter, LearnsGyroBiasQuicklyAtRest) {
  SensorModel m;
  m.gyro_bias_rad_s = Eigen::Vector3d(0.01, -0.02, 0.015);
  m.gyro_noise_rad_s = 0.005;
  SyntheticImu sim(m, Eigen::Quaterniond::Identity());
  ComplementaryAdapter f({}, m.rate_hz);
  run_still(f, sim, 8.0);
  EXPECT_TRUE(f.filter.state().health.at_rest);
  EXPECT_LT((f.filter.state().gyro_bias_rad_s - m.gyro_bias_rad_s).norm(), 0.001);
}

TEST(ComplementaryFilter, HeadingCorrectionCannotTilt) {
  const Eigen::Quaterniond q_true = insd::navmath::quat_from_euler(0.3, -0.2, 1.0);
  SyntheticImu sim(SensorModel{}, q_true);
  ComplementaryParams p;
  p.tau_accel_s = 1e9;  // freeze the tilt correction: only the magnetometer acts
  p.mag.norm_tol = 10.0;
  p.mag.dip_tol_rad = 10.0;
  p.mag_heading_tol_rad = M_PI;  // and the heading-consistency test
  ComplementaryAdapter f(p, 100.0);
  run_still(f, sim, 1.0);
  const Eigen::Vector3d before = insd::navmath::euler_from_quat(f.q_nb());
  // A field from a wildly wrong direction pulls the heading, but never roll or pitch.
  insd::MagSample mag;
  mag.mag_uT = {-30.0, 25.0, 10.0};
  for (int k = 0; k < 500; ++k) {
    mag.t_ns += 10'000'000;
    f.on_mag(mag);
  }
  const Eigen::Vector3d after = insd::navmath::euler_from_quat(f.q_nb());
  EXPECT_NEAR(after.x(), before.x(), 1e-9);
  EXPECT_NEAR(after.y(), before.y(), 1e-9);
  EXPECT_GT(std::abs(insd::navmath::wrap_pi(after.z() - before.z())), 0.1);
}

TEST(ComplementaryFilter, RejectsMagnetometerWhenFieldNormJumps) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  ComplementaryAdapter f({}, 100.0);
  run_still(f, sim, 2.0);
  const double yaw0 = insd::navmath::euler_from_quat(f.q_nb()).z();
  insd::MagSample mag;
  mag.t_ns = 3'000'000'000;
  mag.mag_uT = {0.0, 60.0, 45.0};  // a magnet nearby: stronger and pointing east
  for (int k = 0; k < 200; ++k) {
    mag.t_ns += 10'000'000;
    f.on_mag(mag);
  }
  EXPECT_TRUE(f.filter.state().health.mag_disturbed);
  EXPECT_TRUE(f.filter.state().health.mag_rejected);
  EXPECT_NEAR(insd::navmath::euler_from_quat(f.q_nb()).z(), yaw0, 1e-9);
}

TEST(ComplementaryFilter, FadesTiltGainUnderDynamicAcceleration) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  ComplementaryAdapter f({}, 100.0);
  run_still(f, sim, 1.0);
  // Forward acceleration of 1.5 m/s^2: a tilt of 8.7 deg if believed, |f| only 1 % above g.
  f.filter.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d(1.5, 0.0, -9.81), 0.01);
  EXPECT_TRUE(f.filter.state().health.accel_down_weighted);
  f.filter.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d(15.0, 0.0, -9.81), 0.01);
  EXPECT_TRUE(f.filter.state().health.accel_rejected);
  EXPECT_LT(angle_deg(f.q_nb(), Eigen::Quaterniond::Identity()), 0.2);
}

TEST(ComplementaryFilter, IgnoresNonFiniteSamples) {
  SyntheticImu sim(SensorModel{}, Eigen::Quaterniond::Identity());
  ComplementaryAdapter f({}, 100.0);
  run_still(f, sim, 1.0);
  const double nan = std::nan("");
  f.filter.update_imu(Eigen::Vector3d(nan, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, -9.81), 0.01);
  f.filter.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, nan, -9.81), 0.01);
  f.filter.update_mag(Eigen::Vector3d(nan, 1.0, 1.0), 0.01);
  f.filter.update_imu(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0.01);
  EXPECT_TRUE(f.q_nb().coeffs().allFinite());
  EXPECT_LT(angle_deg(f.q_nb(), Eigen::Quaterniond::Identity()), 0.01);
}

}  // namespace
