#include "insd/ins/ins_options.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "insd/fixed_name.hpp"
#include "insd/imu_noise_presets.hpp"
#include "insd/ins/gnss_updates.hpp"
#include "insd/option_view.hpp"

namespace insd::ins {

namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kInsOptions[] = {
    // The IMU's noise is the chip's (interfaces/insd/imu_noise_presets.hpp): explicit option >
    // the imu_model's preset > the declared default, the ADIS16405's row.
    {.key = "imu_model", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "the IMU chip whose datasheet noise is the default of the four noise options below "
                "(default: the source's, else the ADIS16405's values)", .choices = insd::kImuModelChoices},
    {.key = "gyro_noise_rad_s_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "gyro angle random walk (white-noise density; default: imu_model's, ADIS16405 6.0e-4)",
     .min = 1e-7, .max = 1.0},
    {.key = "accel_noise_m_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "accelerometer velocity random walk (white-noise density; default: imu_model's, "
                "ADIS16405 3.3e-3)", .min = 1e-7, .max = 10.0},
    {.key = "gyro_bias_walk_rad_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "gyro bias random walk density (default: imu_model's, ADIS16405 1.0e-5)", .min = 0.0, .max = 1.0},
    {.key = "accel_bias_walk_m_s3_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "accelerometer bias random walk density (default: imu_model's, ADIS16405 1.0e-4)",
     .min = 0.0, .max = 1.0},
    {.key = "gyro_scale_sigma", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "gyro scale-factor error, 1 sigma (fraction): the attitude variance grows by its square "
                "per radian turned; default: imu_model's (itg3200-adxl345 0.02), else 0 (calibrated)",
     .min = 0.0, .max = 0.5},
    {.key = "accel_scale_sigma", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "accelerometer scale-factor error, 1 sigma (fraction): the prior of three scale-factor "
                "states, learnt as the vehicle rests in different attitudes; default: imu_model's "
                "(itg3200-adxl345 0.005), else 0 (no scale states)",
     .min = 0.0, .max = 0.2},
    // The vehicle's vibration, not the chip's noise: added root-sum-square to it in the prediction.
    {.key = "vibration_gyro_rad_s_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "rotor vibration on the gyro as a white-noise density (default: 1.5e-3 for vehicle = "
                "\"multirotor\", PX4 EKF2_GYR_NOISE 0.015 rad/s at its 100 Hz step; 0 otherwise)",
     .min = 0.0, .max = 1.0},
    {.key = "vibration_accel_m_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "rotor vibration on the accelerometer as a white-noise density (default: 0.035 for "
                "\"multirotor\", PX4 EKF2_ACC_NOISE 0.35 m/s^2 at 100 Hz; 0 otherwise); in flight the "
                "drag window's measured scatter is used when larger", .min = 0.0, .max = 10.0},
    {.key = "gyro_bias_init_rad_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the gyro bias before any estimate (uncalibrated MEMS)", .min = 1e-6, .max = 1.0},
    {.key = "accel_bias_init_m_s2", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "1-sigma of the accelerometer bias before any estimate (default: what the imu_model's "
                "own offset calibration leaves, itg3200-adxl345 0.044; else 0.5, uncalibrated MEMS)",
     .min = 1e-5, .max = 5.0},
    {.key = "gyro_bias_warm_rad_s", .type = OptionType::kFloat, .default_toml = "0.0035",
     .meaning = "1-sigma of the gyro bias when it starts from a saved state (turn-on repeatability)", .min = 1e-6, .max = 1.0},
    // Renamed from *_seeded_* ("seed" names the paper): refused naming the new key.
    {.key = "gyro_bias_seeded_rad_s", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "renamed gyro_bias_warm_rad_s (refused)", .choices = "renamed gyro_bias_warm_rad_s"},
    {.key = "accel_bias_seeded_m_s2", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "renamed accel_bias_warm_m_s2 (refused)", .choices = "renamed accel_bias_warm_m_s2"},
    {.key = "accel_bias_warm_m_s2", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the accelerometer bias when it starts from a saved state", .min = 1e-5, .max = 5.0},
    {.key = "align_static_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "rest needed for a static alignment (s)", .min = 0.05, .max = 600.0},
    {.key = "align_speed_m_s", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "GNSS speed above which heading is taken from the course (m/s)", .min = 0.2, .max = 100.0},
    {.key = "align_tilt_sigma_deg", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "1-sigma of roll/pitch right after alignment (deg)", .min = 0.01, .max = 30.0},
    {.key = "align_heading_sigma_deg", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "1-sigma of heading right after alignment (deg)", .min = 0.01, .max = 90.0},
    {.key = "align_gravity_window_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "block of the gravity averaged through vibration (s); two steady blocks align",
     .min = 0.1, .max = 30.0},
    {.key = "align_gravity_rate_deg_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "largest mean gyro rate of a block averaged for gravity (deg/s): the body does not turn",
     .min = 0.1, .max = 90.0},
    {.key = "align_gravity_shift_m_s2", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "largest change of the mean specific force between two blocks, beyond its noise (m/s^2)",
     .min = 0.001, .max = 5.0},
    {.key = "align_course_sigma_deg", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "largest 1-sigma of a ground vehicle's GNSS course (velocity noise over speed) that may "
                "start its heading below align_speed_m_s (deg)", .min = 0.5, .max = 45.0},
    {.key = "gnss_uere_m", .type = OptionType::kFloat, .default_toml = "5.5",
     .meaning = "user-equivalent range error: position sigma = DOP x UERE per axis (m)", .min = 0.01, .max = 100.0},
    {.key = "gnss_vdop_per_hdop", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "VDOP assumed as a multiple of HDOP when the receiver gives none", .min = 0.5, .max = 10.0},
    {.key = "gnss_vel_noise_m_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the GNSS horizontal velocity per axis (m/s)", .min = 0.001, .max = 10.0},
    {.key = "gnss_latency_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "delay from a fix's epoch to its reception (s), for sources that do not state it (GnssFix::latency_ns)", .min = 0.0, .max = 1.0},
    {.key = "lever_arm_m", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "GNSS antenna position from the IMU, body FRD (m)", .min = -50.0, .max = 50.0, .length = 3},
    {.key = "gnss_gate_scale", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "multiplier on the 99.99 % chi-square gate of GNSS updates", .min = 0.1, .max = 1e6},
    {.key = "gnss_reset_after_rejections", .type = OptionType::kInteger, .default_toml = "25",
     .meaning = "consecutive rejected fixes after which the position is reset to GNSS", .min = 1, .max = 100000},
    {.key = "gnss_timeout_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "no accepted fix for this long = dead reckoning (s)", .min = 0.1, .max = 60.0},
    {.key = "gnss_error_tau_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "correlation time of the receiver's wandering position error, 0 = white (default: the source's)",
     .min = 0.0, .max = 3600.0},
    {.key = "gnss_error_sigma_m", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "1-sigma of the receiver's wandering horizontal error per axis (default: the source's)",
     .min = 0.0, .max = 100.0},
    {.key = "gnss_white_uere_m", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "UERE of a fix's white part when the wander is modelled: its sigma = DOP x this (default: 0.5 "
                "for vehicle = \"multirotor\", a consumer receiver's; otherwise gnss_uere_m)", .min = 0.01, .max = 100.0},
    {.key = "odom_pull_time_s", .type = OptionType::kFloat, .default_toml = "300.0",
     .meaning = "time constant of the local position's pull towards the absolute one in motion (s)",
     .min = 1.0, .max = 1e6},
    {.key = "zupt", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "zero-velocity and zero-angular-rate updates at rest"},
    {.key = "zupt_noise_m_s", .type = OptionType::kFloat, .default_toml = "0.02",
     .meaning = "1-sigma of the zero-velocity pseudo-measurement (m/s)", .min = 1e-4, .max = 1.0},
    {.key = "zaru_noise_rad_s", .type = OptionType::kFloat, .default_toml = "0.001",
     .meaning = "1-sigma of the zero-angular-rate pseudo-measurement (rad/s)", .min = 1e-6, .max = 0.1},
    kRestWindowOption,
    kRestGyroStdOption,
    kRestAccelStdOption,
    {.key = "rest_accel_shift_m_s2", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "a shift of the mean specific force this large since the rest began ends it (m/s^2)", .min = 1e-4, .max = 5.0},
    {.key = "rest_max_speed_m_s", .type = OptionType::kFloat, .default_toml = "0.3",
     .meaning = "rest also needs estimated and GNSS speed below this (m/s)", .min = 0.01, .max = 5.0},
    {.key = "nhc", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "non-holonomic constraint: no sideways or vertical body velocity (body FRD); auto = on for "
                "[estimator] vehicle = \"ground\" only", .choices = "auto|on|off"},
    {.key = "course_heading", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "take the GNSS course as the heading (in-motion alignment, a heading not yet known); auto = "
                "for vehicle = \"ground\" only (a multirotor's course is not its heading)", .choices = "auto|on|off"},
    {.key = "nhc_noise_m_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the sideways part of the non-holonomic pseudo-measurement (m/s)", .min = 1e-4, .max = 10.0},
    {.key = "nhc_vertical_noise_m_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the vertical part of the non-holonomic pseudo-measurement (m/s)", .min = 1e-4, .max = 10.0},
    {.key = "nhc_rate_hz", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "rate of non-holonomic updates (Hz)", .min = 0.1, .max = 1000.0},
    {.key = "drag", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "rotor-drag fusion with wind (north, east) and drag-coefficient states: the body-horizontal "
                "specific force is -k (v_body - R^T wind); auto = on for vehicle = \"multirotor\" only", .choices = "auto|on|off"},
    {.key = "drag_coeff_1_s", .type = OptionType::kFloat, .default_toml = "0.25",
     .meaning = "rotor drag coefficient k: its prior, or its value when drag_coeff_sigma_1_s = 0 (1/s)", .min = 0.01, .max = 5.0},
    {.key = "drag_coeff_sigma_1_s", .type = OptionType::kFloat, .default_toml = "0.15",
     .meaning = "1-sigma of the drag coefficient's prior; 0 holds the configured value (1/s)", .min = 0.0, .max = 5.0},
    {.key = "drag_coeff_walk_1_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "1.0e-4",
     .meaning = "random walk density of the drag coefficient (payload, air density)", .min = 0.0, .max = 1.0},
    {.key = "wind_init_m_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "1-sigma of the unknown wind per horizontal axis before any drag update (m/s)", .min = 0.01, .max = 50.0},
    {.key = "wind_walk_m_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "0.25",
     .meaning = "random walk density of the wind states: at gust rate (1 m/s gusts over seconds), "
                "since a gust the wind has not followed reads as ground speed in an outage", .min = 0.0, .max = 10.0},
    {.key = "drag_noise_m_s2", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "1-sigma of what the drag model misses per body axis, beyond the window's own scatter (m/s^2)", .min = 1e-3, .max = 10.0},
    {.key = "drag_rate_hz", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "rate of drag updates; the accelerometer is averaged over each period (Hz)", .min = 0.5, .max = 100.0},
    {.key = "drag_min_height_m", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "no drag update below this height above the last rest (ground effect, ground layer) (m)", .min = 0.0, .max = 100.0},
    {.key = "mag_heading", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "heading update from the magnetometer when one is present"},
    {.key = "mag_heading_noise_deg", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "1-sigma of the magnetometer heading (deg)", .min = 0.01, .max = 90.0},
    {.key = "mag_norm_tolerance", .type = OptionType::kFloat, .default_toml = "0.15",
     .meaning = "reject magnetometer samples whose norm is off the reference by this fraction", .min = 0.0, .max = 10.0},
    {.key = "mag_dip_tolerance_deg", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "reject magnetometer samples whose dip is off the reference by this (deg)", .min = 0.0, .max = 90.0},
    {.key = "mag_rate_hz", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "rate of magnetometer heading updates (Hz)", .min = 0.1, .max = 1000.0},
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination, true = magnetic + this (default: the site's)", .min = -180.0, .max = 180.0},
    {.key = "motor_field", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "learn and remove the motor currents' field (a body vector times the thrust ratio, from the "
                "body-z specific force: three filter states, with the magnetometer fused on its three axes); "
                "auto = on for vehicle = \"multirotor\" only",
     .choices = "auto|on|off"},
    {.key = "motor_field_prior_uT", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "1-sigma of each motor-field coefficient before learning (uT per unit thrust ratio)", .min = 0.01, .max = 1000.0},
    {.key = "motor_field_walk_uT_sqrt_s", .type = OptionType::kFloat, .default_toml = "0.03",
     .meaning = "random walk of the motor-field coefficients (uT/sqrt(s))", .min = 0.0, .max = 10.0},
    {.key = "gyro_scale_state", .type = OptionType::kEnum, .default_toml = "\"auto\"",
     .meaning = "learn the gyro's body-z scale-factor error as a filter state (prior: gyro_scale_state_sigma), "
                "for yaw spins and long turns; auto = on for vehicle = \"multirotor\" only",
     .choices = "auto|on|off"},
    {.key = "gyro_scale_state_sigma", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "1-sigma of the z scale-factor state before learning (fraction; default: gyro_scale_sigma where "
                "the chip's preset has one, else 0.01: a MEMS gyro's +-3 % sensitivity tolerance as 3 sigma)",
     .min = 0.0, .max = 0.5},
    {.key = "baro", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "fuse barometer records (pressure altitude + an offset state) when a source sends them"},
    {.key = "baro_noise_m", .type = OptionType::kFloat, .default_toml = "0.3",
     .meaning = "1-sigma of one barometric height update, turbulence included (m)", .min = 0.01, .max = 100.0},
    {.key = "baro_rate_hz", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "rate of barometer updates, each the mean of the samples since the last (Hz)", .min = 0.1, .max = 1000.0},
    {.key = "baro_offset_walk_m_sqrt_s", .type = OptionType::kFloat, .default_toml = "0.02",
     .meaning = "random walk of the barometric offset from the ellipsoid (the weather) (m/sqrt(s))", .min = 0.0, .max = 10.0},
    {.key = "baro_wash_coef", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "rotor-wash static-pressure error as a fraction of the dynamic pressure: de-weights the "
                "barometer with speed", .min = 0.0, .max = 2.0},
    {.key = "baro_wash_sigma", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "1-sigma of the learnt rotor-wash coefficients (static-pressure error / dynamic pressure, body x "
                "and y), 0 = not modelled", .min = 0.0, .max = 2.0},
    {.key = "baro_ground_effect_height_m", .type = OptionType::kFloat, .default_toml = "2.0",
     .meaning = "below this height above take-off the barometer may read low (ground effect) (m)",
     .min = 0.0, .max = 100.0},
    {.key = "baro_ground_effect_m", .type = OptionType::kFloat, .default_toml = "1.5",
     .meaning = "in ground effect, a barometric height up to this much below the estimate is no news (m)",
     .min = 0.0, .max = 100.0},
    {.key = "baro_reset_after_rejections", .type = OptionType::kInteger, .default_toml = "50",
     .meaning = "consecutive rejected barometer updates after which its offset starts again", .min = 1, .max = 100000},
    {.key = "origin_lat_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "fixed navigation origin latitude (default: the site's, else the first fix)", .min = -90.0, .max = 90.0},
    {.key = "origin_lon_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "fixed navigation origin longitude", .min = -180.0, .max = 180.0},
    {.key = "origin_alt_m", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "fixed navigation origin ellipsoidal height", .min = -1000.0, .max = 100000.0},
};

}  // namespace

insd::OptionTable ins_options() { return insd::options_of(kInsOptions); }

namespace {

// "auto" | "on" | "off" -> on or off; auto follows what the vehicle allows.
bool model_on(const std::string& choice, bool vehicle_allows) {
  return choice == "on" || (choice == "auto" && vehicle_allows);
}

}  // namespace

insd::Status load_ins_params(const toml::table& t, const insd::SiteInfo& site, InsParams& p) {
  const insd::Options o(t, ins_options());
  const insd::VehicleKind vehicle = site.vehicle;
  // The motion models a vehicle allows: the option forces them, "auto" leaves it to the vehicle.
  p.nhc = model_on(o.text("nhc"), vehicle == insd::VehicleKind::kGround);
  p.course_heading = model_on(o.text("course_heading"), vehicle == insd::VehicleKind::kGround);
  p.drag = model_on(o.text("drag"), vehicle == insd::VehicleKind::kMultirotor);
  p.motor_field = model_on(o.text("motor_field"), vehicle == insd::VehicleKind::kMultirotor);
  p.gyro_scale_state = model_on(o.text("gyro_scale_state"), vehicle == insd::VehicleKind::kMultirotor);
  // The IMU chip: the option's, else the source's; its datasheet noise under what is explicit.
  const std::optional<std::string> option_model = o.maybe_text("imu_model");
  const std::string model = option_model.value_or(std::string(insd::name_view(site.imu_model)));
  const std::optional<insd::ImuNoisePreset> preset =
      model.empty() ? insd::default_imu_noise_preset() : insd::imu_noise_preset(model);
  if (!preset) {
    return insd::Status::error("imu_model \"" + model + "\" (from the source's site) is not an IMU with a "
                               "noise preset: one of " + insd::kImuModelChoices);
  }
  p.imu_model = preset->name;
  p.gyro_noise_rad_s_sqrt_hz = o.maybe_number("gyro_noise_rad_s_sqrt_hz").value_or(preset->gyro_noise_rad_s_sqrt_hz);
  p.accel_noise_m_s2_sqrt_hz = o.maybe_number("accel_noise_m_s2_sqrt_hz").value_or(preset->accel_noise_m_s2_sqrt_hz);
  p.gyro_bias_walk_rad_s2_sqrt_hz =
      o.maybe_number("gyro_bias_walk_rad_s2_sqrt_hz").value_or(preset->gyro_bias_walk_rad_s2_sqrt_hz);
  p.accel_bias_walk_m_s3_sqrt_hz =
      o.maybe_number("accel_bias_walk_m_s3_sqrt_hz").value_or(preset->accel_bias_walk_m_s3_sqrt_hz);
  p.gyro_scale_sigma = o.maybe_number("gyro_scale_sigma").value_or(insd::gyro_scale_sigma_of(preset->name));
  p.accel_scale_sigma = o.maybe_number("accel_scale_sigma").value_or(insd::accel_scale_sigma_of(preset->name));
  // The vehicle's vibration (PX4 EKF2's multirotor defaults as densities at its 10 ms step:
  // sigma sqrt(dt)); none on other vehicles.
  const bool rotors = vehicle == insd::VehicleKind::kMultirotor;
  p.gyro_vibration_rad_s_sqrt_hz = o.maybe_number("vibration_gyro_rad_s_sqrt_hz").value_or(rotors ? 1.5e-3 : 0.0);
  p.accel_vibration_m_s2_sqrt_hz = o.maybe_number("vibration_accel_m_s2_sqrt_hz").value_or(rotors ? 0.035 : 0.0);
  p.gyro_bias_init_rad_s = o.number("gyro_bias_init_rad_s");
  // The turn-on bias left by the chip's own offset calibration where the chip says, else
  // uncalibrated MEMS (half a m/s^2).
  constexpr double kUncalibratedAccelBias_m_s2 = 0.5;
  const double chip_accel_bias_m_s2 = insd::accel_bias_turn_on_m_s2_of(preset->name);
  p.accel_bias_init_m_s2 = o.maybe_number("accel_bias_init_m_s2")
                               .value_or(chip_accel_bias_m_s2 > 0.0 ? chip_accel_bias_m_s2 : kUncalibratedAccelBias_m_s2);
  p.gyro_bias_warm_rad_s = o.number("gyro_bias_warm_rad_s");
  p.accel_bias_warm_m_s2 = o.number("accel_bias_warm_m_s2");
  p.align_static_s = o.number("align_static_s");
  p.align_speed_m_s = o.number("align_speed_m_s");
  p.align_tilt_sigma_deg = o.number("align_tilt_sigma_deg");
  p.align_heading_sigma_deg = o.number("align_heading_sigma_deg");
  p.align_gravity_window_s = o.number("align_gravity_window_s");
  p.align_gravity_rate_deg_s = o.number("align_gravity_rate_deg_s");
  p.align_gravity_shift_m_s2 = o.number("align_gravity_shift_m_s2");
  p.align_course_sigma_deg = o.number("align_course_sigma_deg");
  p.gnss_uere_m = o.number("gnss_uere_m");
  p.gnss_vdop_per_hdop = o.number("gnss_vdop_per_hdop");
  p.gnss_vel_noise_m_s = o.number("gnss_vel_noise_m_s");
  p.gnss_latency_s = o.number("gnss_latency_s");
  const std::vector<double> lever = o.numbers("lever_arm_m");  // length 3, declared
  p.lever_arm_m = Eigen::Vector3d(lever.at(0), lever.at(1), lever.at(2));
  p.gnss_gate_scale = o.number("gnss_gate_scale");
  p.gnss_reset_after_rejections = static_cast<int>(o.integer("gnss_reset_after_rejections"));
  p.gnss_timeout_s = o.number("gnss_timeout_s");
  // NaN: the GNSS source's (SiteInfo); where it says nothing, a multirotor's receiver class
  // (gnss_updates.hpp), and any other vehicle's white.
  const bool class_wander = rotors && !(std::isfinite(site.gnss_error_tau_s) && std::isfinite(site.gnss_error_sigma_m));
  p.gnss_error_tau_s = o.maybe_number("gnss_error_tau_s").value_or(class_wander ? kConsumerGnssErrorTau_s : InsParams::kUnset);
  p.gnss_error_sigma_m =
      o.maybe_number("gnss_error_sigma_m").value_or(class_wander ? kConsumerGnssErrorSigma_m : InsParams::kUnset);
  p.gnss_white_uere_m = o.maybe_number("gnss_white_uere_m").value_or(rotors ? kConsumerGnssWhiteUere_m : p.gnss_uere_m);
  p.odom_pull_time_s = o.number("odom_pull_time_s");
  p.zupt = o.flag("zupt");
  p.zupt_noise_m_s = o.number("zupt_noise_m_s");
  p.zaru_noise_rad_s = o.number("zaru_noise_rad_s");
  p.rest_window_s = o.number("rest_window_s");
  p.rest_gyro_std_rad_s = o.number("rest_gyro_std_rad_s");
  p.rest_accel_std_m_s2 = o.number("rest_accel_std_m_s2");
  p.rest_accel_shift_m_s2 = o.number("rest_accel_shift_m_s2");
  p.rest_max_speed_m_s = o.number("rest_max_speed_m_s");
  p.nhc_noise_m_s = o.number("nhc_noise_m_s");
  p.nhc_vertical_noise_m_s = o.number("nhc_vertical_noise_m_s");
  p.nhc_rate_hz = o.number("nhc_rate_hz");
  p.drag_coeff_1_s = o.number("drag_coeff_1_s");
  p.drag_coeff_sigma_1_s = o.number("drag_coeff_sigma_1_s");
  p.drag_coeff_walk_1_s2_sqrt_hz = o.number("drag_coeff_walk_1_s2_sqrt_hz");
  p.wind_init_m_s = o.number("wind_init_m_s");
  p.wind_walk_m_s2_sqrt_hz = o.number("wind_walk_m_s2_sqrt_hz");
  p.drag_noise_m_s2 = o.number("drag_noise_m_s2");
  p.drag_rate_hz = o.number("drag_rate_hz");
  p.drag_min_height_m = o.number("drag_min_height_m");
  p.mag_heading = o.flag("mag_heading");
  p.mag_heading_noise_deg = o.number("mag_heading_noise_deg");
  p.mag_norm_tolerance = o.number("mag_norm_tolerance");
  p.mag_dip_tolerance_deg = o.number("mag_dip_tolerance_deg");
  p.mag_rate_hz = o.number("mag_rate_hz");
  p.declination_deg = o.maybe_number("declination_deg").value_or(InsParams::kUnset);  // the site's
  p.motor_field_prior_uT = o.number("motor_field_prior_uT");
  constexpr double kMemsGyroScaleSigma = 0.01;  // MPU-9250 class: +-3 % sensitivity tolerance, 3 sigma
  p.gyro_scale_state_sigma = o.maybe_number("gyro_scale_state_sigma")
                                 .value_or(p.gyro_scale_sigma > 0.0 ? p.gyro_scale_sigma : kMemsGyroScaleSigma);
  p.motor_field_walk_uT_sqrt_s = o.number("motor_field_walk_uT_sqrt_s");
  p.baro = o.flag("baro");
  p.baro_noise_m = o.number("baro_noise_m");
  p.baro_rate_hz = o.number("baro_rate_hz");
  p.baro_offset_walk_m_sqrt_s = o.number("baro_offset_walk_m_sqrt_s");
  p.baro_wash_coef = o.number("baro_wash_coef");
  p.baro_wash_sigma = o.number("baro_wash_sigma");
  p.baro_ground_effect_height_m = o.number("baro_ground_effect_height_m");
  p.baro_ground_effect_m = o.number("baro_ground_effect_m");
  p.baro_reset_after_rejections = static_cast<int>(o.integer("baro_reset_after_rejections"));
  // NaN: the site's origin, else the first fix.
  p.origin_lat_deg = o.maybe_number("origin_lat_deg").value_or(InsParams::kUnset);
  p.origin_lon_deg = o.maybe_number("origin_lon_deg").value_or(InsParams::kUnset);
  p.origin_alt_m = o.maybe_number("origin_alt_m").value_or(InsParams::kUnset);
  return insd::Status::ok();
}

insd::Status load_ins_params(const toml::table& t, insd::VehicleKind vehicle, InsParams& p) {
  insd::SiteInfo site;  // no chip named: the declared noise
  site.vehicle = vehicle;
  return load_ins_params(t, site, p);
}

// The declared defaults: what a configured estimator gets from an empty table.
InsParams::InsParams() { (void)load_ins_params(toml::table{}, insd::VehicleKind::kGround, *this); }

}  // namespace insd::ins
