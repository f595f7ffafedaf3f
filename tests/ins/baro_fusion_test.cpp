// Barometer fusion in the INS (baro_updates.hpp): the vertical through a GNSS outage, ground
// effect at take-off and landing, the rotor wash learnt, the height above take-off in the
// barometer's own frame, and
// the path without a barometer left as it was.
//
// The barometer is the simulator's model (plugins/sim baro_model.hpp: ICAO atmosphere with the
// day's offsets, weather drift, ground effect, noise), an implementation of the atmosphere
// independent of the filter's inverse, so the filter's conversion is tested against it too.
#include <cmath>
#include <cstdint>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "insd/ins/baro_updates.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/navmath/rotation.hpp"
#include "insd/navmath/wgs84.hpp"
#include "insd/sim/baro_model.hpp"
#include "synthetic.hpp"

namespace insd::ins {
namespace {

using testing::Kinematics;
using testing::SensorErrors;
using testing::Trajectory;
using testing::kTestOrigin;
using testing::to_ns;
namespace wgs84 = navmath::wgs84;

constexpr double kImuDt_s = 0.01;     // 100 Hz
constexpr double kBaroDt_s = 0.02;    // 50 Hz
constexpr double kGnssDt_s = 0.2;     // 5 Hz
constexpr double kGeoid_m = 48.0;     // ellipsoid above the geoid here
const Eigen::Vector3d kField_uT(21.4, 1.2, 43.3);

constexpr double kVibration_m_s2 = 0.5;  // per accelerometer sample, with the motors on

// A multirotor's INS: no ground-vehicle constraint, no course as heading (the magnetometer's),
// and the accelerometer noise its vibration makes (white, kVibration_m_s2 per 100 Hz sample).
InsParams multirotor() {
  InsParams p;
  p.nhc = false;
  p.course_heading = false;
  p.accel_noise_m_s2_sqrt_hz = kVibration_m_s2 * std::sqrt(kImuDt_s);
  return p;
}

SiteInfo site() {
  SiteInfo s;
  s.field_ned_uT = navmath::to_array(kField_uT);
  s.declination_rad = std::atan2(kField_uT.y(), kField_uT.x());
  return s;
}

// At rest for 10 s, then a climb to ~20 m with a slow 6 m undulation while the speed builds to
// 4 m/s north. Level attitude (synthetic.hpp's vehicle).
Kinematics survey(double t) {
  Kinematics k;
  const double s = t - 10.0;
  if (s <= 0.0) return k;
  const double e = std::exp(-s / 5.0);
  const double up = 20.0 * (1.0 - e) * (1.0 - e) + 3.0 * (1.0 - std::cos(0.2 * s));
  const double up_rate = 8.0 * e * (1.0 - e) + 0.6 * std::sin(0.2 * s);
  const double up_acc = -1.6 * e * (1.0 - 2.0 * e) + 0.12 * std::cos(0.2 * s);
  k.p_ned_m = {4.0 * (s - 5.0 * (1.0 - e)), 0.0, -up};
  k.v_ned_m_s = {4.0 * (1.0 - e), 0.0, -up_rate};
  k.a_ned_m_s2 = {0.8 * e, 0.0, -up_acc};
  return k;
}

// At rest 10 s, motors on from 9 s (spin-up on the ground), a 5 s lift to 6 m, 20 s of hover,
// a 5 s descent, motors off 1 s after touch-down. Vertical only.
double hop_up_m(double t, double& rate, double& acc) {
  auto smooth = [](double x, double& d, double& dd) {  // 0 -> 1 with zero end slopes
    if (x <= 0.0) { d = dd = 0.0; return 0.0; }
    if (x >= 1.0) { d = dd = 0.0; return 1.0; }
    d = 6.0 * x * (1.0 - x);
    dd = 6.0 - 12.0 * x;
    return x * x * (3.0 - 2.0 * x);
  };
  double d1, dd1, d2, dd2;
  const double a = smooth((t - 10.0) / 5.0, d1, dd1), b = smooth((t - 35.0) / 5.0, d2, dd2);
  rate = 6.0 * (d1 - d2) / 5.0;
  acc = 6.0 * (dd1 - dd2) / 25.0;
  return 6.0 * (a - b);
}
Kinematics hop(double t) {
  Kinematics k;
  double rate, acc;
  const double up = hop_up_m(t, rate, acc);
  k.p_ned_m = {0.0, 0.0, -up};
  k.v_ned_m_s = {0.0, 0.0, -rate};
  k.a_ned_m_s2 = {0.0, 0.0, -acc};
  return k;
}
bool hop_motors_on(double t) { return t >= 9.0 && t < 41.0; }  // a second either side of the flight

// At rest 10 s, a lift to 15 m, then dashes north at constant height: the speed swings 0 -> 12
// m/s -> 0 every 30 s (the rotor wash's dynamic pressure from nothing to 88 Pa). Level attitude.
Kinematics dashes(double t) {
  Kinematics k;
  const double s = t - 10.0;
  if (s <= 0.0) return k;
  const double e = std::exp(-s / 3.0);
  k.p_ned_m.z() = -15.0 * (1.0 - e) * (1.0 - e);
  k.v_ned_m_s.z() = -10.0 * e * (1.0 - e);
  k.a_ned_m_s2.z() = 10.0 / 3.0 * e * (1.0 - 2.0 * e);
  const double d = s - 10.0, w = 2.0 * M_PI / 30.0;
  if (d <= 0.0) return k;
  k.p_ned_m.x() = 6.0 * (d - std::sin(w * d) / w);
  k.v_ned_m_s.x() = 6.0 * (1.0 - std::cos(w * d));
  k.a_ned_m_s2.x() = 6.0 * w * std::sin(w * d);
  return k;
}

struct Day {
  double qnh_offset_pa = 0.0;        // sea-level pressure - 101325 Pa
  double temperature_offset_c = 0.0;  // sea-level temperature - 15 C
  double drift_pa_s = 0.0;           // the weather's trend
  double ground_pa = 0.0;            // ground effect at full thrust on the ground
  Eigen::Vector3d wash_coef = Eigen::Vector3d::Zero();  // the airframe's, per body axis (baro_model.hpp)
};

struct Scenario {
  bool baro = true;
  double outage_start_s = 1e9, outage_end_s = 1e9;
  double gnss_alt_step_m = 0.0, gnss_alt_step_at_s = 1e9;  // a jump of the receiver's altitude
  double accel_bias_step_z_m_s2 = 0.0;                     // from the outage's start
  Day day{};
  bool (*motors_on)(double) = nullptr;
};

struct Trace {
  double max_vertical_error_in_outage_m = 0.0;
  double vertical_error_at_outage_end_m = 0.0;
  double max_hat_error_m = 0.0;         // height above take-off, once the barometer is in
  double hat_rmse_m = 0.0;              // the same, RMSE over every output that has one
  double max_hat_error_near_ground_m = 0.0;  // the same, below 2 m with the motors on
  double max_raw_baro_error_near_ground_m = 0.0;
  double max_hat_step_m = 0.0;          // largest change between two outputs
  double hat_at_first_output_m = std::nan("");
  bool hat_published_without_baro = false;
};

class Flight {
 public:
  Flight(Trajectory traj, double duration_s, Scenario run, InsParams params = multirotor())
      : traj_(std::move(traj)), duration_s_(duration_s), run_(run) {
    est_.configure(params, site());
  }

