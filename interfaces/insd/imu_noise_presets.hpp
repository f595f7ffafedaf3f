// The IMU's noise as a property of the configured chip: one preset per chip, from its datasheet,
// named as SiteInfo::imu_model names it (sources set it from their configured chips; the option
// imu_model of [estimator.ekf.ins] overrides it). Header-only beside site_info.hpp: the names are
// the contract's vocabulary, and sources (imu_i2c, imu_can, sim, replay) declare them as choices. The INS reads them in the order: an explicit noise option > the chip's
// preset > the declared default, which is the ADIS16405's row (the NaveGo data set's IMU, and the
// INS's defaults since it was written), so a data set that names no chip keeps its digits.
//
// Only the chip is here. What the vehicle adds (a multirotor's rotor vibration, tens of times the
// chip's own noise) is the vehicle's, kept apart: the options vibration_* (default from the
// vehicle) and the accelerometer scatter the drag window measures in flight.
//
// Units: white-noise densities (rad/s/sqrt(Hz), m/s^2/sqrt(Hz)) and bias random-walk densities
// (rad/s^2/sqrt(Hz) = rad/s/sqrt(s), m/s^3/sqrt(Hz)). The turn-on bias is not in the rows: how
// much of the datasheet's raw offset is left depends on the calibration a board does (the INS's
// gyro/accel_bias_init_* options), except where the chip trims itself (accel_bias_turn_on_m_s2_of).
// The simulator (sim's imu_model) takes its sensors' noise from the same rows, so what it
// simulates is what the INS assumes.
#pragma once

#include <array>
#include <numbers>
#include <optional>
#include <string_view>

