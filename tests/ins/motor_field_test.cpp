// The motor currents' field at a multirotor's magnetometer (issue 17, item 4): three states of the
// INS (per unit thrust ratio, the body-z specific force its proxy) fused with the magnetometer's
// three axes (motor_field_compensation.hpp, InsFilter::on_mag).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <cstdio>
#include <string>

#include <toml++/toml.h>

#include "insd/ins/error_state.hpp"
#include "insd/ins/ins_estimator.hpp"
#include "insd/ins/ins_options.hpp"
#include "insd/ins/motor_field_compensation.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"
#include "uav_flight_runner.hpp"

namespace insd::ins {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;
using navmath::deg_to_rad;
using navmath::rad_to_deg;

constexpr double kG = 9.80665;
const Vector3d kFieldNed(21.4, 1.2, 43.3);

// The thrust ratio the motor-field states are read with: zero on the ground (motors stopped),
// the low-passed -f_z / g in the air; the compensation removes c r and nothing at rest.
TEST(MotorFieldCompensation, TheFieldFollowsTheThrustAndIsNothingOnTheGround) {
  MotorFieldCompensation m;
  m.configure(0.1);
  const Vector3d c(2.0, -1.0, 4.0), mag(10.0, -5.0, 40.0);
  m.observe_thrust(0.01, Vector3d(0.0, 0.0, -kG), true, kG);
  EXPECT_EQ(m.thrust_ratio(), 0.0);
  EXPECT_EQ(m.compensate(mag, c), mag);
  for (int i = 0; i < 200; ++i) m.observe_thrust(0.01, Vector3d(0.3, -0.2, -1.2 * kG), false, kG);
  EXPECT_NEAR(m.thrust_ratio(), 1.2, 1e-6);
  EXPECT_LT((m.compensate(mag, c) - (mag - 1.2 * c)).norm(), 1e-5);
}

// The thrust proxy's own error, which the three-axis update takes as field error along c: from a
// steady thrust read through white vibration it is what the 0.1 s low-pass leaves (sigma
// sqrt(dt / (2 tau)) / g per unit ratio, less the slower low-pass's share), zero for a clean
// reading and at rest.
TEST(MotorFieldCompensation, TheThrustRatiosErrorIsWhatTheVibrationLeaves) {
  std::mt19937 rng(3);
  std::normal_distribution<double> vibration(0.0, 2.0);  // m/s^2 per sample at 200 Hz
  MotorFieldCompensation noisy, clean;
  noisy.configure(0.1);
  clean.configure(0.1);
  const double dt = 0.005;
  for (int i = 0; i < 6000; ++i) {
    noisy.observe_thrust(dt, Vector3d(0.0, 0.0, -kG + vibration(rng)), false, kG);
    clean.observe_thrust(dt, Vector3d(0.0, 0.0, -kG), false, kG);
  }
  const double fast_sd = 2.0 * std::sqrt(dt / (2.0 * 0.1)) / kG;  // 0.032
  EXPECT_GT(noisy.thrust_ratio_sd(), 0.7 * fast_sd);
  EXPECT_LT(noisy.thrust_ratio_sd(), 1.05 * fast_sd);
  EXPECT_LT(clean.thrust_ratio_sd(), 1e-6);
  noisy.observe_thrust(dt, Vector3d(0.0, 0.0, -kG), true, kG);
  EXPECT_EQ(noisy.thrust_ratio_sd(), 0.0);
}

// Without a site field, the rest reference's norm and dip come from the magnetometer against the
// accelerometer, not from the INS's tilt: a 3 deg tilt error at rest (a still-settling alignment)
// leaves them alone.
TEST(MotorFieldCompensation, WithoutASiteFieldTheRestReferenceIsLevelledByTheAccelerometer) {
  MotorFieldCompensation m;
  m.configure(0.1);
  const Quaterniond q_true = navmath::quat_from_euler(deg_to_rad(2.0), deg_to_rad(-1.5), deg_to_rad(70.0));
  const Quaterniond q_ins = q_true * navmath::quat_from_euler(deg_to_rad(3.0), deg_to_rad(-2.0), 0.0);
  const Vector3d accel_b = q_true.conjugate() * Vector3d(0.0, 0.0, -kG);  // at rest: up
  EXPECT_FALSE(m.reference_known());
  for (int i = 0; i < 100; ++i) m.observe_reference(q_ins, q_true.conjugate() * kFieldNed, accel_b);
  ASSERT_TRUE(m.reference_known());
  const Vector3d ref = m.reference_ned_uT();
  EXPECT_NEAR(ref.head<2>().norm(), kFieldNed.head<2>().norm(), 1e-9);
  EXPECT_NEAR(ref.z(), kFieldNed.z(), 1e-9);
  // Its horizontal direction is the INS's, within the tilt's effect.
  EXPECT_LT(rad_to_deg(std::acos(ref.head<2>().normalized().dot(kFieldNed.head<2>().normalized()))), 6.0);
}

// With a site field, the reference keeps the site's dip and declination (an accelerometer bias
// tilts a field levelled at rest, and the three-axis update would hold the INS's tilt to it) and
// takes the norm the magnetometer reads at rest (its calibration's scale).
TEST(MotorFieldCompensation, WithASiteFieldTheRestGivesOnlyTheNorm) {
  MotorFieldCompensation m;
  m.configure(0.1);
  m.set_site_reference(kFieldNed);
  ASSERT_TRUE(m.reference_known());
  EXPECT_EQ(m.reference_ned_uT(), kFieldNed);
  // At rest with the accelerometer 0.3 m/s^2 off sideways (1.75 deg of false tilt) and a
  // magnetometer reading 3 % strong.
  const Quaterniond q = navmath::quat_from_euler(0.0, 0.0, deg_to_rad(30.0));
  const Vector3d accel_b = q.conjugate() * Vector3d(0.0, 0.0, -kG) + Vector3d(0.0, 0.3, 0.0);
  for (int i = 0; i < 100; ++i) m.observe_reference(q, 1.03 * (q.conjugate() * kFieldNed), accel_b);
  const Vector3d ref = m.reference_ned_uT();
  EXPECT_NEAR(ref.norm(), 1.03 * kFieldNed.norm(), 1e-9);
  // The angle from the cross product: acos of a dot product that rounds above 1 (aarch64's fused
  // multiply-add does) is NaN, and near 0 acos loses half the digits anyway.
  EXPECT_GT(ref.dot(kFieldNed), 0.0);
  EXPECT_LT(rad_to_deg(ref.normalized().cross(kFieldNed.normalized()).norm()), 1e-6);
}

// "auto" turns it on for a multirotor only, "on" for anything.
TEST(MotorFieldCompensation, AutoByDefaultSoOnForAMultirotorOnly) {
  InsParams p{};
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kMultirotor, p).is_ok());
  EXPECT_TRUE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::table{}, VehicleKind::kGround, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::parse("motor_field = \"off\""), VehicleKind::kMultirotor, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  const toml::table autos = toml::parse("motor_field = \"auto\"");
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kMultirotor, p).is_ok());
  EXPECT_TRUE(p.motor_field);
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kGround, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(autos, VehicleKind::kGeneric, p).is_ok());
  EXPECT_FALSE(p.motor_field);
  ASSERT_TRUE(load_ins_params(toml::parse("motor_field = \"on\""), VehicleKind::kGround, p).is_ok());
  EXPECT_TRUE(p.motor_field);
}

