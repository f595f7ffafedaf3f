// Complementary attitude filter: the fallback that is always safe.
//
// Gyro integration on the unit quaternion q_nb (body -> NED), corrected by two fixed-gain nudges
// applied on the world side so that each can only move what it observes:
//   - tilt: rotate about a horizontal axis until the measured specific force points up (NED -z);
//     the gain fades to zero when |f| departs from g or the body turns fast (dynamic acceleration);
//   - heading: rotate about NED down until the field's horizontal part points to magnetic north;
//     a rotation about the vertical cannot disturb roll or pitch. Skipped when the field's norm or
//     dip departs from the reference learned while it was undisturbed.
// Gyro bias: learnt slowly from both corrections (integral action) and quickly at rest.
// No matrix inversion, no covariance: every step is a bounded rotation, so it cannot diverge.
//
// VQF-style: Params (documented defaults), State (plain data, save/restore), update functions per
// sensor with their own sample time. No I/O, threads, TOML or logging; never allocates.
#pragma once

#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/attitude/rest_detector.hpp"

namespace insd::attitude {

struct ComplementaryParams {
  double gravity_m_s2 = 9.81;
  double tau_accel_s = 6.0;         // time constant of the tilt correction
  double tau_mag_s = 16.0;          // time constant of the heading correction
  double accel_fade_m_s2 = 0.7;     // tilt gain reaches zero when | |f| - g | grows to this
  double rate_fade_rad_s = 10.0;    // ... or when the turn rate grows to this
  double bias_tau_motion_s = 500.0; // integral action of the corrections on the gyro bias
  double bias_tau_rest_s = 1.0;     // bias follows the low-passed gyro this fast at rest
  double bias_max_rad_s = 0.09;     // ~5 deg/s: the bias estimate is clamped to this
  double mag_norm_tol = 0.05;       // relative departure of |B| from the reference that rejects
  double mag_dip_tol_rad = 0.05;    // departure of the dip angle (~3 deg) that rejects
  double mag_ref_tau_s = 30.0;      // how fast the reference follows an accepted field
  double mag_reject_max_s = 30.0;   // disturbed this long: the new field becomes the reference
  double declination_rad = 0.0;     // true heading = magnetic heading + declination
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
  double mag_ref_norm_uT = 0.0;
  double mag_ref_dip_rad = 0.0;
  bool mag_ref_valid = false;
  double mag_disturbed_s = 0.0;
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
  // Start over from a given attitude and bias (failover recovery).
  void reset_to(const Eigen::Quaterniond& q_nb, const Eigen::Vector3d& gyro_bias_rad_s);
  void reset();

 private:
  ComplementaryParams params_;
  ComplementaryState state_;
  RestDetector rest_;
};

}  // namespace insd::attitude
