// The simulated sensors' errors have the configured statistics, and calibration undoes them.
#include <cmath>
#include <numeric>

#include <gtest/gtest.h>

#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/sim/nmea_writer.hpp"
#include "sim_fixture.hpp"

namespace insd::sim {
namespace {

using navmath::to_eigen;

struct Stats {
  double mean = 0.0, std = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  s.mean = std::accumulate(x.begin(), x.end(), 0.0) / static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(x.size() - 1));
  return s;
}

const double kLat = navmath::deg_to_rad(-0.2105);
constexpr double kG0 = 9.80665;

TEST(SimSensors, ImuWhiteNoiseMatchesTheConfiguredDensities) {
  // 60 s at rest at 100 Hz: 6000 samples per axis, so a std estimate is good to ~1 %.
  const std::string text = std::string(testing::kNoErrors) +
                           "course = [{kind = \"stop\", duration_s = 60.0}]\n"
                           "duration_s = 60.0\ngyro_noise_density_deg_s_rthz = 0.03\n"
                           "accel_noise_density_ug_rthz = 290.0\n";
  const std::vector<SensorRecord> recs = testing::run_max(text);

  std::vector<double> gyro[3], accel[3];
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kImu) continue;
    for (int i = 0; i < 3; ++i) {
      gyro[i].push_back(r.imu.gyro_rad_s[i]);
      accel[i].push_back(r.imu.accel_m_s2[i]);
    }
  }
  ASSERT_EQ(gyro[0].size(), 6000u);
  const double gyro_std = navmath::deg_to_rad(0.03) * std::sqrt(100.0);
  const double accel_std = 290e-6 * kG0 * std::sqrt(100.0);
  const double n = 6000.0;
  const Eigen::Vector3d earth = navmath::wgs84::earth_rate_ned(kLat);
  const double g = navmath::wgs84::normal_gravity_m_s2(kLat, 2850.0);
  const Eigen::Vector3d accel_mean{0.0, 0.0, -g};
  for (int i = 0; i < 3; ++i) {
    const Stats sg = stats(gyro[i]), sa = stats(accel[i]);
    // std within 6 % (> 4 sigma of the estimator's spread); mean within 5 standard errors.
    EXPECT_NEAR(sg.std / gyro_std, 1.0, 0.06) << "gyro axis " << i;
    EXPECT_NEAR(sa.std / accel_std, 1.0, 0.06) << "accel axis " << i;
    EXPECT_NEAR(sg.mean, earth[i], 5.0 * gyro_std / std::sqrt(n)) << "gyro axis " << i;
    EXPECT_NEAR(sa.mean, accel_mean[i], 5.0 * accel_std / std::sqrt(n)) << "accel axis " << i;
  }
}

TEST(SimSensors, TurnOnBiasSpreadMatchesItsSigmaAcrossRandomSeeds) {
  std::vector<double> bias;
  for (int random_seed = 1; random_seed <= 300; ++random_seed) {
    const std::vector<SensorRecord> recs = testing::run_max(
        std::string(testing::kNoErrors) + testing::kRestCourse + "duration_s = 0.01\nmag_enabled = false\n"
        "gps_enabled = false\ngyro_bias_sigma_deg_s = 0.5\nrandom_seed = " + std::to_string(random_seed) + "\n");
    for (const SensorRecord& r : recs) {
      if (r.kind != RecordKind::kImu) continue;
      const Eigen::Vector3d earth = navmath::wgs84::earth_rate_ned(kLat);
      for (int i = 0; i < 3; ++i) bias.push_back(r.imu.gyro_rad_s[i] - earth[i]);
    }
  }
  ASSERT_EQ(bias.size(), 900u);
  const Stats s = stats(bias);
  EXPECT_NEAR(navmath::rad_to_deg(s.std), 0.5, 0.5 * 0.15);  // 900 draws: ~2.4 % spread
  EXPECT_NEAR(navmath::rad_to_deg(s.mean), 0.0, 5.0 * 0.5 / 30.0);
}

TEST(SimSensors, QuantisationRoundsToTheLsb) {
  const std::vector<SensorRecord> recs = testing::run_max(
      std::string("duration_s = 1.0\ngyro_lsb_deg_s = 0.0695652\naccel_lsb_mg = 3.9\n"));
  const double gyro_lsb = navmath::deg_to_rad(0.0695652), accel_lsb = 3.9e-3 * kG0;
  for (const SensorRecord& r : recs) {
    if (r.kind != RecordKind::kImu) continue;
    for (int i = 0; i < 3; ++i) {
      const double counts_g = r.imu.gyro_rad_s[i] / gyro_lsb;
      const double counts_a = r.imu.accel_m_s2[i] / accel_lsb;
      ASSERT_NEAR(counts_g, std::round(counts_g), 1e-6);
      ASSERT_NEAR(counts_a, std::round(counts_a), 1e-6);
    }
  }
}