// The INS reads the proxy from every IMU sample, not from the latest one when a magnetometer
// sample comes: a 200 Hz IMU under a 105 Hz rotor sees its vibration at 95 Hz, which a 100 Hz
// decimation folds to 5 Hz, past the 0.1 s low-pass (draw 1402 below: a 0.13 swing in the ratio,
// 2.7 deg of heading noise through its 5 uT field). Hovering in that vibration with a 100 Hz
// magnetometer, the ratio the field is removed with stays within the white part's few hundredths.
TEST(MotorFieldCompensation, ARotorNearTheMagnetometersNyquistRateDoesNotFoldIntoTheProxy) {
  InsParams p{};
  SiteInfo site{};
  site.vehicle = VehicleKind::kMultirotor;
  site.field_ned_uT = {kFieldNed.x(), kFieldNed.y(), kFieldNed.z()};
  ASSERT_TRUE(load_ins_params(toml::table{}, site, p).is_ok());
  InsEstimator ins;
  ins.configure(p, site);
  constexpr double kImuDt_s = 0.005, kRotor_hz = 105.0, kVibration_m_s2 = 4.0;
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 10 s hovering
    const double t_s = i * kImuDt_s;
    ImuSample imu{};
    imu.t_ns = static_cast<std::int64_t>(std::llround(t_s * 1e9)) + 1'000'000'000;
    imu.accel_m_s2 = {0.0, 0.0, -kG + kVibration_m_s2 * std::sin(2.0 * std::numbers::pi * kRotor_hz * t_s)};
    ins.on_imu(imu);
    if (i % 2 != 0) continue;
    MagSample mag{};
    mag.t_ns = imu.t_ns;
    mag.mag_uT = {kFieldNed.x(), kFieldNed.y(), kFieldNed.z()};
    ins.on_mag(mag);
    if (t_s < 2.0) continue;  // the low-pass's start
    EXPECT_FALSE(ins.at_rest());
    worst = std::max(worst, std::abs(ins.core().motor_field().thrust_ratio() - 1.0));
  }
  std::printf("hover under a 105 Hz rotor, 100 Hz magnetometer: thrust ratio within %.4f of 1\n", worst);
  // Measured: 0.013 (the 95 Hz alias through the 0.1 s low-pass); read at the magnetometer's
  // rate, 0.121.
  EXPECT_LT(worst, 0.015);
}

