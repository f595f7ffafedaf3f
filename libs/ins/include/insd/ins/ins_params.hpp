// Parameters of the INS/GNSS filter: a plain struct whose values come from the declared option
// table (ins_options.cpp, the one the runtime validates configs against): the defaults are written
// there once, and InsParams() is that table's defaults (with its "auto" motion models resolved for
// a ground vehicle, the car drives this core was built on; a configured estimator resolves them
// for its site's vehicle, load_ins_params).
//
// The defaults are one set for every vehicle insd targets, taken from sensor physics rather than
// tuned to a data set: noise densities of a consumer/industrial MEMS IMU (ADIS16405 class),
// uncalibrated MEMS bias magnitudes (a few deg/s, half a m/s^2) as the initial
// uncertainty, a civil single-frequency receiver (UERE ~5.5 m, VDOP ~2 HDOP, 0.05 m/s velocity,
// ~50 ms output delay).
#pragma once

#include <limits>
#include <string_view>

#include <Eigen/Core>

namespace insd::ins {

struct InsParams {
  static constexpr double kUnset = std::numeric_limits<double>::quiet_NaN();

  InsParams();  // the declared defaults (ins_options.cpp), auto models as for a ground vehicle

  // IMU noise (continuous white-noise densities) and bias behaviour.
  double gyro_noise_rad_s_sqrt_hz;
  double accel_noise_m_s2_sqrt_hz;
  double gyro_bias_walk_rad_s2_sqrt_hz;
  double accel_bias_walk_m_s3_sqrt_hz;
  // The gyro's scale-factor error, 1 sigma (a fraction): the attitude's variance grows by its
  // square per radian turned about each body axis (0: a calibrated gyro, no such term).
  double gyro_scale_sigma;
  // The accelerometer's scale-factor error, 1 sigma (fraction): the prior of the kAccelScale
  // states; 0 leaves them out (their covariance zero).
  double accel_scale_sigma;
  double gyro_bias_init_rad_s;
  double accel_bias_init_m_s2;
  // The same when the biases come from a state file an earlier run saved: what is left is the
  // sensor's turn-on to turn-on repeatability (a few tenths of a deg/s, a few mg for MEMS).
  double gyro_bias_warm_rad_s;
  double accel_bias_warm_m_s2;
  // The chip the four noise values above are the datasheet's of (a preset's name,
  // interfaces/insd/imu_noise_presets.hpp; static storage).
  std::string_view imu_model;
  // The vehicle's vibration on the IMU (a multirotor's rotors), as white-noise densities added
  // root-sum-square to the chip's in the prediction; 0 on other vehicles.
  double gyro_vibration_rad_s_sqrt_hz;
  double accel_vibration_m_s2_sqrt_hz;
  // Alignment.
  double align_static_s;
  double align_speed_m_s;
  double align_tilt_sigma_deg;
  double align_heading_sigma_deg;
  // Gravity averaged through vibration (gravity_averager.hpp): one block, the largest mean rate
  // and block-to-block shift of a steady mean. And the largest course sigma (GNSS velocity noise
  // over speed) a ground vehicle's heading may start from below align_speed_m_s.
  double align_gravity_window_s;
  double align_gravity_rate_deg_s;
  double align_gravity_shift_m_s2;
  double align_course_sigma_deg;
  // GNSS.
  double gnss_uere_m;
  double gnss_vdop_per_hdop;
  double gnss_vel_noise_m_s;
  double gnss_latency_s;
  Eigen::Vector3d lever_arm_m;  // antenna from the IMU, body FRD
  double gnss_gate_scale;
  int gnss_reset_after_rejections;
  double gnss_timeout_s;
  // The receiver's wandering position error (error_state.hpp kGnssError): a first-order
  // Gauss-Markov process per axis, horizontal sigma, vertical sigma x gnss_vdop_per_hdop. NaN: the
  // GNSS source's (SiteInfo), and where it says nothing, white (the states inert). tau 0: white.
  double gnss_error_tau_s;
  double gnss_error_sigma_m;
  // With the wander modelled, a fix's sigma is DOP x this (its white part), not DOP x gnss_uere_m.
  double gnss_white_uere_m;
  // The local position (local_position.hpp): the time constant of its pull towards the absolute
  // one in motion (minutes: relative motion stays the INS's, the drift stays bounded).
  double odom_pull_time_s;
  // Rest: zero-velocity and zero-angular-rate updates.
  bool zupt;
  double zupt_noise_m_s;
  double zaru_noise_rad_s;
  double rest_window_s;
  double rest_gyro_std_rad_s;
  double rest_accel_std_m_s2;
  double rest_accel_shift_m_s2;
  double rest_max_speed_m_s;
  // Non-holonomic constraint and course-as-heading: ground vehicles only (the adapter resolves the
  // options' "auto" from the vehicle kind).
  bool nhc;
  bool course_heading;
  double nhc_noise_m_s;           // sideways
  double nhc_vertical_noise_m_s;  // vertical (road slope changes, suspension)
  double nhc_rate_hz;
  // Rotor drag and wind: multirotors only (the adapter resolves the option's "auto" from the
  // vehicle kind; drag_fusion.hpp). Physics, not tuning: k of small multirotors is 0.1-0.5 1/s;
  // the wind walks at gust rates (gusts of 1-1.5 m/s over a few seconds); what the model misses
  // is a tenth of a m/s^2 class.
  bool drag;
  double drag_coeff_1_s;        // the coefficient's prior (or, with sigma 0, its value)
  double drag_coeff_sigma_1_s;  // its prior 1-sigma: learnt while GNSS holds the velocity
  double drag_coeff_walk_1_s2_sqrt_hz;
  double wind_init_m_s;          // 1-sigma of the unknown wind, per axis
  double wind_walk_m_s2_sqrt_hz;
  double drag_noise_m_s2;        // what the model misses, 1-sigma per axis
  double drag_rate_hz;          // updates per second (the accelerometer's window)
  double drag_min_height_m;      // above the last rest: no drag in ground effect / on the ground
  // Magnetometer heading.
  bool mag_heading;
  double mag_heading_noise_deg;
  double mag_norm_tolerance;
  double mag_dip_tolerance_deg;
  double mag_rate_hz;
  double declination_deg;  // NaN: from the site
  // The motor currents' field (motor_field_compensation.hpp): multirotors only (the adapter
  // resolves the option's "auto" from the vehicle kind). A few uT at hover on small quads.
  bool motor_field;
  double motor_field_prior_uT;         // 1-sigma of each coefficient before learning
  double motor_field_walk_uT_sqrt_s;   // its random walk
  // The gyro's z scale-factor error as a state (error_state.hpp kGyroScaleZ), its prior
  // gyro_scale_state_sigma: multirotors only (the adapter decides from the vehicle).
  bool gyro_scale_state;
  double gyro_scale_state_sigma;       // its prior (fraction)
  // Barometer (baro_updates.hpp): fused when a source sends BaroSample records. MS5611/BMP388
  // class: ~1.5 Pa (0.13 m) per sample; the averaged update's sigma covers turbulence and the
  // airframe's pressure field at low speed; the weather moves the offset ~1 hPa/h (8 m/h) at
  // most, as a random walk 0.02 m/sqrt(s) (1.2 m in an hour; GNSS re-ties it meanwhile).
  bool baro;
  double baro_noise_m;
  double baro_rate_hz;
  double baro_offset_walk_m_sqrt_s;
  // Rotor wash: a static-pressure error up to this fraction of the dynamic pressure (PX4's
  // EKF2_PCOEF_*: |coef| <= ~0.1); the update is de-weighted by it at the estimated speed.
  double baro_wash_coef;
  // The wash itself, learnt (baro_updates.hpp, error state kBaroWash): its coefficients' prior
  // 1-sigma (0: not modelled, only the de-weighting above).
  double baro_wash_sigma;
  // Ground effect: below baro_ground_effect_height_m above take-off the rotor wash trapped under
  // the vehicle raises the static pressure, and the height reads low by up to
  // baro_ground_effect_m: a reading up to that much low is taken as no news there (a dead zone).
  // At rest the barometer is not fused (the zero-velocity updates hold the height).
  double baro_ground_effect_height_m;
  double baro_ground_effect_m;
  int baro_reset_after_rejections;
  // Fixed navigation origin (NaN: the site's, else the first fix).
  double origin_lat_deg;
  double origin_lon_deg;
  double origin_alt_m;
};

}  // namespace insd::ins