TEST(SimSensors, CalibrationFormulaUndoesTheMagnetometerDistortionExactly) {
  const std::vector<SensorRecord> recs = testing::run_max(
      "ideal_sensors = true\nduration_s = 63.0\n"
      "mag_hard_iron_uT = [12.1, -8.4, 20.3]\n"
      "mag_soft_iron = [[0.98, 0.01, 0.0], [0.01, 1.03, 0.0], [0.0, 0.0, 0.99]]\n");
  Eigen::Matrix3d soft;
  soft << 0.98, 0.01, 0.0, 0.01, 1.03, 0.0, 0.0, 0.0, 0.99;
  const Eigen::Vector3d offset{12.1, -8.4, 20.3}, field_ned{27.5, -1.0, 10.6};
  const Truth* truth = nullptr;
  std::size_t checked = 0;
  double worst_raw_error = 0.0;
  for (const SensorRecord& r : recs) {
    if (r.kind == RecordKind::kTruth) truth = &r.truth;
    if (r.kind != RecordKind::kMag) continue;
    ASSERT_NE(truth, nullptr);
    ASSERT_EQ(truth->t_ns, r.mag.t_ns);
    const Eigen::Vector3d expected = to_eigen(truth->q_nb).conjugate() * field_ned;
    const Eigen::Vector3d calibrated = soft * (to_eigen(r.mag.mag_uT) - offset);
    ASSERT_LT((calibrated - expected).norm(), 1e-9);
    worst_raw_error = std::max(worst_raw_error, (to_eigen(r.mag.mag_uT) - expected).norm());
    ++checked;
  }
  EXPECT_EQ(checked, 6300u);
  EXPECT_GT(worst_raw_error, 10.0);  // the raw data really is distorted
}

TEST(SimSensors, MagnetometerNoiseMatchesItsSigma) {
  std::string text = std::string(testing::kNoErrors) +
                     "course = [{kind = \"stop\", duration_s = 30.0}]\nduration_s = 30.0\n"
                     "mag_noise_uT = 0.3\n";
  std::vector<double> x;
  for (const SensorRecord& r : testing::run_max(text)) {
    if (r.kind == RecordKind::kMag) x.push_back(r.mag.mag_uT[0]);
  }
  ASSERT_EQ(x.size(), 3000u);
  EXPECT_NEAR(stats(x).std, 0.3, 0.3 * 0.08);
}

struct GpsRun {
  std::vector<GnssFix> fixes;
  std::vector<Eigen::Vector3d> error_ned_m;  // fix - truth at the fix's time
};

GpsRun gps_run(const std::string& extra) {
  GpsRun out;
  const navmath::wgs84::Geodetic origin{kLat, navmath::deg_to_rad(-78.4889), 2850.0};
  const Truth* truth = nullptr;
  for (const SensorRecord& r : testing::run_max(extra)) {
    if (r.kind == RecordKind::kTruth) truth = &r.truth;
    if (r.kind != RecordKind::kGnss) continue;
    EXPECT_NE(truth, nullptr);
    EXPECT_EQ(truth->t_ns, r.gnss.t_ns);
    out.fixes.push_back(r.gnss);
    const navmath::wgs84::Geodetic g{navmath::deg_to_rad(r.gnss.lat_deg),
                                     navmath::deg_to_rad(r.gnss.lon_deg), r.gnss.alt_hae_m};
    out.error_ned_m.push_back(navmath::wgs84::ned_from_geodetic(origin, g) - to_eigen(truth->p_ned_m));
  }
  return out;
}

