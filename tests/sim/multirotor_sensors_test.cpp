// The multirotor's sensor effects: rotor vibration and the motors' field scale with the thrust and
// vanish with the motors off; the GNSS error is a Gauss-Markov wander of the configured sigma and
// correlation time plus white noise; no fix inside an outage window.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "multirotor_fixture.hpp"

namespace insd::sim {
namespace {

using navmath::to_eigen;

constexpr double kImuDt = 0.005;

template <RecordKind K, typename T>
std::vector<T> of_kind(const std::vector<SensorRecord>& recs, T SensorRecord::*member) {
  std::vector<T> out;
  for (const SensorRecord& r : recs) {
    if (r.kind == K) out.push_back(r.*member);
  }
  return out;
}

TEST(MultirotorVibration, HasTheConfiguredRmsInHoverAndNoneWithTheMotorsOff) {
  const std::string clean = testing::kUavClean;
  const std::string no_imu_errors = "ideal_sensors = true\nduration_s = 26.0\n";  // vibration on
  const auto a = of_kind<RecordKind::kImu>(testing::run_uav(no_imu_errors), &SensorRecord::imu);
  const auto b = of_kind<RecordKind::kImu>(testing::run_uav(clean + "duration_s = 26.0\n"), &SensorRecord::imu);
  ASSERT_EQ(a.size(), b.size());
  // Config: accel sine rms [1, 1, 1.5] + broadband 0.8; gyro sine [1.5, 1.5, 0.8] + 1.0 deg/s.
  const double accel_expected[3] = {std::hypot(1.0, 0.8), std::hypot(1.0, 0.8), std::hypot(1.5, 0.8)};
  const double gyro_expected_deg[3] = {std::hypot(1.5, 1.0), std::hypot(1.5, 1.0), std::hypot(0.8, 1.0)};
  Eigen::Vector3d accel_ss = Eigen::Vector3d::Zero(), gyro_ss = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const double t = static_cast<double>(k) * kImuDt;
    const Eigen::Vector3d da = to_eigen(a[k].accel_m_s2) - to_eigen(b[k].accel_m_s2);
    const Eigen::Vector3d dg = to_eigen(a[k].gyro_rad_s) - to_eigen(b[k].gyro_rad_s);
    if (t < 5.0) {  // on the ground, motors off
      ASSERT_EQ(da.norm(), 0.0) << t;
      ASSERT_EQ(dg.norm(), 0.0) << t;
    }
    if (t > 14.0 && t < 26.0) {  // hover at 10 m (and the yaw spin): thrust ratio ~1
      accel_ss += da.cwiseAbs2();
      gyro_ss += dg.cwiseAbs2();
      ++n;
    }
  }
  for (int i = 0; i < 3; ++i) {
    const double accel_rms = std::sqrt(accel_ss[i] / static_cast<double>(n));
    const double gyro_rms_deg = navmath::rad_to_deg(std::sqrt(gyro_ss[i] / static_cast<double>(n)));
    EXPECT_NEAR(accel_rms, accel_expected[i], 0.1 * accel_expected[i]) << "axis " << i;
    EXPECT_NEAR(gyro_rms_deg, gyro_expected_deg[i], 0.1 * gyro_expected_deg[i]) << "axis " << i;
  }
}

// The IMU's own low-pass (imu_lpf_hz, a DLPF set below the output's Nyquist rate as insd's mpu9250
// driver sets it): the rotor tone's amplitude times a second-order Butterworth's gain at the rotor
// frequency, 1 / sqrt(1 + (140 / 99)^4) = 0.447 in hover; without it, the tone point-sampled.
TEST(MultirotorVibration, TheImusLowPassAttenuatesTheRotorTone) {
  const std::string base = std::string("ideal_sensors = true\nduration_s = 26.0\nmotor_field_uT = [0.0, 0.0, 0.0]\n") +
                           "vibration_accel_noise_m_s2 = 0.0\nvibration_gyro_noise_deg_s = 0.0\n";
  const auto clean = of_kind<RecordKind::kImu>(testing::run_uav(std::string(testing::kUavClean) + "duration_s = 26.0\n"),
                                               &SensorRecord::imu);
  auto hover_rms = [&](const std::string& extra) {
    const auto v = of_kind<RecordKind::kImu>(testing::run_uav(base + extra), &SensorRecord::imu);
    EXPECT_EQ(v.size(), clean.size());
    Eigen::Vector2d ss = Eigen::Vector2d::Zero();  // accelerometer z, gyro x
    std::size_t n = 0;
    for (std::size_t k = 0; k < std::min(v.size(), clean.size()); ++k) {
      const double t = static_cast<double>(k) * kImuDt;
      if (t <= 14.0 || t >= 26.0) continue;  // the hover at 10 m: thrust ratio ~1
      ss += Eigen::Vector2d(std::pow(v[k].accel_m_s2[2] - clean[k].accel_m_s2[2], 2),
                            std::pow(v[k].gyro_rad_s[0] - clean[k].gyro_rad_s[0], 2));
      ++n;
    }
    return (ss / static_cast<double>(std::max<std::size_t>(n, 1))).cwiseSqrt().eval();
  };
  const Eigen::Vector2d wide = hover_rms("");
  const Eigen::Vector2d filtered = hover_rms("imu_lpf_hz = 99.0\n");
  const double gain = 1.0 / std::sqrt(1.0 + std::pow(140.0 / 99.0, 4));
  EXPECT_NEAR(wide[0], 1.5, 0.1 * 1.5) << "config/sim-uav.toml's z tone, point-sampled";
  EXPECT_NEAR(filtered[0] / wide[0], gain, 0.05 * gain) << "accelerometer";
  EXPECT_NEAR(filtered[1] / wide[1], gain, 0.05 * gain) << "gyro";
}

TEST(MultirotorMotorField, IsTheConfiguredFieldTimesTheThrustRatio) {
  const std::string clean = testing::kUavClean;
  const std::string overrides = "duration_s = 116.0\n";
  const std::vector<SensorRecord> with = testing::run_uav(clean + overrides + "motor_field_uT = [2.0, -1.0, 4.0]\n");
  const std::vector<SensorRecord> without = testing::run_uav(clean + overrides);
  ASSERT_EQ(with.size(), without.size());
  const double lat = navmath::deg_to_rad(47.4080);
  const Truth* truth = nullptr;
  const ImuSample* imu = nullptr;
  double worst = 0.0;
  std::size_t ground = 0, flying = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (with[i].kind == RecordKind::kTruth) truth = &with[i].truth;
    if (with[i].kind == RecordKind::kImu) imu = &with[i].imu;
    if (with[i].kind != RecordKind::kMag || truth == nullptr || imu == nullptr) continue;
    const Eigen::Vector3d d = to_eigen(with[i].mag.mag_uT) - to_eigen(without[i].mag.mag_uT);
    const double t_s = static_cast<double>(with[i].t_ns() - SimSource::kLockstepBase_ns) * 1e-9;
    if (t_s < 5.0 || t_s >= 111.0) {  // motors off (config/sim-uav.toml's first and last hover)
      ASSERT_EQ(d.norm(), 0.0) << t_s;
      ++ground;
      continue;
    }
    // Thrust ratio T / (m g) from the clean accelerometer: body z reads -T/m.
    const double g = navmath::wgs84::normal_gravity_m_s2(lat, 548.0 - truth->p_ned_m[2]);  // 1e-7 off the point's
    const double ratio = -imu->accel_m_s2[2] / g;
    worst = std::max(worst, (d - ratio * Eigen::Vector3d(2.0, -1.0, 4.0)).norm());
    ++flying;
  }
  EXPECT_GT(ground, 900u);
  EXPECT_GT(flying, 10000u);
  EXPECT_LT(worst, 1e-5);  // 4.6 uT x the 1e-7 difference of the sim's gravity at the point's latitude
}