// ------------------------------------------------------------------------------------------------
// Through the INS on the simulated multirotor (config/sim-uav.toml's flight: take-off, a yaw spin,
// legs forwards, sideways, backwards, a climb, landing).

// Hands one simulated record to the INS, every kind the service hands its estimator (the
// barometer too: these tests flew without it until a start in the air went 13.8 deg off with it,
// add_heading_tilt_noise); false for the truth, the caller's to score.
bool feed(InsEstimator& ins, const SensorRecord& r) {
  switch (r.kind) {
    case RecordKind::kImu: ins.on_imu(r.imu); return true;
    case RecordKind::kMag: ins.on_mag(r.mag); return true;
    case RecordKind::kGnss: ins.on_gnss(r.gnss); return true;
    case RecordKind::kBaro: ins.on_baro(r.baro); return true;
    case RecordKind::kTruth: return false;
    default: return true;
  }
}

// The INS with the service's multirotor defaults on the flight's site.
void configure_multirotor(InsEstimator& ins, const testing::UavFlight& f) {
  InsParams p{};
  SiteInfo site = f.site;
  site.vehicle = VehicleKind::kMultirotor;
  EXPECT_TRUE(load_ins_params(toml::table{}, site, p).is_ok());
  ins.configure(p, site);
}

// The published heading less the truth's (deg, wrapped).
double heading_error_deg(const NavState& nav, const SensorRecord& truth) {
  const double est = navmath::euler_from_quat(navmath::to_eigen(nav.q_nb)).z();
  const double tru = navmath::euler_from_quat(navmath::to_eigen(truth.truth.q_nb)).z();
  return rad_to_deg(navmath::wrap_pi(est - tru));
}

struct HeadingRun {
  double rms_deg = 0.0, worst_deg = 0.0;  // airborne and GNSS-aided, after the first 20 s of flight
  Vector3d coeff_uT = Vector3d::Zero();
};

HeadingRun heading_errors(const testing::UavFlight& flight, const std::string& ins_options) {
  InsParams p{};
  EXPECT_TRUE(load_ins_params(toml::parse(ins_options), VehicleKind::kMultirotor, p).is_ok());
  SiteInfo site = flight.site;
  site.vehicle = VehicleKind::kMultirotor;
  InsEstimator ins;
  ins.configure(p, site);
  HeadingRun out;
  double sum = 0.0;
  int n = 0;
  NavState nav{};
  const std::int64_t t0 = flight.records.front().t_ns();
  for (const SensorRecord& r : flight.records) {
    if (feed(ins, r)) continue;
    if (static_cast<double>(r.truth.t_ns - t0) * 1e-9 < 20.0) continue;
    ins.output(nav);
    if ((nav.validity & kNavPositionValid) == 0) continue;
    const double e = heading_error_deg(nav, r);
    sum += e * e;
    ++n;
    out.worst_deg = std::max(out.worst_deg, std::abs(e));
  }
  EXPECT_GT(n, 5000);
  out.rms_deg = std::sqrt(sum / std::max(n, 1));
  out.coeff_uT = ins.core().state().kf.x.motor_field_uT;
  return out;
}

constexpr const char* kStrongField = "duration_s = 120.0\nmotor_field_uT = [5.0, -4.0, 8.0]\n";
constexpr const char* kNoField = "duration_s = 120.0\nmotor_field_uT = [0.0, 0.0, 0.0]\n";

