// Complementary attitude filter: the fallback that is always safe.
//
// Gyro integration on the unit quaternion q_nb (body -> NED), corrected by two nudges applied on
// the world side so that each can only move what it observes; each nudge's time constant shrinks
// (bounded) as the gyro's drift bound since the last correction (bias class, scale error x turn)
// outgrows what the aiding sensor resolves:
//   - tilt: rotate about a horizontal axis until the measured specific force points up (NED -z);
//     the gain fades to zero when |f| departs from g or the body turns fast (dynamic acceleration);
//   - heading: rotate about NED down until the field's horizontal part points to magnetic north;
//     a rotation about the vertical cannot disturb roll or pitch. Skipped when the field's norm or
//     dip departs from the reference learned while it was undisturbed (MagGate), or its heading
//     departs from the gyro's by more than the gyro can have drifted; for at most
//     mag_reject_max_s, then re-acquired gently.
// Gyro bias: learnt from both corrections (integral action, critically damped) when the sample
// is trusted, and quickly at rest.
// Handed over at a failover (reset_to): the given heading and bias, its own learnt field
// reference kept; on a multirotor whose field the motors disturb, their body vector is learnt
// from the next samples against that heading and removed in proportion to the thrust
// (handover_motor_field.hpp), so the field holds the handed heading.
// No matrix inversion, no covariance: every step is a bounded rotation, so it cannot diverge.
//
// VQF-style: Params (documented defaults), State (plain data, save/restore), update functions per
// sensor with their own sample time. No I/O, threads, TOML or logging; never allocates.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/attitude/handover_motor_field.hpp"
#include "insd/attitude/mag_gate.hpp"
#include "insd/attitude/rest_params.hpp"