// Position errors of the fixes of a vehicle sitting at the origin, NED (m).
std::vector<Eigen::Vector3d> fix_errors(const std::vector<SensorRecord>& recs) {
  const navmath::wgs84::Geodetic origin{navmath::deg_to_rad(47.4080), navmath::deg_to_rad(8.5077), 548.0};
  std::vector<Eigen::Vector3d> out;
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kGnss) continue;
    out.push_back(navmath::wgs84::ned_from_geodetic(
        origin, {navmath::deg_to_rad(r.gnss.lat_deg), navmath::deg_to_rad(r.gnss.lon_deg), r.gnss.alt_hae_m}));
  }
  return out;
}

// Sample autocovariance at lag `lag` fixes, of one axis.
double autocov(const std::vector<Eigen::Vector3d>& e, int axis, std::size_t lag) {
  double s = 0.0;
  for (std::size_t k = 0; k + lag < e.size(); ++k) s += e[k][axis] * e[k + lag][axis];
  return s / static_cast<double>(e.size() - lag);
}

TEST(MultirotorGnss, WanderHasTheConfiguredSigmaAndCorrelationTimePlusWhiteNoise) {
  // 6 h on the ground (a one-segment plan: sitting, motors off), 1 Hz IMU to keep it small.
  const std::vector<SensorRecord> recs = testing::run_uav(
      "duration_s = 21600.0\nimu_rate_hz = 1.0\nmag_enabled = false\ngps_via_nmea = false\n"
      "flight = [{kind = \"hover\", duration_s = 21600.0}]\n"
      "gps_pos_noise_m = 1.5\ngps_alt_noise_m = 3.0\ngps_pos_corr_time_s = 60.0\n"
      "gps_white_noise_m = 0.5\ngps_alt_white_noise_m = 0.8\n");
  const std::vector<Eigen::Vector3d> e = fix_errors(recs);
  ASSERT_EQ(e.size(), 108000u);  // 5 Hz
  const double sigma[3] = {1.5, 1.5, 3.0}, white[3] = {0.5, 0.5, 0.8};
  for (int axis = 0; axis < 3; ++axis) {
    SCOPED_TRACE(axis);
    // Lag 0 holds both parts; from lag 1 (0.2 s) on only the wander remains: c(lag) = s^2 e^(-lag/tau).
    const double c0 = autocov(e, axis, 0), c1 = autocov(e, axis, 1), c300 = autocov(e, axis, 300);
    const double wander_var = c1 * std::exp(0.2 / 60.0);
    const double tau_s = -(60.0 - 0.2) / std::log(c300 / c1);
    EXPECT_NEAR(std::sqrt(wander_var), sigma[axis], 0.2 * sigma[axis]);
    EXPECT_NEAR(std::sqrt(std::max(0.0, c0 - c1)), white[axis], 0.1 * white[axis]);
    EXPECT_GT(tau_s, 40.0);
    EXPECT_LT(tau_s, 85.0);
  }
}

