// position_model = "ins": strapdown INS on WGS-84 with a 15-state error-state EKF, aided by GNSS
// position and horizontal velocity, zero-velocity/zero-rate updates at rest, a non-holonomic
// constraint and a magnetometer heading. The core: plain values in (InsParams, InsSite,
// ins_inputs.hpp), InsState out; the runtime's records are adapted in ins_estimator.hpp.
//
// Life of an estimate:
//   1. Alignment. At rest for align_static_s: roll/pitch from the mean specific force, heading
//      from the magnetometer (else pending until the GNSS course is usable). Moving from the
//      start: once GNSS speed exceeds align_speed_m_s, heading = course and roll/pitch from the
//      specific force with the GNSS-derived acceleration removed (in_motion_alignment.hpp).
//   2. Before the first fix: attitude (and velocity at rest) only; position flagged unknown.
//   3. With fixes: full navigation; WGS-84 and NED from the origin (the first fix, or the site's /
//      option's fixed origin).
//   4. GNSS lost: dead reckoning with growing covariance.
// Everything after configure() is allocation-free (fixed-size Eigen), for the real-time thread.
//
// Where things go: a new aiding source is a measurement model file beside gnss_updates.hpp and
// an on_<source>() here; a new state entry (an offset, a wind) is a field of InsState.
#pragma once

#include <cstdint>
#include <limits>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "insd/ins/alignment.hpp"
#include "insd/ins/error_state_filter.hpp"
#include "insd/ins/gravity_averager.hpp"
#include "insd/ins/ins_inputs.hpp"
#include "insd/ins/ins_params.hpp"
#include "insd/ins/ins_state.hpp"
#include "insd/ins/local_position.hpp"
#include "insd/ins/motor_field_compensation.hpp"
#include "insd/ins/rest_config.hpp"
#include "insd/ins/stationary_alignment.hpp"
#include "insd/navmath/wgs84.hpp"

namespace insd::ins {

class InsFilter {
  static constexpr double kUnknownSigma = std::numeric_limits<double>::quiet_NaN();

 public:
  void configure(const InsParams& params, const InsSite& site);

  // One IMU sample (FRD body). False when it cannot be used (not finite, out of order).
  bool on_imu(std::int64_t t_ns, const Eigen::Vector3d& gyro_rad_s,
              const Eigen::Vector3d& accel_m_s2);
  // One magnetometer sample (FRD body). False when it cannot be used (not finite, zero).
  bool on_mag(std::int64_t t_ns, const Eigen::Vector3d& mag_uT);
  // One GNSS fix. False when it has no usable position (and was ignored).
  bool on_gnss(const GnssInput& fix);
  // One barometer sample: static pressure (Pa) and the sensor's temperature (degC, NaN if
  // unknown). False when it cannot be used (not finite, not positive).
  bool on_baro(std::int64_t t_ns, double pressure_pa, double temperature_c);
  // Start again from another estimator's estimate (failover), keeping the IMU's timing.
  void reinitialise(const InsHandover& from);

  // Start from biases learnt in an earlier run (state persistence), before the first sample; the
  // alignment then gives them the warm (repeatability) sigmas instead of the cold ones.
  void warm_start_biases(const Eigen::Vector3d& gyro_rad_s, const Eigen::Vector3d& accel_m_s2) {
    state_.kf.x.gyro_bias_rad_s = gyro_rad_s;
    state_.kf.x.accel_bias_m_s2 = accel_m_s2;
    state_.biases_warm = true;
  }

  // The attitude to publish: the filter's once aligned, before that the accelerometer's current
  // leveling (heading zero).
  Eigen::Quaterniond attitude() const;
  bool velocity_known() const {
    return state_.aligned && state_.heading_known && (state_.position_known || state_.at_rest);
  }
  // No accepted fix for longer than gnss_timeout_s.
  bool dead_reckoning() const;
  // Height above the take-off point (m, up) in the barometer's frame and its variance; false
  // without a barometer (or before its offset has started).
  bool height_above_takeoff(double& h_m, double& var_m2) const;