namespace insd::attitude {

// Every default comes from the sensor physics of a consumer MEMS IMU + magnetometer (BMI160 /
// ICM-20948 / LSM303 class: gyro turn-on bias up to ~2 deg/s per axis, scale error up to 3 %,
// field noise ~0.3 uT on a 15-25 uT horizontal field), not from a data set (issue 16).
struct ComplementaryParams {
  double gravity_m_s2 = 9.81;
  double tau_accel_s = 6.0;         // time constant of the tilt correction (gyro drift bound 0)
  double tau_mag_s = 16.0;          // time constant of the heading correction (same)
  double accel_fade_m_s2 = 0.7;     // tilt gain reaches zero when | |f| - g | grows to this
  double rate_fade_rad_s = 10.0;    // ... or when the turn rate grows to this
  // Integral (bias) action of each correction: a PI loop s^2 + s/tau + 1/(tau Ti) is critically
  // damped at Ti = 4 tau; Ti = 4 tau_accel = 24 s learns a consumer bias in about a minute of
  // motion (the old 500 s left a 2 deg/s bias as a 12 deg tilt error, bias x tau_accel). The
  // heading loop shares it (damping 0.6 with tau_mag). Driven only by trusted samples.
  double bias_tau_motion_s = 24.0;
  double bias_tau_rest_s = 1.0;     // bias follows the low-passed gyro this fast at rest
  double bias_max_rad_s = 0.09;     // ~5 deg/s: twice a consumer gyro's turn-on bias class
  // Magnetometer: the norm/dip gate (shared MagGate; its own adoption of a new field is off:
  // reject_max_s below decides) plus a heading-consistency test against the gyro.
  MagGateParams mag{.norm_tol = 0.05, .dip_tol_rad = 0.05, .ref_tau_s = 30.0,
                    .reject_max_s = std::numeric_limits<double>::infinity()};
  // A sample whose heading departs from the gyro-propagated one by more than this plus what the
  // gyro may have drifted since the field was last used is a disturbance (a magnet in the room
  // keeps norm and dip but turns the horizontal field). 10 deg: field noise (~1 deg) plus the
  // heading a tilt transient of ~3 deg makes through tan(dip) at a 65 deg dip.
  double mag_heading_tol_rad = 0.1745;
  // How fast the gyro heading may drift while the field is not used: the residual bias once learnt
  // (0.2 deg/s) plus the scale error class (3 %) times the turn rate about the vertical.
  double gyro_drift_rad_s = 0.0035;
  double gyro_scale_tol = 0.03;
  // What each aiding sensor resolves: the tilt seen by the accelerometer through the dynamic
  // acceleration the fade lets through (~0.2 m/s^2 / g = 1 deg), the heading by the magnetometer
  // (0.3 uT noise on a 20 uT horizontal field plus tilt coupling: ~2 deg). When the gyro's drift
  // bound exceeds it, the correction speeds up by 1 + bound / resolution: the gain follows the
  // ratio of the two uncertainties, as a Kalman gain would.
  double accel_tilt_resolution_rad = 0.0175;
  double mag_heading_resolution_rad = 0.035;
  // The boost stops at 12: tilt never faster than tau_accel / 12 = 0.5 s, heading than 1.3 s,
  // both longer than a tap or a shock (0.1-0.3 s) the fade may miss.
  double gain_boost_max = 12.0;
  // Low-pass of the specific force in NED against which the accelerometer's activity (dynamic
  // acceleration) is measured: a vehicle's accelerations change within a fraction of a second.
  double accel_activity_tau_s = 0.2;
  // Unused this long (disturbed or inconsistent): the field is taken as the new normal (moved to
  // another room, a magnet fixed to the body); the reference is re-learnt and the heading pulled
  // in at a gain reduced by mag_reacquire_factor, with no bias action, so it does not jerk.
  double mag_reject_max_s = 60.0;   // VQF's magMaxRejectionTime
  double mag_reacquire_factor = 2.0;
  double declination_rad = 0.0;     // true heading = magnetic heading + declination
  // A multirotor's motor field, learnt at a handover against the handed heading (off unless the
  // plugin's site says multirotor).
  HandoverMotorFieldParams motor_field{};
  RestParams rest{};
};

// Health bits of the last updates (mapped onto NavState HealthFlags by the plugin).
struct ComplementaryHealth {
  bool initialising = true;       // no accelerometer sample yet
  bool heading_initialised = false;
  bool accel_rejected = false;    // tilt gain was zero
  bool accel_down_weighted = false;
  bool mag_rejected = false;
  bool mag_disturbed = false;
  bool at_rest = false;
  double accel_weight = 0.0;      // 0..1, the fade applied to the tilt gain
  double mag_norm_ratio = 0.0;    // |B| / reference (1 = undisturbed)
};

struct ComplementaryState {
  Eigen::Quaterniond q_nb = Eigen::Quaterniond::Identity();
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d rate_rad_s = Eigen::Vector3d::Zero();  // bias-corrected, last gyro sample
  MagGateState mag_gate{};
  double mag_unused_s = 0.0;          // since the field last corrected heading
  double heading_drift_bound_rad = 0.0;  // what the gyro heading may have drifted since then
  double tilt_drift_bound_rad = 0.0;     // what the gyro tilt may have drifted (not yet corrected)
  Eigen::Vector3d accel_lp_n_m_s2 = Eigen::Vector3d::Zero();  // low-passed specific force, NED
  bool accel_lp_n_valid = false;
  bool mag_reacquiring = false;
  HandoverMotorField motor_field{};
  RestState rest{};
  ComplementaryHealth health{};
};

class ComplementaryFilter {
 public:
  explicit ComplementaryFilter(const ComplementaryParams& params = {});

  // One IMU sample: rest test, gyro propagation over dt_s, then the tilt correction.
  void update_imu(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2, double dt_s);
  void update_gyro(const Eigen::Vector3d& gyro_rad_s, double dt_s);
  void update_accel(const Eigen::Vector3d& accel_m_s2, double dt_s);
  void update_mag(const Eigen::Vector3d& mag_uT, double dt_s);

  const Eigen::Quaterniond& q_nb() const { return state_.q_nb; }
  const ComplementaryState& state() const { return state_; }
  const ComplementaryParams& params() const { return params_; }
  void set_state(const ComplementaryState& s);
  // Start over from a given attitude and bias (failover recovery). The learnt Earth-field
  // reference is kept, and a multirotor's motor field is learnt from the next samples.
  void reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s);
  void reset();

 private:
  // While the motors' field is being learnt after a handover the sample is used for that only.
  bool learning_motor_field(const Eigen::Vector3d& mag_uT, double dt_s);

  ComplementaryParams params_;
  ComplementaryState state_;
  navmath::RestDetector rest_;
  MagGate gate_;
};

}  // namespace insd::attitude