  Trace fly() {
    sim::BaroParams bp;
    bp.sea_level_offset_pa = run_.day.qnh_offset_pa;
    bp.temperature_offset_c = run_.day.temperature_offset_c;
    bp.noise_pa = 1.5;
    bp.weather_sigma_pa_h = 0.0;  // the trend is set below, the same in every run
    bp.wash_coef = run_.day.wash_coef;
    bp.ground_pa = run_.day.ground_pa;
    std::mt19937_64 rng(7), vibration_rng(8);
    std::normal_distribution<double> unit(0.0, 1.0);
    sim::BaroModel baro(bp, rng);
    Trace tr;
    double prev_hat = std::nan("");
    double hat_sum2_m2 = 0.0;
    int hat_n = 0;
    const int imu_per_baro = static_cast<int>(std::lround(kBaroDt_s / kImuDt_s));
    const int imu_per_gnss = static_cast<int>(std::lround(kGnssDt_s / kImuDt_s));
    const int n = static_cast<int>(duration_s_ / kImuDt_s);
    for (int i = 0; i <= n; ++i) {
      const double t = i * kImuDt_s;
      SensorErrors err;
      err.accel_bias_m_s2 = {0.02, -0.01, 0.03};
      if (t >= run_.outage_start_s) err.accel_bias_m_s2.z() += run_.accel_bias_step_z_m_s2;
      const Kinematics k = traj_(t);
      const double up = -k.p_ned_m.z();
      // The motors run whenever the vehicle is off the ground (and when the scenario says so):
      // their vibration is what tells flight from rest.
      const bool motors = (run_.motors_on != nullptr && run_.motors_on(t)) ||
                          (run_.motors_on == nullptr && t >= 9.0);
      ImuSample imu = testing::imu_at(traj_, t, err);
      if (motors) {
        for (double& a : imu.accel_m_s2) a += kVibration_m_s2 * unit(vibration_rng);
        for (double& w : imu.gyro_rad_s) w += 0.01 * unit(vibration_rng);
      }
      est_.on_imu(imu);
      if (i % 2 == 0) est_.on_mag(testing::mag_at(traj_, t, kField_uT));
      if (run_.baro && i % imu_per_baro == 0) {
        sim::BaroInputs in;
        in.height_msl_m = kTestOrigin.alt_m - kGeoid_m + up;
        in.height_agl_m = up;
        in.thrust_ratio = motors ? 1.0 : 0.0;
        in.air_velocity_body_m_s = k.v_ned_m_s;  // no wind, level and facing north: body = NED
        const sim::BaroReading r = baro.read(in, kBaroDt_s, rng);
        BaroSample b;
        b.t_ns = to_ns(t);
        b.pressure_pa = r.pressure_pa + run_.day.drift_pa_s * t;
        b.temperature_degc = r.temperature_c;
        est_.on_baro(b);
        if (motors && up < 2.0) {
          // What the barometer alone says near the ground, against its reading at rest.
          const double raw = pressure_altitude_m(b.pressure_pa) - pressure_altitude_m(rest_pressure_pa_);
          tr.max_raw_baro_error_near_ground_m = std::max(tr.max_raw_baro_error_near_ground_m, std::abs(raw - up));
        }
        if (t < 5.0) rest_pressure_pa_ = r.isa_pa;
      }
      const bool in_outage = t >= run_.outage_start_s && t < run_.outage_end_s;
      if (i % imu_per_gnss == 0 && !in_outage) {
        GnssFix f = testing::fix_at(traj_, t);
        if (t >= run_.gnss_alt_step_at_s) f.alt_hae_m += run_.gnss_alt_step_m;
        est_.on_gnss(f);
      }
      NavState out;
      est_.output(out);
      if (!(out.validity & kNavPositionValid)) continue;
      const double truth_alt = wgs84::geodetic_from_ned(kTestOrigin, k.p_ned_m).alt_m;
      const double v_err = std::abs(out.alt_m - truth_alt);
      if (in_outage) tr.max_vertical_error_in_outage_m = std::max(tr.max_vertical_error_in_outage_m, v_err);
      if (std::abs(t - run_.outage_end_s + kImuDt_s) < 0.5 * kImuDt_s) tr.vertical_error_at_outage_end_m = v_err;
      if (std::isfinite(out.height_above_takeoff_m)) {
        if (!run_.baro) tr.hat_published_without_baro = true;
        if (std::isnan(tr.hat_at_first_output_m)) tr.hat_at_first_output_m = out.height_above_takeoff_m;
        const double e = std::abs(out.height_above_takeoff_m - up);
        tr.max_hat_error_m = std::max(tr.max_hat_error_m, e);
        hat_sum2_m2 += e * e;
        ++hat_n;
        if (motors && up < 2.0) tr.max_hat_error_near_ground_m = std::max(tr.max_hat_error_near_ground_m, e);
        if (std::isfinite(prev_hat)) tr.max_hat_step_m = std::max(tr.max_hat_step_m, std::abs(out.height_above_takeoff_m - prev_hat));
        prev_hat = out.height_above_takeoff_m;
        EXPECT_GT(out.height_above_takeoff_var_m2, 0.0);
        EXPECT_TRUE(std::isfinite(out.height_above_takeoff_var_m2));
      }
    }
    if (hat_n > 0) tr.hat_rmse_m = std::sqrt(hat_sum2_m2 / hat_n);
    return tr;
  }