TEST(SimGps, FixesArriveAtFiveHertzWithUtcAndFields) {
  const GpsRun run = gps_run("duration_s = 60.0\n");
  ASSERT_EQ(run.fixes.size(), 300u);
  for (std::size_t i = 1; i < run.fixes.size(); ++i) {
    ASSERT_EQ(run.fixes[i].t_ns - run.fixes[i - 1].t_ns, 200'000'000);
    ASSERT_EQ(run.fixes[i].utc_ns - run.fixes[i - 1].utc_ns, 200'000'000);
  }
  const GnssFix& f = run.fixes.front();
  EXPECT_EQ(f.utc_ns, 1402585200LL * 1'000'000'000);  // 2014-06-12T15:00:00Z
  EXPECT_EQ(f.fix_type, FixType::k3D);
  EXPECT_EQ(f.satellites, 8);
  EXPECT_FLOAT_EQ(f.hdop, 1.2f);
  EXPECT_NEAR(f.alt_hae_m - f.alt_msl_m, 27.0, 1e-9);
  EXPECT_TRUE(f.flags & kGnssHasVelocity);
}

TEST(SimGps, PositionNoiseHasTheConfiguredScale) {
  const GpsRun run = gps_run(std::string("course = [{kind = \"stop\", duration_s = 300.0}]\n") +
                             "duration_s = 300.0\ngps_pos_corr_time_s = 0.0\n"
                             "gps_pos_noise_m = 2.5\ngps_alt_noise_m = 4.0\n");
  ASSERT_EQ(run.fixes.size(), 1500u);
  std::vector<double> n, e, d;
  for (const Eigen::Vector3d& err : run.error_ned_m) {
    n.push_back(err.x());
    e.push_back(err.y());
    d.push_back(err.z());
  }
  // 1500 independent fixes: the std estimate is good to ~1.8 %; allow 8 %.
  EXPECT_NEAR(stats(n).std, 2.5, 0.2);
  EXPECT_NEAR(stats(e).std, 2.5, 0.2);
  EXPECT_NEAR(stats(d).std, 4.0, 0.32);
}

double lag1_correlation(const std::vector<Eigen::Vector3d>& err) {
  double num = 0.0, den = 0.0;
  for (std::size_t i = 1; i < err.size(); ++i) num += err[i].x() * err[i - 1].x();
  for (const Eigen::Vector3d& v : err) den += v.x() * v.x();
  return num / den;
}

TEST(SimGps, PositionErrorIsCorrelatedOverTheConfiguredTime) {
  const std::string rest = "course = [{kind = \"stop\", duration_s = 200.0}]\nduration_s = 200.0\n";
  const double white = lag1_correlation(gps_run(rest + "gps_pos_corr_time_s = 0.0\n").error_ned_m);
  const double correlated = lag1_correlation(gps_run(rest + "gps_pos_corr_time_s = 5.0\n").error_ned_m);
  EXPECT_LT(std::abs(white), 0.1);
  EXPECT_NEAR(correlated, std::exp(-0.2 / 5.0), 0.05);
}

TEST(SimGps, IdealFixesAreTheTruth) {
  const GpsRun run = gps_run("ideal_sensors = true\nduration_s = 63.0\n");
  for (const Eigen::Vector3d& err : run.error_ned_m) ASSERT_LT(err.norm(), 1e-6);
}

}  // namespace
}  // namespace insd::sim

namespace insd::sim {
namespace {

TEST(SimNmea, SentencesCarryTheReceiversFieldsAndAValidChecksum) {
  NmeaEpoch e;
  e.utc_ns = 1402585200LL * 1'000'000'000 + 123'000'000;  // 2014-06-12T15:00:00.123Z
  e.lat_deg = -0.2105;
  e.lon_deg = -78.4889;
  e.alt_msl_m = 2823.04;
  e.geoid_separation_m = 27.0;
  e.speed_m_s = 1.5;
  e.course_deg = 75.25;
  e.hdop = 1.2f;
  e.satellites = 8;
  char gga[kNmeaMaxLen], rmc[kNmeaMaxLen];
  const std::string g(gga, format_gga(e, gga)), r(rmc, format_rmc(e, rmc));
  EXPECT_EQ(g.rfind("$GPGGA,150000.123,0012.6300,S,07829.3340,W,1,08,1.20,2823.0,M,27.0,M,,*", 0), 0u) << g;
  EXPECT_EQ(r.rfind("$GPRMC,150000.123,A,0012.6300,S,07829.3340,W,2.92,75.25,120614,,,A*", 0), 0u) << r;
  for (const std::string& s : {g, r}) {
    unsigned sum = 0;
    for (std::size_t i = 1; i < s.size() - 3; ++i) sum ^= static_cast<unsigned char>(s[i]);
    EXPECT_EQ(std::stoul(s.substr(s.size() - 2), nullptr, 16), sum) << s;
  }
}

TEST(SimNmea, FixesDecodedFromNmeaMatchTheDirectFixes) {
  const std::string opts = "duration_s = 63.0\ngps_pos_noise_m = 2.5\n";
  const GpsRun direct = gps_run(opts);
  const GpsRun decoded = gps_run(opts + "gps_via_nmea = true\n");
  ASSERT_EQ(decoded.fixes.size(), direct.fixes.size());
  ASSERT_EQ(decoded.fixes.size(), 315u);
  for (std::size_t i = 0; i < direct.fixes.size(); ++i) {
    const GnssFix& a = direct.fixes[i];
    const GnssFix& b = decoded.fixes[i];
    ASSERT_EQ(a.t_ns, b.t_ns);
    ASSERT_EQ(a.utc_ns, b.utc_ns);  // same date and time of day, to the millisecond
    // NMEA's resolution: 1e-4 arc minute (0.19 m), 0.1 m of altitude, 0.01 kn.
    ASSERT_LT((decoded.error_ned_m[i] - direct.error_ned_m[i]).head<2>().norm(), 0.2);
    ASSERT_NEAR(a.alt_msl_m, b.alt_msl_m, 0.051);
    ASSERT_NEAR(a.speed_m_s, b.speed_m_s, 0.006);
    ASSERT_EQ(b.fix_type, FixType::k3D);
    ASSERT_EQ(b.satellites, a.satellites);
    ASSERT_EQ(b.source_id, 3);
  }
}

}  // namespace
}  // namespace insd::sim