TEST(MotorFieldOnAFlight, TheLearntCoefficientIsNearTheSimulatedOneAndTheHeadingBounded) {
  const testing::UavFlight f = testing::fly_uav(kStrongField);
  const HeadingRun with = heading_errors(f, "motor_field = \"auto\"");
  const HeadingRun without = heading_errors(f, "motor_field = \"off\"");
  std::printf("motor field [5, -4, 8] uT: learnt [%.2f, %.2f, %.2f] uT; heading RMSE %.2f deg (worst %.2f), "
              "without the compensation %.2f deg (worst %.2f)\n",
              with.coeff_uT.x(), with.coeff_uT.y(), with.coeff_uT.z(), with.rms_deg, with.worst_deg,
              without.rms_deg, without.worst_deg);
  // Measured: [5.01, -3.89, 7.94] uT (0.13 uT off), heading RMSE 0.53 deg (worst 1.91), with the
  // barometer fed ([4.97, -3.89, 7.96] and 0.58 deg without it); 0.43 deg
  // before the gyro's z scale-factor state (gyro_scale_test.cpp): this flight's simulated scale
  // is -0.0008, so the state only widens the heading's variance through the spin, and the
  // magnetometer pulls the heading by more while its tilt-coupled error remains.
  // Without the compensation the dip gate rejects every reading in flight: the INS flies on GNSS
  // and gyro alone, 0.83 deg. (The earlier learner, from the field's norm and dip apart from the
  // INS: within 1.0 uT, 2.7 deg.)
  EXPECT_LT((with.coeff_uT - Vector3d(5.0, -4.0, 8.0)).norm(), 0.145);
  EXPECT_LT(with.rms_deg, 0.61);
}

TEST(MotorFieldOnAFlight, WithNoMotorFieldLittleIsLearntAndTheHeadingStaysBounded) {
  const testing::UavFlight f = testing::fly_uav(kNoField);
  const HeadingRun with = heading_errors(f, "motor_field = \"auto\"");
  const HeadingRun without = heading_errors(f, "motor_field = \"off\"");
  std::printf("no motor field: learnt [%.2f, %.2f, %.2f] uT; heading RMSE %.2f deg, without %.2f deg\n",
              with.coeff_uT.x(), with.coeff_uT.y(), with.coeff_uT.z(), with.rms_deg, without.rms_deg);
  // Measured: 0.096 uT learnt from nothing, heading RMSE 0.42 deg (without 0.48 deg); 0.076 uT
  // and 0.44 deg before the barometer was fed (the vertical it holds moves the thrust proxy's
  // accelerometer bias, bounds 15 % above the figures with it). It was
  // 0.03 uT while readings on the ground off a rest, where the thrust proxy reads 1 with the
  // motors stopped, taught c = 0: right here only because there is no field (a draw with one
  // learnt zero there and refused its field in flight, NoMotorFieldIsLearntOnTheGroundOffARest).
  // (The earlier learner: 0.50 uT and 1.11 deg.)
  EXPECT_LT(with.coeff_uT.norm(), 0.11);
  EXPECT_LT(with.rms_deg, 0.48);
}