  const InsEstimator& estimator() const { return est_; }

 private:
  Trajectory traj_;
  double duration_s_;
  Scenario run_;
  InsEstimator est_;
  double rest_pressure_pa_ = 0.0;
};

Scenario outage_run(bool baro) {
  Scenario r;
  r.baro = baro;
  r.outage_start_s = 60.0;
  r.outage_end_s = 90.0;
  // A vertical accelerometer bias the filter could not have learnt before the outage (a
  // temperature step): what the barometer has to carry the vertical through.
  r.accel_bias_step_z_m_s2 = 0.05;
  r.day = {.qnh_offset_pa = 1200.0, .temperature_offset_c = 8.0, .drift_pa_s = 100.0 / 3600.0, .ground_pa = 0.0};
  return r;
}

TEST(BaroFusion, CarriesTheVerticalThroughA30sGnssOutage) {
  const Trace with = Flight(survey, 100.0, outage_run(true)).fly();
  const Trace without = Flight(survey, 100.0, outage_run(false)).fly();
  // Without the barometer the bias step runs away as t^2/2 (0.05 x 30^2 / 2 = 22 m at the end).
  EXPECT_GT(without.vertical_error_at_outage_end_m, 5.0);
  // With it the vertical holds: the offset was learnt against GNSS before the outage, and the
  // weather drifts 0.8 Pa (7 cm) over the 30 s. Bounds 10-15 % above what is achieved (0.29 m
  // worst and 0.26 m at the end in the outage; height above take-off 0.37 m worst, 0.165 m RMSE
  // over the 100 s), so that a regression shows.
  EXPECT_LT(with.max_vertical_error_in_outage_m, 0.33);
  EXPECT_LT(with.vertical_error_at_outage_end_m, 0.30);
  EXPECT_LT(with.max_hat_error_m, 0.42);
  EXPECT_LT(with.hat_rmse_m, 0.19);
}

TEST(BaroFusion, GroundEffectAtTakeOffAndLandingDoesNotPullTheHeight) {
  Scenario r;
  r.day.ground_pa = 15.0;  // 15 Pa at the ground (~1.25 m low), decaying over 1 m of height
  r.motors_on = hop_motors_on;
  const Trace tr = Flight(hop, 50.0, r).fly();
  // The barometer alone reads a metre low near the ground with the motors on...
  EXPECT_GT(tr.max_raw_baro_error_near_ground_m, 1.0);
  // ...and the height above take-off does not follow it there, nor anywhere else.
  EXPECT_LT(tr.max_hat_error_near_ground_m, 0.49);  // achieved 0.43
  EXPECT_LT(tr.max_hat_error_m, 0.5);               // achieved 0.45
  // Fused as any other reading (no dead zone), the same barometer pulls the height most of the way.
  InsParams no_dead_zone = multirotor();
  no_dead_zone.baro_ground_effect_m = 0.0;
  const Trace pulled = Flight(hop, 50.0, r, no_dead_zone).fly();
  EXPECT_GT(pulled.max_hat_error_near_ground_m, 0.7);
}

TEST(BaroFusion, TheRotorWashIsLearntAndTakenOutOfTheHeight) {
  Scenario r;
  // Lower static pressure forwards (the barometer reads high: 0.73 m at 12 m/s), none sideways.
  r.day.wash_coef = {-0.1, 0.0, 0.0};
  Flight learnt(dashes, 160.0, r);
  const Trace with = learnt.fly();
  InsParams unmodelled = multirotor();
  unmodelled.baro_wash_sigma = 0.0;
  const Trace without = Flight(dashes, 160.0, r, unmodelled).fly();
  // The forward coefficient is learnt from speed changes the accelerometer says were level; the
  // sideways one, never excited, stays near its prior mean 0.
  const Eigen::Vector2d c = learnt.estimator().filter().x.baro_wash_coef;
  EXPECT_NEAR(c.x(), -0.1, 0.015);  // achieved -0.1026
  EXPECT_NEAR(c.y(), 0.0, 0.015);   // achieved -0.0001
  // Unmodelled, the height above take-off follows the wash (only de-weighted): 0.41 m RMSE, 0.97
  // m worst. Learnt, 0.099 m RMSE and 0.41 m worst (the first dash, before it is learnt).
  EXPECT_GT(without.hat_rmse_m, 0.35);
  EXPECT_LT(with.hat_rmse_m, 0.12);
  EXPECT_LT(with.max_hat_error_m, 0.47);
}

TEST(BaroFusion, HeightAboveTakeOffIsTheBarometersOwnFrameNotTheGnssAltitude) {
  Scenario r;
  r.gnss_alt_step_m = 4.0;  // the receiver's altitude jumps (a satellite set change)
  r.gnss_alt_step_at_s = 50.0;
  // A hot, high-pressure day: the standard atmosphere's conversion alone would scale the
  // heights by (288 + 25) / 288, 2 m too high at 25 m.
  r.day = {.qnh_offset_pa = 2000.0, .temperature_offset_c = 25.0, .drift_pa_s = 0.0, .ground_pa = 0.0};
  const Trace tr = Flight(survey, 90.0, r).fly();
  EXPECT_NEAR(tr.hat_at_first_output_m, 0.0, 0.1);  // zero at the first alignment point
  EXPECT_LT(tr.max_hat_error_m, 0.29);              // neither the 4 m jump nor the day's scale (0.25)
  EXPECT_LT(tr.max_hat_step_m, 0.05);               // continuous (at most 4 cm per 10 ms output)
}

TEST(BaroFusion, WithoutABarometerTheOffsetStateStaysOutOfEverything) {
  Scenario r;
  r.baro = false;
  r.outage_start_s = 60.0;
  r.outage_end_s = 70.0;
  Flight f(survey, 80.0, r);
  const Trace tr = f.fly();
  EXPECT_FALSE(tr.hat_published_without_baro);  // no barometer, no barometric frame
  // The offset's row and column of the covariance are exactly zero: nothing of the 15 states'
  // arithmetic passes through it, so a drive without a barometer computes what it did before.
  const StateMat& p = f.estimator().filter().p;
  for (int i = 0; i < kStates; ++i) {
    EXPECT_EQ(p(kBaroOffset, i), 0.0) << i;
    EXPECT_EQ(p(i, kBaroOffset), 0.0) << i;
    for (int j = 0; j < 2; ++j) {  // the rotor wash's too
      EXPECT_EQ(p(kBaroWash + j, i), 0.0) << i;
      EXPECT_EQ(p(i, kBaroWash + j), 0.0) << i;
    }
  }
  EXPECT_EQ(f.estimator().filter().x.baro_offset_m, 0.0);
  EXPECT_EQ(f.estimator().filter().x.baro_wash_coef, Eigen::Vector2d::Zero());
}

TEST(BaroFusion, TheBaroOptionOffIgnoresBarometerRecords) {
  InsParams off = multirotor();
  off.baro = false;
  InsEstimator a, b;
  a.configure(multirotor(), site());
  b.configure(off, site());
  for (int i = 0; i <= 3000; ++i) {
    const double t = i * kImuDt_s;
    const ImuSample imu = testing::imu_at(survey, t);
    a.on_imu(imu);
    b.on_imu(imu);
    BaroSample s;
    s.t_ns = imu.t_ns;
    s.pressure_pa = sim::isa_pressure_pa(kTestOrigin.alt_m - survey(t).p_ned_m.z());
    s.temperature_degc = 15.0;
    b.on_baro(s);  // b only: a never sees one
    if (i % 2 == 0) {
      a.on_mag(testing::mag_at(survey, t, kField_uT));
      b.on_mag(testing::mag_at(survey, t, kField_uT));
    }
    if (i % 20 == 0) {
      a.on_gnss(testing::fix_at(survey, t));
      b.on_gnss(testing::fix_at(survey, t));
    }
  }
  NavState na, nb;
  a.output(na);
  b.output(nb);
  EXPECT_EQ(na.alt_m, nb.alt_m);
  EXPECT_EQ(na.lat_deg, nb.lat_deg);
  EXPECT_EQ(na.v_ned_m_s[2], nb.v_ned_m_s[2]);
  EXPECT_TRUE(std::isnan(nb.height_above_takeoff_m));
}

TEST(BaroFusion, PressureAltitudeInvertsTheStandardAtmosphere) {
  for (double h : {-200.0, 0.0, 500.0, 3000.0, 8000.0}) {
    EXPECT_NEAR(pressure_altitude_m(sim::isa_pressure_pa(h)), h, 1e-3) << h;
    // A warmer day stretches the heights; the temperature offset puts the scale back.
    const double dt_c = 20.0;
    const double dh = pressure_altitude_m(sim::isa_pressure_pa(h + 100.0, 0.0, dt_c), dt_c) -
                      pressure_altitude_m(sim::isa_pressure_pa(h, 0.0, dt_c), dt_c);
    EXPECT_NEAR(dh, 100.0, 1e-3) << h;
  }
}

TEST(BaroFusion, TheDeclaredBarometerDefaultsAreTheParams) {
  const OptionTable t = ins_options();
  std::string doc;
  for (std::size_t i = 0; i < t.size; ++i) {
    const std::string key = t.specs[i].key;
    if (key.rfind("baro", 0) == 0) doc += key + " = " + t.specs[i].default_toml + "\n";
  }
  InsParams p{};
  p.baro = false;
  p.baro_noise_m = p.baro_rate_hz = p.baro_offset_walk_m_sqrt_s = p.baro_wash_coef = p.baro_wash_sigma = -1.0;
  p.baro_ground_effect_height_m = p.baro_ground_effect_m = -1.0;
  p.baro_reset_after_rejections = -1;
  ASSERT_TRUE(load_ins_params(toml::parse(doc), VehicleKind::kMultirotor, p).is_ok());
  const InsParams d{};
  EXPECT_EQ(p.baro, d.baro);
  EXPECT_EQ(p.baro_noise_m, d.baro_noise_m);
  EXPECT_EQ(p.baro_rate_hz, d.baro_rate_hz);
  EXPECT_EQ(p.baro_offset_walk_m_sqrt_s, d.baro_offset_walk_m_sqrt_s);
  EXPECT_EQ(p.baro_wash_coef, d.baro_wash_coef);
  EXPECT_EQ(p.baro_wash_sigma, d.baro_wash_sigma);
  EXPECT_EQ(p.baro_ground_effect_height_m, d.baro_ground_effect_height_m);
  EXPECT_EQ(p.baro_ground_effect_m, d.baro_ground_effect_m);
  EXPECT_EQ(p.baro_reset_after_rejections, d.baro_reset_after_rejections);
}

}  // namespace
}  // namespace insd::ins