namespace insd {

struct ImuNoisePreset {
  std::string_view name;  // as in configs, dataset.toml and SiteInfo::imu_model
  double gyro_noise_rad_s_sqrt_hz;
  double accel_noise_m_s2_sqrt_hz;
  double gyro_bias_walk_rad_s2_sqrt_hz;
  double accel_bias_walk_m_s3_sqrt_hz;
};

namespace imu_noise_detail {

inline constexpr double kDeg = std::numbers::pi / 180.0;  // rad per degree
inline constexpr double kG = 9.80665;                      // m/s^2 per g (datasheets' g)
inline constexpr double kMicroG = 1e-6 * kG;
inline constexpr double kMilliG = 1e-3 * kG;

// Where a consumer MEMS datasheet gives no in-run bias stability (InvenSense, Bosch, Analog
// Devices' ADXL345 do not), the bias random walk is that of its class, the value the simulator
// gives its own MEMS chips (sim_options.hpp: 0.002 deg/s/sqrt(s); 20-30 ug/sqrt(s)).
inline constexpr double kMemsGyroWalk = 0.002 * kDeg;
inline constexpr double kMemsAccelWalk = 30.0 * kMicroG;

inline constexpr std::array kPresets = {
    // Analog Devices ADIS16400/ADIS16405 datasheet rev. B, Table 1: angular random walk 2.0 deg/sqrt(h)
    // (5.8e-4 rad/s/sqrt(Hz)), velocity random walk 0.2 m/s/sqrt(h) (3.3e-3 m/s^2/sqrt(Hz)), initial
    // bias error +-3 deg/s and +-50 mg (1 sigma), in-run bias stability 0.007 deg/s and 0.2 mg (the
    // walks below keep a drift of that size over a couple of minutes). The values NaveGo simulated
    // its synthetic drive with, and the INS's defaults as they always were (same doubles).
    ImuNoisePreset{"adis16405", 6.0e-4, 3.3e-3, 1.0e-5, 1.0e-4},
    // InvenSense PS-MPU-9250A-01 rev 1.1, Tables 1-2: gyro rate noise spectral density
    // 0.01 deg/s/sqrt(Hz), ZRO initial tolerance +-5 deg/s; accelerometer noise power spectral density
    // 300 ug/sqrt(Hz), zero-g initial tolerance +-60 mg (x, y) / +-80 mg (z).
    ImuNoisePreset{"mpu9250", 0.01 * kDeg, 300.0 * kMicroG, kMemsGyroWalk, kMemsAccelWalk},
    // InvenSense PS-MPU-6000A-00 rev 3.4 (MPU-6050), sections 6.1-6.2: gyro rate noise spectral
    // density 0.005 deg/s/sqrt(Hz), ZRO initial tolerance +-20 deg/s; accelerometer noise power spectral
    // density 400 ug/sqrt(Hz), zero-g initial tolerance +-50 mg (x, y) / +-80 mg (z).
    ImuNoisePreset{"mpu6050", 0.005 * kDeg, 400.0 * kMicroG, kMemsGyroWalk, kMemsAccelWalk},
    // The seed paper's board: InvenSense PS-ITG-3200A-00 rev 1.4 (rate noise spectral density
    // 0.03 deg/s/sqrt(Hz), initial ZRO tolerance +-40 deg/s) and Analog Devices ADXL345 rev. E, Table 1
    // (0.75 LSB rms of 3.9 mg at 100 Hz: 290 ug/sqrt(Hz), as the simulator reads it; 0 g offset
    // +-40 mg x, y / +-80 mg z). The simulated robot's chips; bias walks as the simulator's
    // defaults (20 ug/sqrt(s) for the ADXL345).
    ImuNoisePreset{"itg3200-adxl345", 0.03 * kDeg, 290.0 * kMicroG, kMemsGyroWalk, 20.0 * kMicroG},
    // TDK InvenSense DS-000189 rev 1.3 (ICM-20948), Tables 1-2: gyro rate noise spectral density
    // 0.015 deg/s/sqrt(Hz), ZRO initial tolerance +-5 deg/s; accelerometer noise spectral density
    // 230 ug/sqrt(Hz), zero-g initial tolerance +-50 mg board level (+-25 mg component level).
    ImuNoisePreset{"icm20948", 0.015 * kDeg, 230.0 * kMicroG, kMemsGyroWalk, kMemsAccelWalk},
    // Bosch Sensortec BST-BMI088-DS001 rev 1.3, Tables 1-2: gyro rate noise density
    // 0.014 deg/s/sqrt(Hz), zero-rate offset +-1 deg/s; accelerometer output noise density
    // 175 ug/sqrt(Hz), zero-g offset +-20 mg.
    ImuNoisePreset{"bmi088", 0.014 * kDeg, 175.0 * kMicroG, kMemsGyroWalk, kMemsAccelWalk},
};

}  // namespace imu_noise_detail

// Every preset; the first, the ADIS16405's, is the declared default.
inline constexpr const auto& kImuNoisePresets = imu_noise_detail::kPresets;

// The names as an option's choices; a test keeps it equal to the table.
inline constexpr const char* kImuModelChoices = "adis16405|mpu9250|mpu6050|itg3200-adxl345|icm20948|bmi088";

// The preset named `name`, or nullopt.
constexpr std::optional<ImuNoisePreset> imu_noise_preset(std::string_view name) {
  for (const ImuNoisePreset& p : kImuNoisePresets)
    if (p.name == name) return p;
  return std::nullopt;
}

// The gyro's sensitivity (scale-factor) tolerance by chip, 1-sigma (the datasheet's, taken as
// 3 sigma); 0 = unknown (a calibrated IMU: no scale-factor term). Only the chip it was measured on
// (the seed scenarios): another chip's entry changes its flights' figures and must come with them.
// Read by the attitude EKF and the INS alike.
constexpr double gyro_scale_sigma_of(std::string_view imu_model) {
  if (imu_model == "itg3200-adxl345") return 0.02;  // ITG-3200: +-6 %
  return 0.0;
}

// The accelerometer's scale-factor error by chip, 1-sigma per axis (fraction); 0 = unknown (no
// scale-factor states: the INS's bias then absorbs s g in whatever attitude it learnt it). Only the
// chip it was measured on, as the gyro's: a board-calibrated ADXL345 (the seed scenarios: scale
// errors up to about 1 %, issue 18, as 2 sigma).
constexpr double accel_scale_sigma_of(std::string_view imu_model) {
  if (imu_model == "itg3200-adxl345") return 0.005;
  return 0.0;
}

// What is left of the accelerometer's turn-on bias on a board calibrated as the chip allows,
// 1-sigma per axis (m/s^2); 0 = unknown (the INS's declared accel_bias_init_m_s2 then). The
// ADXL345 trims its offset in its OFSX/OFSY/OFSZ registers at 15.6 mg/LSB (rev. E, "Offset
// calibration"): at most half an LSB is left, uniform, 15.6 mg / sqrt(12) = 4.5 mg = 0.044 m/s^2.
// The INS's prior matters at rest, where a tilt and the bias across gravity are one pair: a
// prior ten times the chip's lets the pair walk by degrees (plugins/sim/seed/README.md).
constexpr double accel_bias_turn_on_m_s2_of(std::string_view imu_model) {
  if (imu_model == "itg3200-adxl345") return 0.044;
  return 0.0;
}

// The declared default: the ADIS16405's preset.
constexpr const ImuNoisePreset& default_imu_noise_preset() { return kImuNoisePresets.front(); }

}  // namespace insd