// Fresh draw 1402 (plugins/sim/flights/draw_flights.py: Zurich, twice the template's vibration,
// 5.3 uT of motor field along body x, a 105 Hz rotor): the thrust proxy erred, and c times its
// error is field error correlated over seconds. Taken as the update's white 0.75 uT it pulled the
// learnt field and the heading; the proxy's own sigma along c (thrust_ratio_sd) weighs it. Most of
// that error was the proxy's reading at the magnetometer's 100 Hz, which folded the rotor's 95 Hz
// alias down to 5 Hz (ARotorNearTheMagnetometersNyquistRateDoesNotFoldIntoTheProxy).
constexpr const char* kVibratingSurvey = R"(duration_s = 258.0
random_seed = 1402
origin_lat_deg = 47.408
origin_lon_deg = 8.508
origin_alt_m = 548.0
mag_field_ned_uT = [21.4, 1.2, 43.3]
initial_heading_deg = 53.698192
drag_coefficient_1_s = 0.401968
wind_ned_m_s = [4.087844, -2.67413, 0.0]
gust_sigma_m_s = [1.395221, 1.395221, 0.418566]
rotor_hz_hover = 104.771801
vibration_accel_rms_m_s2 = [1.968531, 1.968531, 2.952797]
vibration_accel_noise_m_s2 = 1.574825
vibration_gyro_rms_deg_s = [2.952797, 2.952797, 1.574825]
vibration_gyro_noise_deg_s = 1.968531
motor_field_uT = [-5.256185, -0.019253, -4.045624]
gyro_noise_density_deg_s_rthz = 0.015196
gyro_bias_sigma_deg_s = 0.218804
gyro_scale_sigma = 0.013782
accel_noise_density_ug_rthz = 292.596078
accel_bias_sigma_mg = 18.329887
accel_scale_sigma = 0.004704
flight = [{ kind = "hover", duration_s = 5.0 }, { kind = "takeoff", duration_s = 12.0, height_m = 30.0 }, { kind = "hover", duration_s = 5.0 }, { kind = "yaw", duration_s = 8.0, yaw_deg = 40.0 }, { kind = "leg", duration_s = 35.0, forward_m_s = 6.0 }, { kind = "leg", duration_s = 10.0, right_m_s = 3.0 }, { kind = "leg", duration_s = 35.0, forward_m_s = -6.0 }, { kind = "leg", duration_s = 10.0, right_m_s = 3.0, climb_m = 10.0 }, { kind = "leg", duration_s = 35.0, forward_m_s = 6.0 }, { kind = "leg", duration_s = 10.0, right_m_s = 3.0 }, { kind = "leg", duration_s = 35.0, forward_m_s = -6.0 }, { kind = "hover", duration_s = 8.0 }, { kind = "yaw", duration_s = 15.0, yaw_deg = 360.0 }, { kind = "hover", duration_s = 5.0 }, { kind = "land", duration_s = 20.0 }, { kind = "hover", duration_s = 10.0 }]
)";

TEST(MotorFieldOnAFlight, UnderHeavyVibrationTheThrustProxysErrorIsWeighed) {
  const testing::UavFlight f = testing::fly_uav(kVibratingSurvey);
  const HeadingRun run = heading_errors(f, "");
  const Vector3d c_true(-5.256185, -0.019253, -4.045624);
  std::printf("vibrating survey: learnt [%.2f, %.2f, %.2f] uT (%.2f off); heading RMSE %.2f deg (worst %.2f)\n",
              run.coeff_uT.x(), run.coeff_uT.y(), run.coeff_uT.z(), (run.coeff_uT - c_true).norm(), run.rms_deg,
              run.worst_deg);
  // Measured: 0.16 uT off, heading RMSE 0.87 deg (worst 2.42); 0.13 uT and 0.94 deg before the
  // barometer was fed. With the proxy read at the
  // magnetometer's rate 0.31 uT and 3.58 deg; that and the update's noise white alone, 0.74 uT and
  // 4.41 deg. Bounds about 15 % above.
  EXPECT_LT((run.coeff_uT - c_true).norm(), 0.19);
  EXPECT_LT(run.rms_deg, 1.08);
}

// A fresh draw (seed 1408 of plugins/sim/flights/draw_flights.py: Sydney, a 7 uT motor field, a
// gyro bias of about 1 deg/s): its INS was off a rest on the pad before take-off, where the thrust
// proxy (the body-z specific force over g) reads 1 with the motors stopped, and the three-axis
// update learnt a motor field of zero to 0.6 uT there; in flight it then refused every reading
// (test ratio 2.3-2.7) and the heading ran on the gyro, 4.2 deg RMS over the survey. Off a rest and
// not yet clear of the ground, the magnetometer is not fused now (InsFilter::motor_field_unknowable).
constexpr const char* kOffRestOnThePad = R"(duration_s = 120.0
random_seed = 1408
origin_lat_deg = -33.87
origin_lon_deg = 151.21
origin_alt_m = 60.0
mag_field_ned_uT = [24.0, 5.4, -51.5]
initial_heading_deg = -81.178458
drag_coefficient_1_s = 0.248158
wind_ned_m_s = [-1.379019, 2.149444, 0.0]
gust_sigma_m_s = [0.877049, 0.877049, 0.263115]
rotor_hz_hover = 111.531049
vibration_accel_rms_m_s2 = [0.833205, 0.833205, 1.249807]
vibration_accel_noise_m_s2 = 0.666564
vibration_gyro_rms_deg_s = [1.249807, 1.249807, 0.666564]
vibration_gyro_noise_deg_s = 0.833205
motor_field_uT = [0.941066, -2.392716, 6.611266]
gyro_noise_density_deg_s_rthz = 0.015481
gyro_bias_sigma_deg_s = 0.971378
gyro_scale_sigma = 0.015899
accel_noise_density_ug_rthz = 308.304116
accel_bias_sigma_mg = 6.123397
accel_scale_sigma = 0.006639
flight = [{ kind = "hover", duration_s = 5.0 }, { kind = "takeoff", duration_s = 12.0, height_m = 30.0 }, { kind = "hover", duration_s = 5.0 }, { kind = "yaw", duration_s = 8.0, yaw_deg = 40.0 }, { kind = "leg", duration_s = 35.0, forward_m_s = 6.0 }, { kind = "leg", duration_s = 10.0, right_m_s = 3.0 }, { kind = "leg", duration_s = 20.0, forward_m_s = -6.0 }, { kind = "land", duration_s = 15.0 }, { kind = "hover", duration_s = 10.0 }]
)";