TEST(MultirotorGnss, SendsNoFixInsideAnOutageWindow) {
  const std::vector<SensorRecord> recs = testing::run_uav("duration_s = 40.0\ngps_outages = [[10.0, 20.0], [30.0, 31.0]]\n");
  std::size_t before = 0, inside = 0, after = 0;
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kGnss) continue;
    const double t = static_cast<double>(r.t_ns() - SimSource::kLockstepBase_ns) * 1e-9;
    if ((t >= 10.0 && t < 20.0) || (t >= 30.0 && t < 31.0)) ++inside;
    else if (t < 10.0) ++before;
    else ++after;
  }
  EXPECT_EQ(inside, 0u);
  EXPECT_EQ(before, 50u);        // 5 Hz, through the NMEA parser (config/sim-uav.toml)
  EXPECT_EQ(after, 50u + 45u);   // 20-30 s and 31-40 s
}

// The barometer's options reach its model: none at rate 0 (a recording without baro0/ samples),
// the configured rate otherwise, and with noise, weather, wash and ground effect off the pressure
// on the ground before take-off is one constant.
TEST(MultirotorBaro, TheOptionsSetTheRateAndTheErrors) {
  auto baro = [](const std::string& overrides) {
    std::vector<double> p_pa;
    for (const SensorRecord& r : testing::run_uav("duration_s = 4.0\n" + overrides)) {
      if (r.kind == RecordKind::kBaro) p_pa.push_back(r.baro.pressure_pa);
    }
    return p_pa;
  };
  EXPECT_TRUE(baro("baro_rate_hz = 0.0\n").empty());
  const std::vector<double> noisy = baro("baro_rate_hz = 10.0\n");
  ASSERT_EQ(noisy.size(), 40u);  // 4 s at 10 Hz
  EXPECT_NE(noisy.front(), noisy.back());
  const std::vector<double> quiet = baro(
      "baro_rate_hz = 10.0\nbaro_noise_pa = 0.0\nbaro_weather_sigma_pa_h = 0.0\n"
      "baro_wash_coef = [0.0, 0.0, 0.0]\nbaro_ground_pa = 0.0\n");
  ASSERT_EQ(quiet.size(), 40u);
  for (double p : quiet) EXPECT_EQ(p, quiet.front());
  EXPECT_NEAR(quiet.front(), noisy.front(), 5.0);  // the same atmosphere, within a few sigma of noise
}

}  // namespace
}  // namespace insd::sim
