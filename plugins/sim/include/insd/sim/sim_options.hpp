// The sim source's declared options (see interfaces/insd/options.hpp): one table serves config
// validation, defaults and `insd --describe sim`.
//
// Sensor defaults come from the datasheets of the seed's chips (ITG-3200 gyro, ADXL345
// accelerometer, LSM303DLM magnetometer, LS20031 GPS). Where a datasheet gives only the raw,
// untrimmed spread of an offset or gain (ITG-3200 zero-rate output +-40 deg/s, ADXL345 gain
// 230..282 LSB/g), the default is the residual after the at-rest calibration the seed's firmware
// does, and the meaning says so.
#pragma once

#include <iterator>

#include "insd/imu_noise_presets.hpp"
#include "insd/options.hpp"
#include "insd/sim/multirotor_options.hpp"

namespace insd::sim {

inline constexpr OptionSpec kSegmentOptions[] = {
    {.key = "kind", .type = OptionType::kEnum, .default_toml = nullptr,
     .meaning = "segment kind: straight | turn | slope | stop", .choices = "straight|turn|slope|stop"},
    {.key = "duration_s", .type = OptionType::kFloat, .default_toml = nullptr,
     .meaning = "how long the segment lasts (s)", .min = 0.01, .max = 1e6},
    {.key = "speed_m_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "forward speed to ramp to (m/s); absent = keep the current speed; ignored by stop",
     .min = 0.0, .max = 10.0},
    {.key = "yaw_rate_deg_s", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "turn: peak yaw rate (deg/s, + = clockwise from above); heading changes by "
                "yaw_rate * (duration - ramp_s)",
     .min = -180.0, .max = 180.0},
    {.key = "pitch_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "slope: the grade's pitch (deg, + = climbing), ramped in and out within the segment; "
                "at speed 0 a tilt held at rest, up to +-90 (the robot on its rear end)",
     .min = -90.0, .max = 90.0},
};

// ~63 s: rest for alignment, drive, turn right, climb and descend a hill, turn left, stop.
inline constexpr const char* kDefaultCourseToml =
    "[{kind = \"stop\", duration_s = 10.0},"
    " {kind = \"straight\", duration_s = 10.0, speed_m_s = 1.5},"
    " {kind = \"turn\", duration_s = 6.0, yaw_rate_deg_s = 15.0},"
    " {kind = \"straight\", duration_s = 5.0},"
    " {kind = \"slope\", duration_s = 8.0, pitch_deg = 10.0},"
    " {kind = \"slope\", duration_s = 8.0, pitch_deg = -10.0},"
    " {kind = \"turn\", duration_s = 6.0, yaw_rate_deg_s = -15.0},"
    " {kind = \"straight\", duration_s = 5.0},"
    " {kind = \"stop\", duration_s = 5.0}]";

inline constexpr OptionSpec kSimOptions[] = {
    // --- run control
    {.key = "speed", .type = OptionType::kNumberOrKeyword, .default_toml = "1.0",
     .meaning = "factor of real time (1.0: records released at their CLOCK_MONOTONIC stamps), or "
                "\"max\": as fast as the consumer takes them (lockstep, simulated clock from 1 s)",
     .min = 0.1, .max = 10.0, .choices = "max"},
    {.key = "duration_s", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "simulated time after which the source finishes; 0 = forever in real time, 300 s "
                "at speed \"max\" (a lockstep run must end)",
     .min = 0.0, .max = 1e7},
    {.key = "random_seed", .type = OptionType::kInteger, .default_toml = "1",
     .meaning = "random seed of every sensor's noise: the same random_seed gives bit-identical records",
     .min = 0.0},
    // Renamed random_seed ("seed" names the paper): declared, with the new name as its only
    // "choice", so that validation refuses a config that still says seed = N naming random_seed
    // (as an unknown key it would be offered "speed").
    {.key = "seed", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "renamed random_seed (refused)", .choices = "renamed random_seed"},
    {.key = "ideal_sensors", .type = OptionType::kBool, .default_toml = "false",
     .meaning = "no noise, bias, scale-factor or quantisation error on any sensor (the "
                "magnetometer's hard/soft-iron distortion stays: it belongs to the vehicle)"},
    // --- course and site
    {.key = "course", .type = OptionType::kTableArray, .default_toml = kDefaultCourseToml,
     .meaning = "the looped course: segments {kind, duration_s, speed_m_s, yaw_rate_deg_s, "
                "pitch_deg}",
     .children = kSegmentOptions, .n_children = std::size(kSegmentOptions)},
    {.key = "max_accel_m_s2", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "peak forward acceleration of speed changes (m/s^2)", .min = 0.01, .max = 10.0},
    {.key = "ramp_s", .type = OptionType::kFloat, .default_toml = "1.0",
     .meaning = "shortest smooth ramp of speed, yaw rate and pitch (s)", .min = 0.01, .max = 60.0},
    {.key = "origin_lat_deg", .type = OptionType::kFloat, .default_toml = "-0.2105",
     .meaning = "start latitude (deg, WGS-84); default: Escuela Politecnica Nacional, Quito",
     .min = -89.0, .max = 89.0},
    {.key = "origin_lon_deg", .type = OptionType::kFloat, .default_toml = "-78.4889",
     .meaning = "start longitude (deg, WGS-84)", .min = -180.0, .max = 180.0},
    {.key = "origin_alt_m", .type = OptionType::kFloat, .default_toml = "2850.0",
     .meaning = "start height above the WGS-84 ellipsoid (m); Quito is ~2820 m above MSL",
     .min = -500.0, .max = 10000.0},
    {.key = "initial_heading_deg", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "heading at the start, from true north, clockwise (deg)", .min = -360.0, .max = 360.0},
    {.key = "mag_field_ned_uT", .type = OptionType::kFloatArray, .default_toml = "[27.5, -1.0, 10.6]",
     .meaning = "Earth's field in NED (uT); default: approx. WMM/IGRF main field at Quito, "
                "F ~29.5 uT, inclination ~+21 deg, declination ~-2 deg (check NOAA's calculator "
                "for your site and date)",
     .min = -100.0, .max = 100.0, .length = 3},
    {.key = "declination_deg", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "magnetic declination given to the estimators (deg, east +); absent = the one "
                "the reference field implies, atan2(E, N)",
     .min = -180.0, .max = 180.0},
    {.key = "start_utc", .type = OptionType::kString, .default_toml = "\"2014-06-12T15:00:00Z\"",
     .meaning = "UTC of simulated time 0, YYYY-MM-DDTHH:MM:SSZ (stamps the GPS fixes)"},
    // --- rates
    {.key = "imu_rate_hz", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "gyro + accelerometer rate (Hz); the seed samples at 100 Hz (dt = 0.01 s)",
     .min = 1.0, .max = 1000.0},
    {.key = "mag_rate_hz", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "magnetometer rate (Hz); the LSM303DLM itself tops out at 75 Hz", .min = 0.5,
     .max = 1000.0},
    {.key = "gps_rate_hz", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "GPS fix rate (Hz); LS20031 default 5 Hz, up to 10 Hz", .min = 0.1, .max = 10.0},
    {.key = "mag_enabled", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "emit magnetometer samples"},
    {.key = "gps_enabled", .type = OptionType::kBool, .default_toml = "true",
     .meaning = "emit GPS fixes"},
    {.key = "gps_via_nmea", .type = OptionType::kBool, .default_toml = "false",
     .meaning = "format each fix as NMEA GGA + RMC and decode it with insd's NMEA parser (when "
                "built with it) instead of emitting the fix directly"},
    {.key = "gps_first_fix_s", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "simulated time of the first GPS fix (s): a cold receiver needs ~35 s",
     .min = 0.0, .max = 3600.0},
    // --- the IMU chip imitated: its datasheet noise (interfaces/insd/imu_noise_presets.hpp, the
    // rows the estimators take too) is the default of the four noise keys below
    {.key = "imu_model", .type = OptionType::kEnum, .default_toml = "",
     .meaning = "the IMU chip the simulated sensors imitate, told to the estimators as the site's "
                "imu_model; its datasheet noise is the default of the gyro/accel noise density and "
                "bias random walk (default: itg3200-adxl345 for vehicle = \"robot\", the seed's board; "
                "mpu9250 for \"multirotor\")",
     .choices = kImuModelChoices},
    // --- gyro: ITG-3200 (InvenSense PS-ITG-3200A-00, rev 1.4, electrical characteristics)
    {.key = "gyro_noise_density_deg_s_rthz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "gyro white noise density (deg/s/sqrt(Hz)); default: imu_model's (ITG-3200 rate "
                "noise spectral density 0.03, total RMS 0.38 deg/s at 100 Hz; MPU-9250 0.01)",
     .min = 0.0, .max = 10.0},
    {.key = "gyro_bias_sigma_deg_s", .type = OptionType::kFloat, .default_toml = "0.5",
     .meaning = "gyro turn-on bias, 1-sigma per axis (deg/s); ITG-3200 raw zero-rate output is "
                "+-40 deg/s, the default is the residual after at-rest calibration",
     .min = 0.0, .max = 50.0},
    {.key = "gyro_bias_rw_deg_s_rts", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "gyro bias random walk (deg/s/sqrt(s)); default: imu_model's (not in the MEMS "
                "datasheets: 0.002, typical of their class)",
     .min = 0.0, .max = 1.0},
    {.key = "gyro_scale_sigma", .type = OptionType::kFloat, .default_toml = "0.02",
     .meaning = "gyro scale-factor error, 1-sigma (fraction); ITG-3200 initial sensitivity "
                "tolerance +-6 % taken as 3-sigma",
     .min = 0.0, .max = 0.5},
    {.key = "gyro_lsb_deg_s", .type = OptionType::kFloat, .default_toml = "0.0695652",
     .meaning = "gyro quantisation step (deg/s); ITG-3200: 14.375 LSB per deg/s", .min = 0.0,
     .max = 10.0},
    {.key = "gyro_range_deg_s", .type = OptionType::kFloat, .default_toml = "2000.0",
     .meaning = "gyro full scale (+-deg/s); ITG-3200: +-2000", .min = 1.0, .max = 10000.0},
    // --- accelerometer: ADXL345 (Analog Devices ADXL345 datasheet rev. E, Table 1)
    {.key = "accel_noise_density_ug_rthz", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "accelerometer white noise density (ug/sqrt(Hz)); default: imu_model's (ADXL345: "
                "290, from 0.75 LSB rms (x, y; 1.1 LSB z) of 3.9 mg at 100 Hz output rate; MPU-9250 300)",
     .min = 0.0, .max = 100000.0},
    {.key = "accel_bias_sigma_mg", .type = OptionType::kFloat, .default_toml = "10.0",
     .meaning = "accelerometer turn-on bias, 1-sigma per axis (mg); ADXL345 raw 0 g offset is "
                "+-40 mg (x, y) and +-80 mg (z), the default is the residual after calibration",
     .min = 0.0, .max = 500.0},
    {.key = "accel_bias_rw_ug_rts", .type = OptionType::kFloat, .default_toml = "",
     .meaning = "accelerometer bias random walk (ug/sqrt(s)); default: imu_model's (not in the "
                "datasheets: 20 for the ADXL345, 30 for the MPU-9250 class)", .min = 0.0,
     .max = 10000.0},
    {.key = "accel_scale_sigma", .type = OptionType::kFloat, .default_toml = "0.01",
     .meaning = "accelerometer scale-factor error, 1-sigma (fraction); ADXL345 raw gain spread "
                "230..282 LSB/g, the default is the residual after calibration",
     .min = 0.0, .max = 0.5},
    {.key = "accel_lsb_mg", .type = OptionType::kFloat, .default_toml = "3.9",
     .meaning = "accelerometer quantisation step (mg); ADXL345 full resolution: 3.9 mg/LSB",
     .min = 0.0, .max = 100.0},
    {.key = "accel_range_g", .type = OptionType::kFloat, .default_toml = "16.0",
     .meaning = "accelerometer full scale (+-g); ADXL345: +-2/4/8/16 g", .min = 1.0, .max = 100.0},
    // --- magnetometer: LSM303DLM (ST LSM303DLM datasheet, Doc ID 018725, gain at +-1.3 gauss)
    {.key = "mag_noise_uT", .type = OptionType::kFloat, .default_toml = "0.3",
     .meaning = "magnetometer white noise per sample, 1-sigma (uT); not in the datasheet, ~3 LSB",
     .min = 0.0, .max = 100.0},
    {.key = "mag_lsb_uT", .type = OptionType::kFloat, .default_toml = "0.0909",
     .meaning = "magnetometer quantisation step (uT); LSM303DLM at +-1.3 gauss: 1100 LSB/gauss "
                "(x, y)",
     .min = 0.0, .max = 10.0},
    {.key = "mag_range_uT", .type = OptionType::kFloat, .default_toml = "130.0",
     .meaning = "magnetometer full scale (+-uT); LSM303DLM +-1.3 gauss", .min = 1.0, .max = 10000.0},
    {.key = "mag_hard_iron_uT", .type = OptionType::kFloatArray, .default_toml = "[12.1, -8.4, 20.3]",
     .meaning = "the vehicle's hard-iron offset in the raw readings (uT): raw = soft_iron^-1 * "
                "field + offset, so calibration offset = this",
     .min = -500.0, .max = 500.0, .length = 3},
    {.key = "mag_soft_iron", .type = OptionType::kMatrix,
     .default_toml = "[[0.98, 0.01, 0.0], [0.01, 1.03, 0.0], [0.0, 0.0, 0.99]]",
     .meaning = "the calibration matrix S that undoes the vehicle's soft iron: calibrated = S * "
                "(raw - offset) recovers the true field",
     .min = -10.0, .max = 10.0, .length = 3},
    // --- GPS: LS20031 (Locosys LS20031 datasheet: < 3 m CEP, 0.1 m/s velocity)
    {.key = "gps_pos_noise_m", .type = OptionType::kFloat, .default_toml = "2.5",
     .meaning = "horizontal position error, 1-sigma per axis (m); LS20031 < 3 m CEP = 1.18 sigma",
     .min = 0.0, .max = 100.0},
    {.key = "gps_alt_noise_m", .type = OptionType::kFloat, .default_toml = "4.0",
     .meaning = "vertical position error, 1-sigma (m); ~1.5x the horizontal, as usual for GPS",
     .min = 0.0, .max = 100.0},
    {.key = "gps_pos_corr_time_s", .type = OptionType::kFloat, .default_toml = "5.0",
     .meaning = "correlation time of the position error (s); 0 = white from fix to fix",
     .min = 0.0, .max = 3600.0},
    {.key = "gps_vel_noise_m_s", .type = OptionType::kFloat, .default_toml = "0.1",
     .meaning = "velocity error, 1-sigma per axis (m/s); LS20031: 0.1 m/s", .min = 0.0, .max = 10.0},
    {.key = "gps_hdop", .type = OptionType::kFloat, .default_toml = "1.2",
     .meaning = "HDOP reported with each fix", .min = 0.5, .max = 50.0},
    {.key = "gps_satellites", .type = OptionType::kInteger, .default_toml = "8",
     .meaning = "satellites used, reported with each fix", .min = 0.0, .max = 66.0},
    {.key = "geoid_separation_m", .type = OptionType::kFloat, .default_toml = "27.0",
     .meaning = "ellipsoid height minus MSL height (m) for the GGA altitude; ~EGM96 at Quito",
     .min = -120.0, .max = 120.0},
    // --- vehicle choice; the keys below apply to the multirotor only, except the vibration_*
    // keys, rotor_hz_hover and gps_outages, which the robot uses too (robot_effects.hpp)
    {.key = "vehicle", .type = OptionType::kEnum, .default_toml = "\"robot\"",
     .meaning = "the simulated vehicle: \"robot\" (the seed's six-wheeled robot driving `course`) "
                "or \"multirotor\" (a quadcopter flying `flight`, plugins/sim/README.md)",
     .choices = "robot|multirotor"},
    {.key = "flight", .type = OptionType::kTableArray, .default_toml = kDefaultFlightToml,
     .meaning = "multirotor: the flight plan, segments {kind = takeoff|hover|yaw|leg|land, "
                "duration_s, height_m, yaw_deg, forward_m_s, right_m_s, climb_m, yaw_rate_deg_s}; "
                "not looped: after it the vehicle sits on the ground",
     .children = kFlightSegmentOptions, .n_children = std::size(kFlightSegmentOptions)},
    {.key = "drag_coefficient_1_s", .type = OptionType::kFloat, .default_toml = "0.3",
     .meaning = "multirotor: rotor drag k, body-horizontal specific force -k (v_b - R^T w) "
                "(1/s); small multirotors 0.1-0.5",
     .min = 0.0, .max = 5.0},
    {.key = "wind_ned_m_s", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "multirotor: mean wind (m/s, NED, the direction it blows TO)", .min = -30.0,
     .max = 30.0, .length = 3},
    {.key = "gust_sigma_m_s", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "multirotor: gust 1-sigma per NED axis (m/s), a second-order Gauss-Markov process",
     .min = 0.0, .max = 20.0, .length = 3},
    {.key = "gust_time_s", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "multirotor: correlation time of each of the gust's two lags (s)", .min = 0.05,
     .max = 3600.0},
    {.key = "wind_ground_layer_m", .type = OptionType::kFloat, .default_toml = "3.0",
     .meaning = "multirotor: the wind ramps in over this height above the take-off point (m): no "
                "wind on the ground, so lift-off is smooth; 0 = full wind down to the ground",
     .min = 0.0, .max = 100.0},
    {.key = "rotor_hz_hover", .type = OptionType::kFloat, .default_toml = "140.0",
     .meaning = "multirotor: rotor rotation frequency in hover (Hz), ~sqrt(thrust) elsewhere; "
                "8400 rpm, a 5-inch quad",
     .min = 1.0, .max = 1000.0},
    {.key = "vibration_accel_rms_m_s2", .type = OptionType::kFloatArray,
     .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "multirotor: rms of the rotor-frequency accelerometer vibration per body axis at "
                "hover (m/s^2), times the thrust ratio; soft-mounted small quads 1-3",
     .min = 0.0, .max = 100.0, .length = 3},
    {.key = "vibration_gyro_rms_deg_s", .type = OptionType::kFloatArray,
     .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "multirotor: rms of the rotor-frequency gyro vibration per body axis at hover "
                "(deg/s), times the thrust ratio; small quads 1-3 (0.02-0.05 rad/s)",
     .min = 0.0, .max = 100.0, .length = 3},
    {.key = "imu_lpf_hz", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "the IMU's own digital low-pass at the rotor tone: a second-order Butterworth's gain "
                "at this corner (Hz), as a chip's DLPF set below the output's Nyquist rate (insd's "
                "mpu9250 driver: 92 / 99 Hz at 200 Hz); 0 = the tone point-sampled (a DLPF set wide)",
     .min = 0.0, .max = 100000.0},
    {.key = "vibration_accel_noise_m_s2", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "multirotor: broadband accelerometer vibration, per-sample 1-sigma at hover (m/s^2)",
     .min = 0.0, .max = 100.0},
    {.key = "vibration_gyro_noise_deg_s", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "multirotor: broadband gyro vibration, per-sample 1-sigma at hover (deg/s)",
     .min = 0.0, .max = 100.0},
    {.key = "motor_field_uT", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "multirotor: the motor currents' field at the magnetometer at hover (uT, body "
                "FRD), times the thrust ratio; a few uT on a small quad",
     .min = -100.0, .max = 100.0, .length = 3},
    {.key = "gps_white_noise_m", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "multirotor: white horizontal position noise per fix and axis (m), on top of the "
                "Gauss-Markov part (gps_pos_noise_m, gps_pos_corr_time_s)",
     .min = 0.0, .max = 100.0},
    {.key = "gps_alt_white_noise_m", .type = OptionType::kFloat, .default_toml = "0.0",
     .meaning = "multirotor: white vertical position noise per fix (m)", .min = 0.0, .max = 100.0},
    // The barometer (baro_model.hpp); the defaults are BaroParams' (the recorded flights' barometer).
    {.key = "baro_rate_hz", .type = OptionType::kFloat, .default_toml = "50.0",
     .meaning = "multirotor: barometer rate (Hz, the nearest whole divisor of the IMU rate); 0 = "
                "no barometer (no baro0/ in a recording)",
     .min = 0.0, .max = 1000.0},
    {.key = "baro_noise_pa", .type = OptionType::kFloat, .default_toml = "1.5",
     .meaning = "multirotor: barometer white noise per sample (Pa); MS5611 at OSR 4096 ~1.2",
     .min = 0.0, .max = 1000.0},
    {.key = "baro_weather_sigma_pa_h", .type = OptionType::kFloat, .default_toml = "100.0",
     .meaning = "multirotor: 1-sigma of the weather's pressure trend (Pa/h; 100 = 1 hPa/h, a front "
                "passing), a Gauss-Markov rate of correlation time 1 h",
     .min = 0.0, .max = 10000.0},
    {.key = "baro_wash_coef", .type = OptionType::kFloatArray, .default_toml = "[-0.08, -0.08, 0.0]",
     .meaning = "multirotor: rotor wash static-pressure error per body axis, times 1/2 rho v_air^2 "
                "(- = the altitude reads high when flying fast); |coef| up to ~0.1",
     .min = -1.0, .max = 1.0, .length = 3},
    {.key = "baro_ground_pa", .type = OptionType::kFloat, .default_toml = "12.0",
     .meaning = "multirotor: ground effect on the ground at full thrust (Pa), decaying over 1 m of "
                "height: the altitude reads low at take-off and landing",
     .min = 0.0, .max = 1000.0},
    {.key = "gps_outages", .type = OptionType::kPairArray, .default_toml = "[]",
     .meaning = "multirotor: GNSS outages, [[start_s, end_s], ...] in simulated time: no fix is "
                "sent inside a window (the receiver's error process runs on)",
     .min = 0.0, .max = 1e7},
    // --- the robot only (robot_effects.hpp): its drive motors vibrate at ratio 1 from the
    // vibration_* keys above, and magnets beside its path
    {.key = "magnet_passes", .type = OptionType::kPairArray, .default_toml = "[]",
     .meaning = "robot: magnet passes, [[start_s, end_s], ...]: the field of a magnet beside the "
                "path rises and falls as sin^2 over each window, on top of the Earth's field",
     .min = 0.0, .max = 1e7},
    {.key = "magnet_field_ned_uT", .type = OptionType::kFloatArray, .default_toml = "[0.0, 0.0, 0.0]",
     .meaning = "robot: the magnets' field at the sensor in the middle of a pass (uT, NED)",
     .min = -1000.0, .max = 1000.0, .length = 3},
};

}  // namespace insd::sim
