// The one rest detector in each of its users' configurations: a still IMU is at rest after the
// hold and not before, a slow turn in place is not rest, vibration is not rest, the hold restarts
// on a disturbance, and a block of a recording is judged by its own samples only.
#include "insd/navmath/rest_detector.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

namespace {

using insd::navmath::RestConfig;
using insd::navmath::RestDetector;
using insd::navmath::RestStatistic;
using Eigen::Vector3d;

constexpr double kG = 9.81;
constexpr double kDt = 0.01;  // 100 Hz

// The attitude cores' configuration (attitude/rest_params.hpp's defaults).
RestConfig attitude_like() {
  return {.statistic = RestStatistic::kDeviation, .window_s = 0.5, .accel_max_m_s2 = 0.5,
          .mean_rate_max_rad_s = 0.035, .peak_rate_max_rad_s = 0.105, .hold_s = 1.5};
}
// The INS's (ins/rest_config.hpp with the declared defaults).
RestConfig ins_like() {
  return {.statistic = RestStatistic::kSpread, .window_s = 0.5, .gyro_max_rad_s = 0.02,
          .accel_max_m_s2 = 0.15, .accel_shift_max_m_s2 = 0.05, .hold_s = 0.5,
          .first_sample_primes_only = true};
}
// The calibration's (calibration/rest_check.hpp).
RestConfig block_like() {
  return {.statistic = RestStatistic::kBlockSpread, .window_s = 0.5, .gyro_max_rad_s = 0.02,
          .accel_max_m_s2 = 0.15};
}

// A MEMS IMU (ITG-3200/ADXL345-class noise) with a constant gyro bias.
struct Imu {
  std::mt19937 rng{7};
  std::normal_distribution<double> gyro_noise{0.0, 0.005};
  std::normal_distribution<double> accel_noise{0.0, 0.03};
  Vector3d bias_rad_s{0.01, -0.02, 0.005};
  Vector3d gyro(const Vector3d& rate_rad_s) {
    return rate_rad_s + bias_rad_s + Vector3d(gyro_noise(rng), gyro_noise(rng), gyro_noise(rng));
  }
  Vector3d accel(const Vector3d& f_m_s2) {
    return f_m_s2 + Vector3d(accel_noise(rng), accel_noise(rng), accel_noise(rng));
  }
};

const Vector3d kLevel(0.0, 0.0, -kG);

// Runs n samples of a still IMU; returns the time of the first rest (negative: none).
double first_rest_s(RestDetector& d, Imu& imu, int n, const Vector3d& rate_rad_s = Vector3d::Zero()) {
  double first = -1.0;
  for (int i = 0; i < n; ++i) {
    const bool rest = d.update(imu.gyro(rate_rad_s), imu.accel(kLevel), kDt, imu.bias_rad_s);
    if (rest && first < 0.0) first = (i + 1) * kDt;
  }
  return first;
}

TEST(RestDetector, AStillImuIsAtRestAfterTheHoldInEveryConfiguration) {
  for (const RestConfig& c : {attitude_like(), ins_like()}) {
    RestDetector d(c);
    Imu imu;
    const double first = first_rest_s(d, imu, 500);
    EXPECT_GE(first, c.hold_s - 1e-9);
    EXPECT_LT(first, c.hold_s + 0.1);
    EXPECT_TRUE(d.at_rest());
    EXPECT_NEAR(d.rest_duration_s(), 5.0 - first, 0.02);
    // The mean rate at rest is the bias: what the users learn from.
    EXPECT_LT((d.gyro_mean_rad_s() - imu.bias_rad_s).norm(), 0.005);
    EXPECT_LT((d.accel_mean_m_s2() - kLevel).norm(), 0.03);
  }
}

TEST(RestDetector, ASlowTurnInPlaceIsNotRest) {
  // 2.9 deg/s: as quiet as rest, each sample well inside the attitude's 6 deg/s peak rule, yet a
  // turn that a zero-rate update would learn as bias.
  const Vector3d yaw_rate(0.0, 0.0, 0.05);
  {
    RestDetector d(attitude_like());  // the mean-rate rule inside the test
    Imu imu;
    EXPECT_LT(first_rest_s(d, imu, 1000, yaw_rate), 0.0);
  }
  {
    RestDetector d(ins_like());  // the IMU is quiet; the INS's gate on the mean rate says no
    Imu imu;
    first_rest_s(d, imu, 1000, yaw_rate);
    EXPECT_TRUE(d.at_rest());
    EXPECT_NEAR(d.mean_rate_rad_s(imu.bias_rad_s), 0.05, 0.005);
    EXPECT_GT(d.mean_rate_rad_s(imu.bias_rad_s), 0.035);
    // With the turn's rate given as the Earth's, nothing is left of it: the gate subtracts both.
    EXPECT_LT(d.mean_rate_rad_s(imu.bias_rad_s, yaw_rate), 0.005);
  }
  {
    RestDetector d(attitude_like());  // 1 deg/s is below the 2 deg/s rule: rest
    Imu imu;
    EXPECT_GT(first_rest_s(d, imu, 500, Vector3d(0.0, 0.0, 0.0175)), 0.0);
  }
}

TEST(RestDetector, VibrationIsNotRest) {
  // A motor's 25 Hz vibration: 1.5 m/s^2 and 0.1 rad/s amplitude, no mean motion.
  for (const RestConfig& c : {attitude_like(), ins_like(), block_like()}) {
    RestDetector d(c);
    Imu imu;
    bool ever = false;
    for (int i = 0; i < 1000; ++i) {
      const double s = std::sin(2.0 * std::numbers::pi * 25.0 * i * kDt + 0.3);
      ever |= d.update(imu.gyro(Vector3d(0.1 * s, 0.0, 0.0)), imu.accel(kLevel + Vector3d(0.0, 0.0, 1.5 * s)),
                       kDt, imu.bias_rad_s);
      if (c.statistic == RestStatistic::kBlockSpread && i % 50 == 49) ever |= d.close_block(0.49);
    }
    EXPECT_FALSE(ever) << static_cast<int>(c.statistic);
  }
}

TEST(RestDetector, TheHoldRestartsOnAJoltAndOnAShiftOfTheMeanSpecificForce) {
  {
    RestDetector d(attitude_like());
    Imu imu;
    ASSERT_GT(first_rest_s(d, imu, 300), 0.0);
    d.update(imu.gyro(Vector3d::Zero()), imu.accel(kLevel + Vector3d(3.0, 0.0, 0.0)), kDt, imu.bias_rad_s);
    EXPECT_FALSE(d.at_rest());  // a knock ends the rest at once
    const double again = first_rest_s(d, imu, 300);
    EXPECT_GE(again, 1.5 - 1e-9);  // and a whole hold must pass before the next
  }
  {
    // A smooth start (0.2 m/s^2 forward, reached over 2 s) is as quiet as rest: the shift of the
    // mean specific force from the rest's start ends it.
    RestDetector d(ins_like());
    Imu imu;
    ASSERT_GT(first_rest_s(d, imu, 200), 0.0);
    bool ended = false;
    for (int i = 0; i < 200; ++i) {
      const Vector3d f = kLevel + Vector3d(0.2 * std::min(1.0, i / 200.0), 0.0, 0.0);
      ended |= !d.update(imu.gyro(Vector3d::Zero()), imu.accel(f), kDt, imu.bias_rad_s);
    }
    EXPECT_TRUE(ended);
  }
}

TEST(RestDetector, TheFirstSampleOnlyPrimesWhenConfiguredSo) {
  // dt = 1/8 s sums exactly: a 0.5 s hold is the 4th tested sample.
  for (const bool primes_only : {false, true}) {
    RestConfig c = ins_like();
    c.first_sample_primes_only = primes_only;
    RestDetector d(c);
    int first = 0;
    for (int i = 1; i <= 10 && first == 0; ++i) {
      if (d.update(Vector3d::Zero(), kLevel, 0.125)) first = i;
    }
    EXPECT_EQ(first, primes_only ? 5 : 4);
  }
}

TEST(RestDetector, ABlockIsJudgedByItsOwnSamplesOnly) {
  RestDetector d(block_like());
  Imu imu;
  for (int i = 0; i < 50; ++i) {
    d.update(imu.gyro(Vector3d(std::sin(i * 0.2), 0.0, 0.0)), imu.accel(kLevel), 0.0);
  }
  EXPECT_FALSE(d.close_block(0.49));  // a tumble
  for (int i = 0; i < 50; ++i) d.update(imu.gyro(Vector3d::Zero()), imu.accel(kLevel), 0.0);
  EXPECT_TRUE(d.close_block(0.49));  // still at once: the tumble before is forgotten
  d.update(imu.gyro(Vector3d::Zero()), imu.accel(kLevel), 0.0);
  d.update(imu.gyro(Vector3d::Zero()), imu.accel(kLevel), 0.0);
  EXPECT_FALSE(d.close_block(0.01));  // two samples say nothing of the spread
  // A non-finite sample is left out of the block's statistics.
  for (int i = 0; i < 10; ++i) d.update(imu.gyro(Vector3d::Zero()), imu.accel(kLevel), 0.0);
  d.update(Vector3d::Constant(std::nan("")), kLevel, 0.0);
  EXPECT_TRUE(d.close_block(0.1));
}

TEST(RestDetector, WelfordMatchesTheTwoPassStandardDeviation) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(40.0, 0.2);  // a large offset costs no precision
  Vector3d mean = Vector3d::Zero(), m2 = Vector3d::Zero();
  double xs[200];
  for (std::size_t i = 0; i < 200; ++i) {
    xs[i] = n(rng);
    insd::navmath::welford_add(i + 1, mean, m2, Vector3d::Constant(xs[i]));
  }
  double mu = 0.0, ss = 0.0;
  for (double x : xs) mu += x / 200.0;
  for (double x : xs) ss += (x - mu) * (x - mu);
  EXPECT_NEAR(mean.x(), mu, 1e-12);
  EXPECT_NEAR(insd::navmath::welford_std(200, m2).x(), std::sqrt(ss / 199.0), 1e-12);
  EXPECT_EQ(insd::navmath::welford_std(1, m2), Vector3d::Zero());
}

TEST(RestDetector, ARestoredStateContinuesAsTheOriginal) {
  RestDetector a(attitude_like());
  Imu imu;
  first_rest_s(a, imu, 120);
  RestDetector b(attitude_like());
  b.restore(a.state());
  for (int i = 0; i < 100; ++i) {
    const Vector3d g = imu.gyro(Vector3d::Zero()), f = imu.accel(kLevel);
    EXPECT_EQ(a.update(g, f, kDt, imu.bias_rad_s), b.update(g, f, kDt, imu.bias_rad_s));
  }
  EXPECT_EQ(a.rest_duration_s(), b.rest_duration_s());
  EXPECT_EQ(a.gyro_mean_rad_s(), b.gyro_mean_rad_s());
}

}  // namespace