TEST(MotorFieldOnAFlight, NoMotorFieldIsLearntOnTheGroundOffARest) {
  const testing::UavFlight f = testing::fly_uav(kOffRestOnThePad);
  const HeadingRun run = heading_errors(f, "");
  const Vector3d c_true(0.941066, -2.392716, 6.611266);
  std::printf("off a rest on the pad: learnt [%.2f, %.2f, %.2f] uT against [%.2f, %.2f, %.2f]; heading RMSE "
              "%.2f deg (worst %.2f)\n", run.coeff_uT.x(), run.coeff_uT.y(), run.coeff_uT.z(), c_true.x(),
              c_true.y(), c_true.z(), run.rms_deg, run.worst_deg);
  // Measured: [1.01, -2.40, 6.63] uT (0.07 off), heading RMSE 1.13 deg (worst 4.12, the pad's
  // heading before the motors' field is known); before, [-0.02, -0.01, 0.09] uT and 2.03 deg.
  EXPECT_LT((run.coeff_uT - c_true).norm(), 0.5);
  EXPECT_LT(run.rms_deg, 1.3);
}


// The service started part-way through a flight (a companion computer rebooted mid-mission):
// the flight's records from start_s on, the INS with the multirotor defaults. Times are from the
// start; the heading is scored from score_from_s to score_to_s, and against its own sigma
// throughout.
struct MidFlightStart {
  double first_position_s = -1.0, first_heading_s = -1.0;
  double worst_sigmas = 0.0;  // the largest |heading error| over the heading's 1-sigma
  double rms_deg = 0.0;
  int scored = 0;
};

MidFlightStart start_mid_flight(const char* flight_toml, double start_s, double score_from_s, double score_to_s) {
  testing::UavFlight f = testing::fly_uav(flight_toml);
  EXPECT_FALSE(f.records.empty());
  MidFlightStart out;
  if (f.records.empty()) return out;
  const std::int64_t start_ns = f.records.front().t_ns() + static_cast<std::int64_t>(start_s * 1e9);
  std::erase_if(f.records, [&](const SensorRecord& r) { return r.t_ns() < start_ns; });
  InsEstimator ins;
  configure_multirotor(ins, f);
  double sum = 0.0;
  NavState nav{};
  for (const SensorRecord& r : f.records) {
    if (feed(ins, r)) continue;
    const double t_s = static_cast<double>(r.truth.t_ns - start_ns) * 1e-9;
    ins.output(nav);
    if ((nav.validity & kNavPositionValid) != 0 && out.first_position_s < 0.0) out.first_position_s = t_s;
    const InsState& st = ins.core().state();
    if (!st.heading_known) continue;
    if (out.first_heading_s < 0.0) out.first_heading_s = t_s;
    const double e = heading_error_deg(nav, r);
    out.worst_sigmas = std::max(out.worst_sigmas, std::abs(e) / rad_to_deg(std::sqrt(st.kf.p(kAtt + 2, kAtt + 2))));
    if (t_s < score_from_s || t_s > score_to_s) continue;
    sum += e * e;
    ++out.scored;
  }
  out.rms_deg = std::sqrt(sum / std::max(out.scored, 1));
  return out;
}

