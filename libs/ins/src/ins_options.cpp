#include "insd/ins/ins_options.hpp"

#include "insd/ins/option_reader.hpp"

namespace insd::ins {

namespace {

using insd::OptionSpec;
using insd::OptionType;

constexpr OptionSpec kInsOptions[] = {
    {.key = "gyro_noise_rad_s_sqrt_hz", .type = OptionType::kFloat, .default_toml = "6.0e-4",
     .meaning = "gyro angle random walk (white-noise density)", .min = 1e-7, .max = 1.0},
    {.key = "accel_noise_m_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "3.3e-3",
     .meaning = "accelerometer velocity random walk (white-noise density)", .min = 1e-7, .max = 10.0},
    {.key = "gyro_bias_walk_rad_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "1.0e-5",
     .meaning = "gyro bias random walk density", .min = 0.0, .max = 1.0},
    {.key = "accel_bias_walk_m_s3_sqrt_hz", .type = OptionType::kFloat, .default_toml = "1.0e-4",
     .meaning = "accelerometer bias random walk density", .min = 0.0, .max = 1.0},
    {.key = "gyro_bias_init_rad_s", .type = OptionType::kFloat, .default_toml = "0.05",
     .meaning = "1-sigma of the gyro bias before any estimate (uncalibrated MEMS)", .min = 1e-6, .max = 1.0},
    {.key = "accel_bias_init_m_s2", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "1-sigma of the accelerometer bias before any estimate", .min = 1e-5, .max = 5.0},
    {.key = "gyro_bias_seeded_rad_s", .type = OptionType::kFloat, .default_toml = "0.0035",
     .meaning = "1-sigma of the gyro bias when it starts from a saved state (turn-on repeatability)", .min = 1e-6, .max = 1.0},
    {.key = "accel_bias_seeded_m_s2", .type = OptionType::kFloat, .default_toml = "0.05",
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
     .meaning = "delay from the fix's epoch to its reception (s)", .min = 0.0, .max = 1.0},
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
    {.key = "wind_walk_m_s2_sqrt_hz", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "random walk density of the wind states", .min = 0.0, .max = 10.0},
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

insd::Status load_ins_params(const toml::table& t, insd::VehicleKind vehicle, InsParams& p) {
  OptionReader r(t, ins_options());
  // The motion models a vehicle allows: the option forces them, "auto" leaves it to the vehicle.
  const bool ground = vehicle == insd::VehicleKind::kGround;
  const bool multirotor = vehicle == insd::VehicleKind::kMultirotor;
  std::string nhc = "auto", course_heading = "auto", drag = "auto";
  r.read("nhc", nhc);
  r.read("course_heading", course_heading);
  r.read("drag", drag);
  p.nhc = model_on(nhc, ground);
  p.course_heading = model_on(course_heading, ground);
  p.drag = model_on(drag, multirotor);
  r.read("gyro_noise_rad_s_sqrt_hz", p.gyro_noise_rad_s_sqrt_hz);
  r.read("accel_noise_m_s2_sqrt_hz", p.accel_noise_m_s2_sqrt_hz);
  r.read("gyro_bias_walk_rad_s2_sqrt_hz", p.gyro_bias_walk_rad_s2_sqrt_hz);
  r.read("accel_bias_walk_m_s3_sqrt_hz", p.accel_bias_walk_m_s3_sqrt_hz);
  r.read("gyro_bias_init_rad_s", p.gyro_bias_init_rad_s);
  r.read("accel_bias_init_m_s2", p.accel_bias_init_m_s2);
  r.read("gyro_bias_seeded_rad_s", p.gyro_bias_seeded_rad_s);
  r.read("accel_bias_seeded_m_s2", p.accel_bias_seeded_m_s2);
  r.read("align_static_s", p.align_static_s);
  r.read("align_speed_m_s", p.align_speed_m_s);
  r.read("align_tilt_sigma_deg", p.align_tilt_sigma_deg);
  r.read("align_heading_sigma_deg", p.align_heading_sigma_deg);
  r.read("align_gravity_window_s", p.align_gravity_window_s);
  r.read("align_gravity_rate_deg_s", p.align_gravity_rate_deg_s);
  r.read("align_gravity_shift_m_s2", p.align_gravity_shift_m_s2);
  r.read("align_course_sigma_deg", p.align_course_sigma_deg);
  r.read("gnss_uere_m", p.gnss_uere_m);
  r.read("gnss_vdop_per_hdop", p.gnss_vdop_per_hdop);
  r.read("gnss_vel_noise_m_s", p.gnss_vel_noise_m_s);
  r.read("gnss_latency_s", p.gnss_latency_s);
  r.read("lever_arm_m", p.lever_arm_m);
  r.read("gnss_gate_scale", p.gnss_gate_scale);
  r.read("gnss_reset_after_rejections", p.gnss_reset_after_rejections);
  r.read("gnss_timeout_s", p.gnss_timeout_s);
  r.read("gnss_error_tau_s", p.gnss_error_tau_s);
  r.read("gnss_error_sigma_m", p.gnss_error_sigma_m);
  r.read("odom_pull_time_s", p.odom_pull_time_s);
  r.read("zupt", p.zupt);
  r.read("zupt_noise_m_s", p.zupt_noise_m_s);
  r.read("zaru_noise_rad_s", p.zaru_noise_rad_s);
  r.read("rest_window_s", p.rest_window_s);
  r.read("rest_gyro_std_rad_s", p.rest_gyro_std_rad_s);
  r.read("rest_accel_std_m_s2", p.rest_accel_std_m_s2);
  r.read("rest_accel_shift_m_s2", p.rest_accel_shift_m_s2);
  r.read("rest_max_speed_m_s", p.rest_max_speed_m_s);
  r.read("nhc_noise_m_s", p.nhc_noise_m_s);
  r.read("nhc_vertical_noise_m_s", p.nhc_vertical_noise_m_s);
  r.read("nhc_rate_hz", p.nhc_rate_hz);
  r.read("drag_coeff_1_s", p.drag_coeff_1_s);
  r.read("drag_coeff_sigma_1_s", p.drag_coeff_sigma_1_s);
  r.read("drag_coeff_walk_1_s2_sqrt_hz", p.drag_coeff_walk_1_s2_sqrt_hz);
  r.read("wind_init_m_s", p.wind_init_m_s);
  r.read("wind_walk_m_s2_sqrt_hz", p.wind_walk_m_s2_sqrt_hz);
  r.read("drag_noise_m_s2", p.drag_noise_m_s2);
  r.read("drag_rate_hz", p.drag_rate_hz);
  r.read("drag_min_height_m", p.drag_min_height_m);
  r.read("mag_heading", p.mag_heading);
  r.read("mag_heading_noise_deg", p.mag_heading_noise_deg);
  r.read("mag_norm_tolerance", p.mag_norm_tolerance);
  r.read("mag_dip_tolerance_deg", p.mag_dip_tolerance_deg);
  r.read("mag_rate_hz", p.mag_rate_hz);
  r.read("declination_deg", p.declination_deg);
  r.read("baro", p.baro);
  r.read("baro_noise_m", p.baro_noise_m);
  r.read("baro_rate_hz", p.baro_rate_hz);
  r.read("baro_offset_walk_m_sqrt_s", p.baro_offset_walk_m_sqrt_s);
  r.read("baro_wash_coef", p.baro_wash_coef);
  r.read("baro_ground_effect_height_m", p.baro_ground_effect_height_m);
  r.read("baro_ground_effect_m", p.baro_ground_effect_m);
  r.read("baro_reset_after_rejections", p.baro_reset_after_rejections);
  r.read("origin_lat_deg", p.origin_lat_deg);
  r.read("origin_lon_deg", p.origin_lon_deg);
  r.read("origin_alt_m", p.origin_alt_m);
  return r.status();
}

}  // namespace insd::ins
