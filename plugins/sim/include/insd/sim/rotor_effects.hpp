// What the spinning rotors do to the multirotor's IMU and magnetometer, on top of the rigid-body
// readings of multirotor_truth.hpp. Both scale with the thrust ratio r = T / (m g) (1 in hover,
// 0 with the motors stopped).
//
// Vibration (accelerometer and gyro): an imbalance sinusoid at the rotor frequency
// f = f_hover sqrt(r) (thrust ~ rpm^2), of rms amplitude A r per axis, each axis at its own
// fixed phase, plus broadband noise of per-sample std B r. The sinusoid is sampled at the IMU
// instants, so a rotor frequency above the Nyquist rate aliases, as on a real MPU-9250 whose
// digital low-pass filter is set wide; `lpf_hz` models one set below it (insd's mpu9250 driver
// sets 92 / 99 Hz at 200 Hz): the sinusoid's amplitude times a second-order Butterworth's gain
// at the rotor frequency (the broadband part is per output sample, already in band). Small
// soft-mounted quads: 1-3 m/s^2 rms accel, 0.02-0.05 rad/s gyro.
// Motor field (magnetometer): the motor currents' field, a fixed body vector at hover, times r
// (current ~ thrust to first order), added to what the sensor reads.
#pragma once

#include <random>

#include <Eigen/Core>

namespace insd::sim {

struct RotorEffectParams {
  double rotor_hz_hover = 140.0;
  Eigen::Vector3d accel_sine_rms_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro_sine_rms_rad_s = Eigen::Vector3d::Zero();
  double accel_noise_m_s2 = 0.0;   // broadband, per sample at hover
  double gyro_noise_rad_s = 0.0;
  Eigen::Vector3d motor_field_uT = Eigen::Vector3d::Zero();  // body FRD, at hover thrust
  double lpf_hz = 0.0;  // the IMU's own low-pass corner at the rotor tone; 0: point-sampled
};

class RotorEffects {
 public:
  RotorEffects() = default;
  // Draws the per-axis phases from `rng`.
  RotorEffects(const RotorEffectParams& p, std::mt19937_64& rng);

  // Advances the rotor phase over dt_s at thrust ratio r, then returns the vibration of this IMU
  // sample (accelerometer m/s^2, gyro rad/s).
  void vibration(double thrust_ratio, double dt_s, std::mt19937_64& rng, Eigen::Vector3d& accel_m_s2,
                 Eigen::Vector3d& gyro_rad_s);
  Eigen::Vector3d motor_field_uT(double thrust_ratio) const { return thrust_ratio * p_.motor_field_uT; }
  double rotor_hz(double thrust_ratio) const;
  // The IMU low-pass's gain at f_hz (1 without one).
  double lpf_gain(double f_hz) const;

 private:
  RotorEffectParams p_{};
  double phase_rad_ = 0.0;
  Eigen::Vector3d accel_phase_rad_ = Eigen::Vector3d::Zero(), gyro_phase_rad_ = Eigen::Vector3d::Zero();
  std::normal_distribution<double> unit_{0.0, 1.0};
};

}  // namespace insd::sim