// 30 s into the strong motor field's flight, moving: no rest, no course to take as heading (a
// multirotor), and it used to refuse the gravity-averaged alignment at speed, so it published
// nothing until the landing, 76 s later. A steady leg now levels it.
TEST(MotorFieldOnAFlight, StartedInFlightItAlignsInTheAir) {
  // Six power-ups 26-36 s into the flight, 2 s apart (in the legs after the spin), each scored over
  // the flight's last 30 s: the first heading carries a 30 deg-class sigma, and where a start
  // lands among the legs decides how fast GNSS brings it in, so one start time is a draw.
  double sum_sq = 0.0, worst_rms = 0.0;
  for (const double start_s : {26.0, 28.0, 30.0, 32.0, 34.0, 36.0}) {
    const MidFlightStart run = start_mid_flight(kStrongField, start_s, 30.0, 60.0);
    std::printf("started in flight at %.0f s: position after %.1f s, heading after %.1f s, heading RMSE %.2f deg "
                "over the last 30 s of flight, worst %.2f sigma off\n", start_s, run.first_position_s,
                run.first_heading_s, run.rms_deg, run.worst_sigmas);
    EXPECT_GE(run.first_position_s, 0.0);
    EXPECT_LT(run.first_position_s, 5.0);
    EXPECT_GE(run.first_heading_s, 0.0);
    EXPECT_LT(run.first_heading_s, start_s == 26.0 ? 4.5 : 2.5);  // 4.0 s at 26 s, 2.0 s after the others
    EXPECT_GT(run.scored, 2000);
    // The heading within its own sigma throughout: 2.3-2.9 sigma at worst now; before the velocity
    // carried the heading-times-tilt term, 2.2-3.4, and the 30 s start 17.6 (60 deg off at 3.5
    // sigma in its first 5 s, then held 20 deg off at about 1 deg of sigma).
    EXPECT_LT(run.worst_sigmas, 3.3);
    sum_sq += run.rms_deg * run.rms_deg;
    worst_rms = std::max(worst_rms, run.rms_deg);
  }
  const double rms_deg = std::sqrt(sum_sq / 6.0);
  std::printf("started in flight: heading RMSE %.2f deg over the six starts, worst %.2f\n", rms_deg, worst_rms);
  // Measured: 1.25 deg, worst 1.77 (starts 0.99 / 1.07 / 1.34 / 1.13 / 1.77 / 1.05), each with a
  // position and a heading 2.0 s after the start (4.0 s for the 26 s one). Fed the barometer
  // before the velocity carried the heading-times-tilt term (add_heading_tilt_noise), 5.88, worst
  // 13.76 (the 30 s start's first heading 60 deg off at 3.5 sigma within 5 s, the three-axis
  // update then taking the residual for motor field); without the barometer then, 1.78, worst
  // 2.09 (1.90 / 1.83 / 2.09 / 1.17 / 1.59 / 1.93). With the thrust proxy read at the
  // magnetometer's rate (before InsFilter::on_imu took it) 1.72, worst 2.02: the 30 s start alone,
  // which this test flew then, was 1.32 (1.01 before the covariance was linearised about the
  // low-passed specific force); before the first heading carried the unknown motor field
  // (StartedInAHoverTheHeadingCarriesTheUnknownField), a heading after 12.8 s and 3.55 deg; before
  // the alignment in the air, no position until the landing.
  EXPECT_LT(rms_deg, 1.44);
  EXPECT_LT(worst_rms, 2.04);
}

// The service started in a hover (a companion computer rebooted while the vehicle holds
// position), in the strong motor field: the reading carries c r with c unknown. It used to take
// the first heading from that reading as measured, 16 to 32 deg off with a sigma of 5, or none at
// all until the field's norm happened to pass the gate (46 s); and the drag, fused about a heading
// that far off, made the filter confident of a wrong one (27 deg at 6). Now the first heading
// carries the unknown field's sigma (InsFilter::unknown_motor_field_uT) and the drag waits for
// GNSS to bring the heading within 10 deg.
// 40 s of hover after the take-off, then the spin and the legs.
constexpr const char* kLongHover = R"(duration_s = 130.0
motor_field_uT = [5.0, -4.0, 8.0]
flight = [{ kind = "hover", duration_s = 5.0 }, { kind = "takeoff", duration_s = 8.0, height_m = 10.0 }, { kind = "hover", duration_s = 40.0 }, { kind = "yaw", duration_s = 8.0, yaw_deg = 90.0 }, { kind = "leg", duration_s = 15.0, forward_m_s = 4.0 }, { kind = "leg", duration_s = 15.0, right_m_s = 4.0 }, { kind = "leg", duration_s = 15.0, forward_m_s = -4.0, climb_m = 10.0 }, { kind = "hover", duration_s = 5.0 }, { kind = "land", duration_s = 10.0 }, { kind = "hover", duration_s = 5.0 }]
)";