  // How the filter aligned, or what it still waits for (the records' AlignmentWait, as flags).
  struct AlignmentStatus {
    AlignedBy by = AlignedBy::kNone;  // kNone until attitude and heading are both known
    bool wait_gnss = false;     // no position yet (no usable fix)
    bool wait_heading = false;  // no heading source: no usable magnetometer, too slow for a course
    bool wait_gravity = false;  // neither a clean rest nor a steady mean specific force yet
    bool wait_speed = false;    // moving, but too slow for the in-motion alignment
  };
  AlignmentStatus alignment_status() const;
  // The local position (local_position.hpp): NED from its start point, continuous across resets.
  const LocalPosition& local_position() const { return odom_; }
  // The motor currents' field (multirotor): what has been learnt, and a magnetometer sample
  // (FRD body, uT) without it at the current thrust, for the other cores beside this one.
  const MotorFieldCompensation& motor_field() const { return motor_field_; }
  Eigen::Vector3d without_motor_field(const Eigen::Vector3d& mag_uT) const {
    return params_.motor_field ? motor_field_.compensate(mag_uT, state_.kf.x.motor_field_uT) : mag_uT;
  }

  const InsState& state() const { return state_; }
  const InsParams& params() const { return params_; }

 private:
  void reset_state();
  // heading_sigma_rad: the heading's own 1-sigma where its source knows it (NaN: the configured
  // align_heading_sigma_deg); tilt_sigma_rad likewise for roll and pitch (never below the option).
  void align(const Eigen::Quaterniond& q_nb, bool heading_known, AlignedBy by,
             double heading_sigma_rad = kUnknownSigma, double tilt_sigma_rad = 0.0);
  // At rest for align_static_s: level from gravity, heading from the magnetometer
  // (stationary_alignment.hpp). False while not at rest long enough.
  bool try_stationary_alignment(std::int64_t t_ns);
  // Not at a clean rest, but the mean specific force is steady through vibration
  // (gravity_averager.hpp): level from it, heading from the magnetometer where usable.
  void try_gravity_alignment(std::int64_t t_ns);
  MagHeading mag_heading(const Eigen::Vector3d& mag_mean_b, const RollPitch& level,
                         double tilt_sigma_rad, double turned_rad) const;
  void initialise_covariance();
  // by: what gave the heading (kNone: whatever levelled the attitude, e.g. a magnetometer later).
  void note_aligned(AlignedBy by);
  // A ground vehicle's heading from its GNSS course: at align_speed_m_s as before, below it from
  // course_min_speed_m_s() with the sigma the speed allows.
  void try_course_heading(const Eigen::Vector2d& v_ne_m_s);
  double course_min_speed_m_s() const;
  // A GNSS speed (last_gnss_speed_m_s) from a fix of the last kKnownRecentGnss_s, at t_ns.
  bool gnss_speed_recent(std::int64_t t_ns) const;
  void set_heading(double yaw_rad, double sigma_rad = kUnknownSigma, AlignedBy by = AlignedBy::kNone);
  void apply_rest_updates();
  void apply_nhc();
  // Rotor drag (multirotor): the accelerometer's window, fused every 1/drag_rate_hz in the air.
  void apply_drag(std::int64_t t_ns, const Eigen::Vector3d& accel_m_s2);
  bool airborne() const;
  // Off a rest but not yet clear of the ground (or before any rest): the thrust proxy cannot tell
  // whether the motors turn, so the magnetometer is not fused (motor_field only).
  bool motor_field_unknowable() const;
  // 1-sigma of the field the motors may add to the reading now (uT): the thrust ratio times the
  // motor-field states' largest sigma (their prior until learnt in flight); 0 at rest or without
  // the motor-field model. A first heading carries it (mag_heading_of's unknown_field_uT).
  double unknown_motor_field_uT() const;
  // drag_min_height_m or more above the height of the last rest, or before a rest with a
  // position, above the barometer's take-off point (false when neither is known).
  bool above_last_rest() const;
  // 1-sigma position noise of a fix: horizontal from its HDOP, vertical from its VDOP (HDOP
  // times gnss_vdop_per_hdop when the receiver gives none), both times gnss_uere_m.
  struct FixSigmas {
    double h_m = 0.0, v_m = 0.0;
  };
  FixSigmas fix_sigmas(const GnssInput& fix) const;
  // The altitude a fix gives: above the ellipsoid, else above mean sea level with the unknown
  // geoid separation as a variance of its own. That error is the same for every fix of a site,
  // so averaging fixes never reduces it: it is added once, after the average.
  struct FixAltitude {
    bool known = false;  // a 3-D fix with an altitude
    double alt_m = 0.0;
    double geoid_var_m2 = 0.0;
  };
  static FixAltitude fix_altitude(const GnssInput& fix);
  // The antenna's position in a fix; without an altitude, the current estimate's.
  navmath::wgs84::Geodetic antenna_of(const GnssInput& fix, const FixAltitude& alt) const;
  void initialise_position(const GnssInput& fix);
  void set_position(const navmath::wgs84::Geodetic& antenna, double var_h_m2, double var_v_m2);
  // How long before the newest IMU sample the fix describes the antenna: the IMU's lead plus the
  // receiver's output delay (the fix's latency_ns, else gnss_latency_s), within [0, 1] s.
  double fix_lag_s(const GnssInput& fix) const;
  bool try_in_motion_alignment(const GnssInput& fix, const Eigen::Vector2d& v_ne);
  // The rejection policy: the health flag from both verdicts, a reset to the fix after a run of
  // rejected positions (gnss_rejection_policy.hpp).
  void apply_gnss_verdicts(const GnssInput& fix, bool has_vel, const Eigen::Vector2d& v_ne,
                           bool position_accepted, bool velocity_accepted);
  void check_numerics();
  // The acceleration over ground (NED) a GNSS fix's latency is bridged with.
  Eigen::Vector3d lag_bridging_accel_n() const;
  void step_local_position(double dt_s);
  // Takes the rest reference from a raw magnetometer sample (at rest) and returns the sample
  // without the motors' field (the thrust proxy is on_imu's).
  Eigen::Vector3d remove_motor_field(const Eigen::Vector3d& mag_uT);
  // Starts the offset state from a barometric height now (the first start also sets the
  // height above take-off's zero).
  void start_baro_offset(double h_now_m, double var_m2);

  // Configured: survives a reset.
  InsParams params_{};
  InsSite site_{};
  ProcessNoise q_{};
  double declination_rad_ = 0.0;
  navmath::RestConfig rest_config_{};
  GravityAverager::Thresholds gravity_thresholds_{};

  // The height above take-off's frame: its zero and the day's temperature offset, both from the
  // barometer (pressure altitudes), so they survive a reset: after a failover the height above
  // take-off carries on in the same frame.
  struct TakeoffFrame {
    bool zero_set = false;
    double zero_m = 0.0;       // barometric height of the take-off point
    double zero_var_m2 = 0.0;
    std::int64_t t_zero_ns = 0;
    double zero_sum_m = 0.0;  // at rest before the first take-off, the zero is the readings' mean
    int zero_blocks = 0;
    bool flown = false;       // not at rest since the zero was set
    bool temperature_set = false;
    double temperature_offset_k = 0.0;
  };
  TakeoffFrame takeoff_{};
  // Not filter state either: the local position goes on through a reset or a failover.
  LocalPosition odom_{};

  // The motor field is the vehicle's, not the estimate's: it survives a reset and a failover.
  MotorFieldCompensation motor_field_{};

  InsState state_{};
};

}  // namespace insd::ins