TEST(MotorFieldOnAFlight, StartedInAHoverTheHeadingCarriesTheUnknownField) {
  // 15 s into the long hover, scored over the 30 s before its landing (81-111 s of flight); 14 s
  // into the shipped flight's short hover, before its spin (71-101 s).
  const MidFlightStart a = start_mid_flight(kLongHover, 15.0, 66.0, 96.0);
  const MidFlightStart b = start_mid_flight(kStrongField, 14.0, 57.0, 87.0);
  std::printf("started hovering: heading after %.1f / %.1f s, worst error %.2f / %.2f sigma, RMSE over the "
              "30 s before landing %.2f / %.2f deg\n", a.first_heading_s, b.first_heading_s, a.worst_sigmas,
              b.worst_sigmas, a.rms_deg, b.rms_deg);
  // Measured: a heading 2.0 / 2.0 s after the start, at worst 1.10 / 2.85 sigma off, 0.98 / 1.56
  // deg before the landing (1.68 / 2.71 sigma and 1.57 / 1.52 deg without the barometer and the
  // heading-times-tilt term); before, 45.8 / 11.3 s, 3.27 / 3.84 sigma, 2.08 / 1.76 deg (and with the
  // first heading's sigma but the drag fused about it, 27 deg off at 6 in the long hover).
  // Bounds about 15 % above each.
  const double worst_sigmas_bound[] = {1.25, 3.25}, rms_bound_deg[] = {1.13, 1.8};
  int i = 0;
  for (const MidFlightStart& r : {a, b}) {
    EXPECT_GE(r.first_heading_s, 0.0);
    EXPECT_LT(r.first_heading_s, 2.5);
    EXPECT_LT(r.worst_sigmas, worst_sigmas_bound[i]);
    EXPECT_GT(r.scored, 2000);
    EXPECT_LT(r.rms_deg, rms_bound_deg[i]);
    ++i;
  }
}

// Taken off a second after power-up, the INS levels in the climb, before any rest: the
// magnetometer was not fused until GNSS saw the vehicle move, so a spin in the hover taught it
// nothing of the motors' field. A climb of drag_min_height_m above where the barometer's frame
// began is as sure a sign of flight as GNSS's speed: from there the three-axis update learns the
// field, and the spin separates it from the heading.
TEST(MotorFieldOnAFlight, TakenOffASecondAfterPowerUpTheClimbLetsTheFieldBeLearnt) {
  const testing::UavFlight f = testing::fly_uav(
      "duration_s = 60.0\nmotor_field_uT = [5.0, -4.0, 8.0]\n"
      "flight = [{ kind = \"hover\", duration_s = 1.0 }, { kind = \"takeoff\", duration_s = 8.0, height_m = 15.0 },"
      " { kind = \"hover\", duration_s = 5.0 }, { kind = \"yaw\", duration_s = 10.0, yaw_deg = 180.0 },"
      " { kind = \"hover\", duration_s = 4.0 }, { kind = \"leg\", duration_s = 15.0, forward_m_s = 4.0 },"
      " { kind = \"land\", duration_s = 10.0 }, { kind = \"hover\", duration_s = 5.0 }]\n");
  ASSERT_FALSE(f.records.empty());
  InsEstimator ins;
  configure_multirotor(ins, f);
  const Vector3d c_true(5.0, -4.0, 8.0);
  const std::int64_t t0 = f.records.front().t_ns();
  double c_error_uT = -1.0, heading_deg = 0.0;
  NavState nav{};
  for (const SensorRecord& r : f.records) {
    if (feed(ins, r)) continue;
    // Before the first leg (28 s): the hover and its spin are all the field had.
    if (c_error_uT < 0.0 && static_cast<double>(r.truth.t_ns - t0) * 1e-9 >= 27.5) {
      ins.output(nav);
      c_error_uT = (ins.core().state().kf.x.motor_field_uT - c_true).norm();
      heading_deg = heading_error_deg(nav, r);
    }
  }
  std::printf("taken off 1 s after power-up: before the first leg the field is %.2f uT off, the heading %.2f deg\n",
              c_error_uT, heading_deg);
  // Measured: 0.29 uT and -0.04 deg (0.23 uT and -0.11 deg before the heading-times-tilt term
  // widened the velocity through the spin, add_heading_tilt_noise); before the climb opened the
  // update, the field untouched (10.25 uT off: its prior, zero) and -1.98 deg.
  ASSERT_GE(c_error_uT, 0.0);
  EXPECT_LT(c_error_uT, 0.335);
  EXPECT_LT(std::abs(heading_deg), 0.5);
}

}  // namespace
}  // namespace insd::ins
