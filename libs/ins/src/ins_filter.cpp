#include "insd/ins/ins_filter.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "insd/ins/alignment.hpp"
#include "insd/ins/baro_updates.hpp"
#include "insd/ins/drag_fusion.hpp"
#include "insd/ins/gnss_updates.hpp"
#include "insd/ins/in_motion_alignment.hpp"
#include "insd/ins/observations.hpp"
#include "insd/ins/stationary_alignment.hpp"
#include "insd/navmath/angles.hpp"
#include "insd/navmath/rotation.hpp"

namespace insd::ins {

namespace wgs84 = navmath::wgs84;
using Eigen::Matrix2d;
using Eigen::Matrix3d;
using Eigen::Vector2d;
using Eigen::Vector3d;

namespace {

constexpr double kNsToS = 1e-9;
constexpr double kMaxImuGap_s = 0.5;      // a longer gap is a restart of the stream, not a step
constexpr double kKnownRecentGnss_s = 1.5;
constexpr double kRestEntrySpeed_m_s = 0.05;  // well below any motion a rest could be mistaken in
// A turn in place is as quiet as rest and has no speed: rest also needs the mean rate, less the
// bias and the Earth's rate, below this (2 deg/s, well above a learnt bias's residual), or the
// zero-rate update learns the turn as gyro bias (the attitude cores' rest test has the same).
constexpr double kRestMaxRate_rad_s = 0.035;
constexpr double kMinDragCoeff_1_s = 0.01;
constexpr double kLearnDragSpeed_m_s = 2.0;  // over ground: k is learnt in motion only
constexpr double kDragGateScale = 10.0;      // drag_fusion.hpp: the outage's only witness
constexpr double kMotorsHeardRestStds = 3.0;  // InsState::motors_heard
// A heading this uncertain is too far for the drag's linearisation, and held out of GNSS updates
// that see no acceleration (InsFilter::apply_drag, on_gnss).
constexpr double kMaxHeadingSigma_rad = 10.0 * std::numbers::pi / 180.0;
constexpr double kGnssAccelTau_s = 1.0;
constexpr double kHeadingObservableAccel_m_s2 = 0.8;
constexpr double kHoverSpeed_m_s = 1.0;
// The scale-factor error acts on turns, not on vibration: a drive motor's 37 Hz swing is cut
// 20-fold by a 0.1 s low-pass, a turn of a second or more passes.
constexpr double kTurnRateTau_s = 0.1;
constexpr double kThrustTau_s = 0.1;          // the thrust ratio's low-pass (rotor vibration out)
// How long a heading error times a tilt error keeps its sign (ProcessNoise::heading_tilt_tau_s):
// the tilt error's correlation time under GNSS velocity, a few seconds. Chosen on the in-air
// starts of tests/ins/motor_field_test.cpp (1 / 2 / 4 / 8 s: heading RMSE 2.30 / 1.25 / 1.61 /
// 2.19 deg over six starts, with the barometer); through the service on 27 multirotor flights it
// moved attitude 1.495 -> 1.465 deg, positions and outage ends within 0.03 m (issue 17's note).
constexpr double kHeadingTiltTau_s = 2.0;

bool finite3(const Vector3d& v) { return v.allFinite(); }

bool has_vertical_velocity(const GnssInput& f) {
  return f.has_vel_down && std::isfinite(f.vel_down_m_s);
}

std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(1e9 / rate_hz); }

}  // namespace

void InsFilter::configure(const InsParams& params, const InsSite& site) {
  params_ = params;
  site_ = site;
  // The chip's noise and the vehicle's vibration, independent: root-sum-square.
  q_.gyro_rad_s_sqrt_hz = std::hypot(params_.gyro_noise_rad_s_sqrt_hz, params_.gyro_vibration_rad_s_sqrt_hz);
  q_.accel_m_s2_sqrt_hz = std::hypot(params_.accel_noise_m_s2_sqrt_hz, params_.accel_vibration_m_s2_sqrt_hz);
  q_.gyro_bias_rad_s2_sqrt_hz = params_.gyro_bias_walk_rad_s2_sqrt_hz;
  q_.accel_bias_m_s3_sqrt_hz = params_.accel_bias_walk_m_s3_sqrt_hz;
  q_.gyro_scale_sigma = params_.gyro_scale_sigma;
  q_.baro_offset_m_sqrt_s = params_.baro_offset_walk_m_sqrt_s;
  q_.heading_tilt_tau_s = kHeadingTiltTau_s;
  takeoff_ = TakeoffFrame{};
  odom_ = LocalPosition(params_.odom_pull_time_s, q_.gyro_rad_s_sqrt_hz);
  // The receiver's wander: the option, else the GNSS source's; unknown or zero = white (inert).
  if (!std::isfinite(params_.gnss_error_tau_s)) params_.gnss_error_tau_s = site.gnss_error_tau_s;
  if (!std::isfinite(params_.gnss_error_sigma_m)) params_.gnss_error_sigma_m = site.gnss_error_sigma_m;
  if (gnss_error_modelled(params_)) {
    q_.gnss_error_tau_s = params_.gnss_error_tau_s;
    q_.gnss_error_sigma_h_m = params_.gnss_error_sigma_m;
    q_.gnss_error_sigma_v_m = params_.gnss_error_sigma_m * params_.gnss_vdop_per_hdop;
  }
  // Without drag fusion the wind and drag states keep zero covariance: inert.
  q_.wind_m_s2_sqrt_hz = params_.drag ? params_.wind_walk_m_s2_sqrt_hz : 0.0;
  q_.drag_coeff_1_s2_sqrt_hz =
      params_.drag && params_.drag_coeff_sigma_1_s > 0.0 ? params_.drag_coeff_walk_1_s2_sqrt_hz : 0.0;
  // Declination: the option, else the site's, else the reference field's own, else none.
  if (std::isfinite(params_.declination_deg)) {
    declination_rad_ = navmath::deg_to_rad(params_.declination_deg);
  } else if (std::isfinite(site.declination_rad)) {
    declination_rad_ = site.declination_rad;
  } else if (finite3(site.field_ned_uT)) {
    declination_rad_ = std::atan2(site.field_ned_uT.y(), site.field_ned_uT.x());
  } else {
    declination_rad_ = 0.0;
  }
  // Without the motor-field model its states keep zero covariance: inert.
  q_.motor_field_uT_sqrt_s = params_.motor_field ? params_.motor_field_walk_uT_sqrt_s : 0.0;
  motor_field_.configure(kThrustTau_s);
  motor_field_.set_site_reference(site.field_ned_uT);
  rest_config_ = ins_rest_config(params_.rest_window_s, params_.rest_gyro_std_rad_s,
                                 params_.rest_accel_std_m_s2, params_.rest_accel_shift_m_s2);
  gravity_thresholds_.window_s = params_.align_gravity_window_s;
  gravity_thresholds_.max_rate_rad_s = navmath::deg_to_rad(params_.align_gravity_rate_deg_s);
  gravity_thresholds_.max_shift_m_s2 = params_.align_gravity_shift_m_s2;
  // A steady block's norm may differ from gravity's by the accelerometer's turn-on bias along the
  // gravity axis too, which nothing has learnt before alignment (3 sigma of its prior): an
  // MPU-9250's z offset is +-80 mg raw, and a 45 mg one kept a multirotor taken off a second after
  // power-up from aligning until it landed, 130 s later. A vertical acceleration, which that
  // widening also lets through, does not tilt a level block; a horizontal one raises the norm by
  // only a^2 / 2g and is the rate and shift tests' to refuse.
  gravity_thresholds_.max_norm_error_m_s2 =
      GravityAverager::Thresholds{}.max_norm_error_m_s2 + 3.0 * params_.accel_bias_init_m_s2;
  reset_state();
}

void InsFilter::reset_state() {
  state_ = InsState{};
  state_.rest.configure(rest_config_);
  // A fixed origin (the option's, else the site's) is configured: it survives the reset.
  const double olat = std::isfinite(params_.origin_lat_deg) ? params_.origin_lat_deg
                                                            : site_.origin_lat_deg;
  const double olon = std::isfinite(params_.origin_lon_deg) ? params_.origin_lon_deg
                                                            : site_.origin_lon_deg;
  const double oalt = std::isfinite(params_.origin_alt_m) ? params_.origin_alt_m
                                                          : site_.origin_alt_m;
  if (std::isfinite(olat) && std::isfinite(olon)) {
    state_.origin = {navmath::deg_to_rad(olat), navmath::deg_to_rad(olon),
                     std::isfinite(oalt) ? oalt : 0.0};
    state_.origin_set = true;
    // Until a fix says otherwise, gravity and Earth rate are evaluated at the origin.
    state_.kf.x.nav.lat_rad = state_.origin.lat_rad;
    state_.kf.x.nav.lon_rad = state_.origin.lon_rad;
    state_.kf.x.nav.alt_m = state_.origin.alt_m;
  }
  state_.kf.x.drag_coeff_1_s = params_.drag_coeff_1_s;
  state_.gravity.configure(gravity_thresholds_, earth_terms(state_.kf.x.nav).g_n.z());
}

void InsFilter::initialise_covariance() {
  StateMat& p = state_.kf.p;
  p.setZero();
  const double tilt = navmath::deg_to_rad(params_.align_tilt_sigma_deg);
  const double head = state_.heading_known ? navmath::deg_to_rad(params_.align_heading_sigma_deg)
                                     : navmath::deg_to_rad(params_.align_heading_sigma_deg) * 4.0;
  p(kAtt + 0, kAtt + 0) = p(kAtt + 1, kAtt + 1) = tilt * tilt;
  p(kAtt + 2, kAtt + 2) = head * head;
  // Leveling reads gravity through the accelerometer, bias included, so the tilt it gives is off
  // by the horizontal bias over g: dtheta_N = b_E / g, dtheta_E = -b_N / g (b in NED). Tilt and
  // accelerometer bias therefore start correlated, and whatever is learnt of one corrects the other;
  // align_tilt_sigma_deg is the leveling's error beyond that (noise, GNSS-derived acceleration).
  const bool warm = state_.biases_warm;
  const double ba0 = warm ? params_.accel_bias_warm_m_s2 : params_.accel_bias_init_m_s2;
  const double bg0 = warm ? params_.gyro_bias_warm_rad_s : params_.gyro_bias_init_rad_s;
  const double g = earth_terms(state_.kf.x.nav).g_n.z();
  const Matrix3d r_nb = state_.kf.x.nav.q_nb.toRotationMatrix();
  Matrix3d tilt_per_bias = Matrix3d::Zero();
  tilt_per_bias.row(0) = r_nb.row(1) / g;
  tilt_per_bias.row(1) = -r_nb.row(0) / g;
  p.block<3, 3>(kAtt, kAtt) += (ba0 * ba0) * tilt_per_bias * tilt_per_bias.transpose();
  p.block<3, 3>(kAtt, kAccelBias) = (ba0 * ba0) * tilt_per_bias;
  p.block<3, 3>(kAccelBias, kAtt) = (ba0 * ba0) * tilt_per_bias.transpose();
  const double sv = state_.at_rest ? 0.1 : 2.0 * params_.gnss_vel_noise_m_s + 0.5;
  for (int i = 0; i < 3; ++i) {
    p(kVel + i, kVel + i) = sv * sv;
    p(kPos + i, kPos + i) = 100.0;  // replaced by the first fix's own variance
    p(kGyroBias + i, kGyroBias + i) = bg0 * bg0;
    p(kAccelBias + i, kAccelBias + i) = ba0 * ba0;
  }
  if (params_.drag) {
    // The wind is unknown, the drag coefficient known to its prior.
    p(kWind, kWind) = p(kWind + 1, kWind + 1) = params_.wind_init_m_s * params_.wind_init_m_s;
    p(kDragCoeff, kDragCoeff) = params_.drag_coeff_sigma_1_s * params_.drag_coeff_sigma_1_s;
  }
  if (params_.motor_field) {
    for (int i = 0; i < 3; ++i) p(kMotorField + i, kMotorField + i) = params_.motor_field_prior_uT * params_.motor_field_prior_uT;
  }
  for (int i = 0; i < 3; ++i) p(kAccelScale + i, kAccelScale + i) = params_.accel_scale_sigma * params_.accel_scale_sigma;
  if (params_.gyro_scale_state) p(kGyroScaleZ, kGyroScaleZ) = params_.gyro_scale_state_sigma * params_.gyro_scale_state_sigma;
  initialise_gnss_error(state_.kf, params_, false);
}

void InsFilter::align(const Eigen::Quaterniond& q_nb, bool heading_known, AlignedBy by,
                      double heading_sigma_rad, double tilt_sigma_rad) {
  state_.kf.x.nav.q_nb = q_nb.normalized();
  state_.aligned = true;
  state_.heading_known = heading_known;
  state_.levelled_by = by;
  initialise_covariance();
  // Where the source knows its own sigma, it replaces the configured one (the tilt's only when
  // larger: the option already counts what leveling misses).
  const double tilt_min = navmath::deg_to_rad(params_.align_tilt_sigma_deg);
  const double extra_tilt_var = std::max(0.0, tilt_sigma_rad * tilt_sigma_rad - tilt_min * tilt_min);
  state_.kf.p(kAtt, kAtt) += extra_tilt_var;
  state_.kf.p(kAtt + 1, kAtt + 1) += extra_tilt_var;
  if (heading_known && std::isfinite(heading_sigma_rad)) {
    state_.kf.p(kAtt + 2, kAtt + 2) = heading_sigma_rad * heading_sigma_rad;
  }
  if (heading_known) note_aligned(by);
}

void InsFilter::note_aligned(AlignedBy by) {
  state_.aligned_by = by;
  state_.t_aligned_ns = state_.t_imu_ns;
}

void InsFilter::set_heading(double yaw_rad, double sigma_rad, AlignedBy by) {
  const Vector3d rpy = navmath::euler_from_quat(state_.kf.x.nav.q_nb);
  state_.kf.x.nav.q_nb = navmath::quat_from_euler(rpy.x(), rpy.y(), yaw_rad);
  note_aligned(by == AlignedBy::kNone ? state_.levelled_by : by);
  // The heading is new: forget its correlations with everything else.
  const double head =
      std::isfinite(sigma_rad) ? sigma_rad : navmath::deg_to_rad(params_.align_heading_sigma_deg);
  state_.kf.p.row(kAtt + 2).setZero();
  state_.kf.p.col(kAtt + 2).setZero();
  state_.kf.p(kAtt + 2, kAtt + 2) = head * head;
  state_.heading_known = true;
}

// ------------------------------------------------------------------------------------------------
// Alignment

MagHeading InsFilter::mag_heading(const Vector3d& mag_mean_b, const RollPitch& level,
                                  double tilt_sigma_rad, double turned_rad) const {
  MagHeadingLimits lim;
  lim.noise_rad = navmath::deg_to_rad(params_.mag_heading_noise_deg);
  lim.floor_rad = navmath::deg_to_rad(params_.align_heading_sigma_deg);
  lim.norm_tolerance = params_.mag_norm_tolerance;
  lim.dip_tolerance_rad = navmath::deg_to_rad(params_.mag_dip_tolerance_deg);
  lim.unknown_field_uT = unknown_motor_field_uT();
  return mag_heading_of(mag_mean_b, level, declination_rad_, site_.field_ned_uT, tilt_sigma_rad,
                        turned_rad, lim);
}

bool InsFilter::try_stationary_alignment(std::int64_t t_ns) {
  if (!state_.at_rest || state_.rest.rest_duration_s() < params_.align_static_s) return false;
  // Level with the bias removed where one is already known (seeded from an earlier run).
  const LevelAndHeading a =
      align_stationary(state_.rest.accel_mean_m_s2(), state_.kf.x.accel_bias_m_s2,
                       state_.mag_seen && params_.mag_heading, state_.mag_mean_b, declination_rad_);
  MagHeading h;
  if (a.heading_known) h = mag_heading(state_.mag_mean_b, a.level, 0.0, 0.0);
  state_.mag_refused = a.heading_known && !h.usable;
  state_.kf.x.nav.v_ned_m_s.setZero();
  align(navmath::quat_from_euler(a.level.roll_rad, a.level.pitch_rad, h.usable ? a.yaw_rad : 0.0),
        h.usable, AlignedBy::kStaticRest, h.sigma_rad);
  // A fix taken during this rest still says where the vehicle is.
  const double rested_since_fix_s =
      static_cast<double>(t_ns - state_.fix_before_alignment.t_ns) * kNsToS;
  if (state_.have_fix_before_alignment && rested_since_fix_s <= state_.rest.rest_duration_s()) {
    initialise_position(state_.fix_before_alignment);
    state_.t_gnss_accept_ns = t_ns;
  }
  return true;
}

void InsFilter::try_gravity_alignment(std::int64_t t_ns) {
  const GravityAverager& g = state_.gravity;
  if (!g.steady()) return;
  // Fast enough for the in-motion alignment: that one removes the acceleration gravity carries.
  // But it takes the heading from the course, which only a vehicle that goes where it points has
  // (course_heading): a multirotor moving steadily has only this one (started in flight, a
  // companion computer rebooted mid-mission, it aligned only after landing, 76 s later).
  const bool speed_recent = gnss_speed_recent(t_ns);
  if (params_.course_heading && speed_recent && state_.last_gnss_speed_m_s >= params_.align_speed_m_s) return;
  const RollPitch level = level_from_specific_force(g.specific_force_mean_b() - state_.kf.x.accel_bias_m_s2);
  MagHeading h;
  const bool use_mag = params_.mag_heading && g.mag_seen();
  if (use_mag) {
    h = mag_heading(g.mag_mean_b(), level, g.tilt_sigma_rad(), g.rate_rad_s() * params_.align_gravity_window_s);
  }
  state_.mag_refused = use_mag && !h.usable;
  // Velocity: the latest GNSS one where recent (a slow robot creeps on), else standing.
  Vector3d v = Vector3d::Zero();
  const GnssInput& fix = state_.fix_before_alignment;
  if (speed_recent && state_.have_fix_before_alignment && fix.has_velocity) {
    const double c = navmath::deg_to_rad(fix.course_deg);
    v = {fix.speed_m_s * std::cos(c), fix.speed_m_s * std::sin(c), 0.0};
  }
  state_.kf.x.nav.v_ned_m_s = v;
  // The motors shake the accelerometer beyond the chip's own noise: the prediction allows what
  // the averaged blocks measured, until the drag window measures it again in the air.
  state_.vibration_noise_m_s2_sqrt_hz =
      std::max(state_.vibration_noise_m_s2_sqrt_hz, g.noise_density_m_s2_sqrt_hz());
  align(navmath::quat_from_euler(level.roll_rad, level.pitch_rad, h.usable ? h.yaw_rad : 0.0), h.usable,
        AlignedBy::kGravityAveraged, h.sigma_rad, g.tilt_sigma_rad());
  // Standing (GNSS says so), the blocks' mean rate is the gyro's bias: learnt now, as a rest's
  // zero-rate update would, within the mean's own noise. Without that word a slow steady turn
  // would read as a bias, so a vehicle that may be moving is left to GNSS to teach it. And the
  // word is a ground vehicle's only (nhc): GNSS speed is horizontal, and a multirotor taking off
  // a second after power-up climbs and pitches into the wind above the pad; its 1.3 deg/s of
  // pitching, learnt as bias, tilted the INS 9 deg within 8 s.
  if (speed_recent && state_.last_gnss_speed_m_s <= params_.rest_max_speed_m_s && params_.nhc) {
    const Observation<3> zr = observe_gyro_at_rest(state_.kf.x);
    const double sd = std::max(params_.zaru_noise_rad_s, g.gyro_mean_sd_rad_s());
    const Matrix3d r = Matrix3d::Identity() * (sd * sd);
    state_.kf.update<3>(g.gyro_mean_rad_s() + state_.kf.x.gyro_bias_rad_s - zr.predicted, zr.h, r, 1e6);
  }
}

InsFilter::AlignmentStatus InsFilter::alignment_status() const {
  const InsState& s = state_;
  AlignmentStatus a;
  a.by = s.aligned && s.heading_known ? s.aligned_by : AlignedBy::kNone;
  a.wait_gnss = !s.position_known;
  if (a.by != AlignedBy::kNone) return a;
  const double speed = gnss_speed_recent(s.t_imu_ns) ? s.last_gnss_speed_m_s : 0.0;
  const bool mag_usable = params_.mag_heading && s.mag_seen && !s.mag_refused;
  const bool course_usable = params_.course_heading && speed >= course_min_speed_m_s();
  a.wait_heading = !mag_usable && !course_usable;
  a.wait_gravity = !s.aligned && !s.at_rest && !s.gravity.steady();
  a.wait_speed = !s.aligned && a.wait_gravity && params_.course_heading &&
                 speed > params_.rest_max_speed_m_s && speed < params_.align_speed_m_s;
  return a;
}

bool InsFilter::gnss_speed_recent(std::int64_t t_ns) const {
  return std::isfinite(state_.last_gnss_speed_m_s) &&
         static_cast<double>(t_ns - state_.t_gnss_speed_ns) * kNsToS < kKnownRecentGnss_s;
}

double InsFilter::course_min_speed_m_s() const {
  // Course sigma ~ velocity sigma / speed; and the vehicle must be moving, not standing in noise.
  return std::max(params_.rest_max_speed_m_s,
                  params_.gnss_vel_noise_m_s / std::tan(navmath::deg_to_rad(params_.align_course_sigma_deg)));
}

// ------------------------------------------------------------------------------------------------
// IMU

bool InsFilter::on_imu(std::int64_t t_ns, const Vector3d& gyro, const Vector3d& accel) {
  if (!finite3(gyro) || !finite3(accel)) return false;
  if (!state_.have_imu) {
    state_.have_imu = true;
    if (state_.t_first_imu_ns == 0) state_.t_first_imu_ns = t_ns;
    state_.t_imu_ns = t_ns;
    state_.gyro = gyro;
    state_.accel = accel;
    return true;
  }
  const double dt = static_cast<double>(t_ns - state_.t_imu_ns) * kNsToS;
  if (dt <= 0.0) return false;  // out of order or repeated: the step cannot be integrated
  state_.t_imu_ns = t_ns;
  state_.gyro = gyro;
  state_.accel = accel;
  if (dt > kMaxImuGap_s) return true;  // resume from here: the gap cannot be integrated

  state_.rest.update(gyro, accel, dt);
  if (!state_.aligned) {
    state_.in_motion.integrate(accel, dt);
    state_.gravity.add_imu(gyro, accel, dt, state_.kf.x.gyro_bias_rad_s);
  }

  // Rest needs a quiet IMU and, where known, small estimated and GNSS speeds.
  bool rest = state_.rest.at_rest();
  // The estimated speed must allow rest too, within its own uncertainty (after a long outage the
  // velocity may be off, and the IMU's quiet is then the better witness).
  // Vertical speed counts too: a multirotor descending steadily to land is as quiet as one on the
  // ground (with a stiff mount), and a rest there would hold it in the air.
  const StateMat& p = state_.kf.p;
  const double speed_sd = std::sqrt(std::max(0.0, p(kVel, kVel) + p(kVel + 1, kVel + 1) + p(kVel + 2, kVel + 2)));
  const double speed_m_s = state_.kf.x.nav.v_ned_m_s.norm();
  if (state_.aligned && speed_m_s > params_.rest_max_speed_m_s + 3.0 * speed_sd) {
    rest = false;
  }
  // A rest begins only where the estimate is nearly still: a slow vehicle at a steady speed or
  // acceleration (no vibration) is as quiet as one at rest, and a false zero-velocity update
  // there drags the velocity down, and the displacement with it.
  if (rest && !state_.at_rest && state_.aligned && speed_m_s > kRestEntrySpeed_m_s + 3.0 * speed_sd) {
    rest = false;
  }
  if (gnss_speed_recent(t_ns) && state_.last_gnss_speed_m_s > params_.rest_max_speed_m_s) {
    rest = false;
  }
  // A rotorcraft holds a height without moving, and with a stiff mount (or a simulator without
  // vibration) its hover is as quiet as the pad: a rest needs it down, not drag_min_height_m above
  // where it last rested. (A false rest in hover zeroes the velocity through gusts, moves the
  // take-off height, the motor-field reference and the drag's ground height with it.) Where its
  // motors have been heard in the air, a quiet IMU is a stopped rotor, and the vehicle is down
  // wherever it is: a landing on a roof or a hilltop above the pad rests too.
  if (rest && params_.drag && above_last_rest() && !state_.motors_heard) rest = false;
  if (state_.aligned && rest) {
    const Vector3d w_ie_b =
        state_.kf.x.nav.q_nb.conjugate() * wgs84::earth_rate_ned(state_.kf.x.nav.lat_rad);
    rest = state_.rest.mean_rate_rad_s(state_.kf.x.gyro_bias_rad_s, w_ie_b) < kRestMaxRate_rad_s;
  }
  state_.at_rest = rest;
  // The thrust proxy follows every IMU sample: read at the magnetometer's rate instead, the
  // latest sample decimates the accelerometer without a low-pass, and rotor vibration near that
  // rate's Nyquist frequency folds down to a few hertz (a 105 Hz rotor under a 100 Hz
  // magnetometer: a 4.8 Hz swing of 0.13 in the ratio, 2.7 deg of heading noise through a
  // 5 uT motor field, correlated over the updates it was meant to average out).
  if (params_.motor_field) motor_field_.observe_thrust(dt, accel, rest, earth_terms(state_.kf.x.nav).g_n.z());

  if (!state_.aligned) {
    if (!try_stationary_alignment(t_ns)) try_gravity_alignment(t_ns);
    return true;
  }

  const Vector3d v_before = state_.kf.x.nav.v_ned_m_s;
  // A multirotor's accelerometer shakes with its rotors far beyond the chip's own noise: the
  // prediction allows what the drag window measured (never less than configured).
  ProcessNoise q = q_;
  q.accel_m_s2_sqrt_hz = std::max(q_.accel_m_s2_sqrt_hz, state_.vibration_noise_m_s2_sqrt_hz);
  if (!state_.baro_offset_known) q.baro_offset_m_sqrt_s = 0.0;  // no barometer: its row of P stays zero
  // A scale-factor error scales the true rate: at rest the gyro reads only noise, which it does not scale.
  const double a = std::min(1.0, dt / kTurnRateTau_s);
  state_.turn_rate_b_rad_s += a * (gyro - state_.kf.x.gyro_bias_rad_s - state_.turn_rate_b_rad_s);
  q.turn_rate_b_rad_s = state_.turn_rate_b_rad_s;
  if (params_.gyro_scale_state) q.turn_rate_b_rad_s.z() = 0.0;  // the z axis's is a state (kGyroScaleZ)
  if (state_.at_rest) q.gyro_scale_sigma = 0.0;
  // A rotorcraft's covariance is linearised about its specific force low-passed in NED (where a
  // turn does not move it) by the thrust proxy's 0.1 s, which takes the rotors' vibration out, not
  // about the reading they shake: that vibration (1-2 m/s^2 a sample) is noise on the force, and
  // through the error dynamics' -[f x] coupling of attitude and velocity (the only block where it
  // mattered) it entered the covariance as force. Attitude 0.95 -> 0.90 deg on the tuned survey,
  // 0.73 -> 0.59 on the held-out calm flight. Elsewhere the low-pass would be only lag (a car's
  // cornering, at 0.5 s: NaveGo's drive 0.63 -> 0.74 deg), so the reading stays.
  if (params_.drag) {
    const Eigen::Matrix3d r_nb = state_.kf.x.nav.q_nb.toRotationMatrix();
    const Vector3d f_n = r_nb * accel;
    const double af = state_.specific_force_lp_known ? std::min(1.0, dt / kThrustTau_s) : 1.0;
    state_.specific_force_lp_n_m_s2 += af * (f_n - state_.specific_force_lp_n_m_s2);
    state_.specific_force_lp_known = true;
    const Vector3d accel_linearise = r_nb.transpose() * state_.specific_force_lp_n_m_s2;
    state_.kf.predict(gyro, accel, dt, q, &accel_linearise);
  } else {
    state_.kf.predict(gyro, accel, dt, q);
  }
  state_.accel_n = (state_.kf.x.nav.v_ned_m_s - v_before) / dt;

  if (state_.at_rest && params_.zupt &&
      t_ns - state_.t_rest_update_ns >= period_ns(10.0)) {
    apply_rest_updates();
    state_.t_rest_update_ns = t_ns;
  }
  if (params_.nhc && t_ns - state_.t_nhc_ns >= period_ns(params_.nhc_rate_hz)) {
    apply_nhc();
    state_.t_nhc_ns = t_ns;
  }
  if (params_.drag) apply_drag(t_ns, accel);
  check_numerics();
  step_local_position(dt);
  return true;
}

void InsFilter::step_local_position(double dt_s) {
  LocalPosition::Step s;
  s.dt_s = dt_s;
  s.velocity_known = velocity_known();
  s.v_ned_m_s = state_.kf.x.nav.v_ned_m_s;
  s.vel_var_m2_s2 = state_.kf.p.diagonal().segment<3>(kVel);
  s.at_rest = state_.at_rest;
  s.imu_quiet = state_.rest.at_rest();
  s.gyro_rad_s = state_.gyro;
  s.accel_m_s2 = state_.accel;
  s.q_nb = state_.kf.x.nav.q_nb;
  s.gyro_bias_rad_s = state_.kf.x.gyro_bias_rad_s;
  s.accel_bias_m_s2 = state_.kf.x.accel_bias_m_s2;
  s.gravity_down_m_s2 = earth_terms(state_.kf.x.nav).g_n.z();
  s.absolute_known = state_.position_known && state_.origin_set;
  if (s.absolute_known) {
    const NavSolution& n = state_.kf.x.nav;
    s.abs_ned_m = wgs84::ned_from_geodetic(state_.origin, {n.lat_rad, n.lon_rad, n.alt_m});
    s.abs_var_m2 = state_.kf.p.diagonal().segment<3>(kPos);
  }
  odom_.step(s);
}

void InsFilter::apply_rest_updates() {
  const Observation<3> zv = observe_velocity_ned(state_.kf.x);
  const Matrix3d rv = Matrix3d::Identity() * (params_.zupt_noise_m_s * params_.zupt_noise_m_s);
  state_.kf.update<3>(-zv.predicted, zv.h, rv, 1e6);
  // Zero angular rate: the rest window's mean gyro is the bias plus the Earth's rate. Gated at
  // the chi-square gate: the rest test lets a turn in place that slows below kRestMaxRate_rad_s
  // (2 deg/s, far above a learnt bias's uncertainty) through, and its mean still holds the end of
  // the turn; fused, that turn became gyro bias (tuned-on yaw holds: 0.3 deg/s on the vertical
  // axis, half a degree of heading after each turn). A rate the bias's own variance cannot
  // explain is motion, not bias; a bias that truly moved is accepted again as its variance grows.
  const Observation<3> zr = observe_gyro_at_rest(state_.kf.x);
  const Matrix3d rr = Matrix3d::Identity() * (params_.zaru_noise_rad_s * params_.zaru_noise_rad_s);
  state_.kf.update<3>(state_.rest.gyro_mean_rad_s() - zr.predicted, zr.h, rr, 1.0);
}

void InsFilter::apply_nhc() {
  const Observation<2> o = observe_body_lateral_vertical_velocity(state_.kf.x);
  const Vector2d var(params_.nhc_noise_m_s * params_.nhc_noise_m_s,
                     params_.nhc_vertical_noise_m_s * params_.nhc_vertical_noise_m_s);
  const Matrix2d r = var.asDiagonal();
  state_.kf.update<2>(-o.predicted, o.h, r, 1e6);
}

bool InsFilter::airborne() const {
  // On the ground the accelerometer's horizontal part is the ground's reaction, not drag, and
  // just above it ground effect and the surface's still air bend the model: the vehicle must be
  // off its rest and drag_min_height_m above where it last rested.
  if (state_.at_rest || !state_.heading_known) return false;
  return !state_.rest_alt_known || above_last_rest();
}

Vector3d InsFilter::lag_bridging_accel_n() const {
  // One IMU step's velocity change carries a rotorcraft's vibration (1-2 m/s^2 a sample: at a
  // 150 ms latency 0.15-0.3 m/s on every velocity innovation); its specific force low-passed in
  // NED (the covariance's linearisation force, on_imu) less the bias, plus gravity, is the same
  // acceleration without it (the Earth-rate terms, 1e-3 m/s^2, left out). Elsewhere the step's
  // is kept: the low-pass would be only lag (NaveGo's roll 0.53 -> 0.55 deg with it).
  if (!params_.drag || !state_.specific_force_lp_known) return state_.accel_n;
  const FullState& x = state_.kf.x;
  return state_.specific_force_lp_n_m_s2 - x.nav.q_nb * x.accel_bias_m_s2 + earth_terms(x.nav).g_n;
}

bool InsFilter::motor_field_unknowable() const {
  // The thrust proxy is the body-z specific force over g: in the air the thrust, on the ground the
  // ground's reaction, which reads 1 whether the motors turn or not. At rest the motors are taken
  // as stopped (the proxy is 0); off a rest but still within drag_min_height_m of it (a take-off's
  // first second, a landing before the rest test settles, a vehicle shaken on the pad), or before
  // any rest, the motors' field may be there or not, and an update would learn a motor field of
  // zero from readings that have none (fresh draws 1402 and 1408 learnt c = 0 to 0.6 uT on the
  // pad, then refused the real 5-7 uT in flight, the heading 4-9 deg off for minutes). The gyro
  // carries the heading through those seconds. A vehicle already moving (GNSS speed above the
  // rest's), or climbed drag_min_height_m above where the barometer's frame began, is in the air:
  // its first rest may never come (a take-off a second after power-up, a start in flight). (One
  // powered up hovering is not fused until it moves: its first heading carries the unknown field,
  // unknown_motor_field_uT.)
  if (state_.at_rest) return false;
  if (state_.rest_alt_known) return !above_last_rest();
  const bool moving = gnss_speed_recent(state_.t_imu_ns) && state_.last_gnss_speed_m_s > params_.rest_max_speed_m_s;
  return !moving && !above_last_rest();
}

double InsFilter::unknown_motor_field_uT() const {
  if (!params_.motor_field) return 0.0;
  const double r = motor_field_.thrust_ratio();
  if (r <= 0.0) return 0.0;
  const double var = state_.aligned
                         ? state_.kf.p.block<3, 3>(kMotorField, kMotorField).diagonal().maxCoeff()
                         : params_.motor_field_prior_uT * params_.motor_field_prior_uT;
  return r * std::sqrt(std::max(var, 0.0));
}

bool InsFilter::above_last_rest() const {
  const double h_m = params_.drag_min_height_m;
  if (state_.rest_alt_known) return state_.kf.x.nav.alt_m - state_.rest_alt_m >= h_m;
  // No rest with a position yet (the first fix came after take-off): the barometer's own frame
  // says how far above the take-off point the vehicle is.
  return takeoff_.zero_set && state_.baro_offset_known && baro_height_m(state_.kf.x) - takeoff_.zero_m >= h_m;
}

void InsFilter::apply_drag(std::int64_t t_ns, const Vector3d& accel) {
  if (state_.at_rest) {
    state_.rest_alt_m = state_.kf.x.nav.alt_m;
    state_.rest_alt_known = state_.position_known;
  }
  // The drag is linear in the body-frame airspeed, R^T (v - w): a heading error turns the wind
  // by as much, and the update's first-order Jacobian leaves |w| dpsi^2 / 2 out. Beyond 10 deg of
  // heading sigma (an in-air start whose first heading carries an unlearnt motor field) that is
  // more than the drag's noise, and the update made the heading confident and wrong (a hovering
  // start 27 deg off at a sigma of 6); GNSS brings the heading within it first.
  const bool heading_fit = state_.kf.p(kAtt + 2, kAtt + 2) <= kMaxHeadingSigma_rad * kMaxHeadingSigma_rad;
  if (!airborne() || !heading_fit) {
    state_.drag_window.clear();
    state_.t_drag_ns = t_ns;
    state_.drag_fused = false;
    return;
  }
  state_.drag_window.add(accel);
  const std::int64_t window_ns = t_ns - state_.t_drag_ns;
  if (window_ns < period_ns(params_.drag_rate_hz)) return;
  // White noise of density d has a per-sample variance d^2 / dt: d = sigma sqrt(dt).
  const double dt_sample_s =
      static_cast<double>(window_ns) * kNsToS / std::max(1, state_.drag_window.count());
  state_.vibration_noise_m_s2_sqrt_hz =
      std::sqrt(state_.drag_window.sample_var_m2_s4().maxCoeff() * dt_sample_s);
  // The window's spread against the rest test's, which needs every axis quiet: a hover with one
  // axis louder than several times what a rest allows can never pass for one.
  const double spread_m_s2 = std::sqrt(state_.drag_window.sample_var_m2_s4().maxCoeff());
  if (spread_m_s2 > kMotorsHeardRestStds * params_.rest_accel_std_m_s2) state_.motors_heard = true;
  const bool learn_coeff = params_.drag_coeff_sigma_1_s > 0.0 &&
                           state_.kf.x.nav.v_ned_m_s.head<2>().norm() >= kLearnDragSpeed_m_s;
  const UpdateResult res = update_rotor_drag(state_.kf, state_.drag_window, params_.drag_noise_m_s2,
                                             learn_coeff, kDragGateScale);
  state_.drag_ratio = static_cast<float>(res.test_ratio);
  state_.drag_fused = res.accepted;
  // A coefficient is positive; a collapse towards zero would make the wind unobservable.
  state_.kf.x.drag_coeff_1_s = std::max(state_.kf.x.drag_coeff_1_s, kMinDragCoeff_1_s);
  state_.drag_window.clear();
  state_.t_drag_ns = t_ns;
}

void InsFilter::check_numerics() {
  if (state_.kf.x.nav.v_ned_m_s.allFinite() && state_.kf.p.allFinite() &&
      std::isfinite(state_.kf.x.nav.lat_rad) && std::isfinite(state_.kf.x.nav.alt_m) &&
      std::abs(state_.kf.x.nav.q_nb.norm() - 1.0) < 1e-6) {
    return;
  }
  // Start again from scratch rather than publish garbage; the flag stays up until realigned.
  const std::int64_t t = state_.t_imu_ns;
  reset_state();
  state_.t_imu_ns = t;
  state_.numerical_fault = true;
}

// ------------------------------------------------------------------------------------------------
// Magnetometer

Vector3d InsFilter::remove_motor_field(const Vector3d& mag_b) {
  if (state_.aligned && state_.at_rest) motor_field_.observe_reference(state_.kf.x.nav.q_nb, mag_b, state_.accel);
  return motor_field_.compensate(mag_b, state_.kf.x.motor_field_uT);
}

bool InsFilter::on_mag(std::int64_t t_ns, const Vector3d& raw_mag_b) {
  if (!finite3(raw_mag_b) || raw_mag_b.norm() < 1e-3) return false;
  const Vector3d mag_b = params_.motor_field ? remove_motor_field(raw_mag_b) : raw_mag_b;
  // A short running mean for the static alignment's heading.
  state_.mag_mean_b = state_.mag_seen ? (0.9 * state_.mag_mean_b + 0.1 * mag_b).eval() : mag_b;
  state_.mag_seen = true;
  if (!state_.aligned) state_.gravity.add_mag(mag_b);
  if (!state_.aligned || !params_.mag_heading) return true;
  if (t_ns - state_.t_mag_update_ns < period_ns(params_.mag_rate_hz)) return true;
  state_.t_mag_update_ns = t_ns;

  if (!state_.heading_known && params_.motor_field) {
    // Levelled in the air (or armed on the pad) before the motors' field is learnt: the reading
    // carries c r with c unknown, which the plain gate below refuses and which, taken as
    // measured, turned a hovering start's first heading 16 to 32 deg with a sigma of 5. The
    // heading carries that field's sigma instead, and GNSS and the three-axis updates in flight
    // bring it in.
    const Vector3d rpy = navmath::euler_from_quat(state_.kf.x.nav.q_nb);
    const double tilt_sd_rad = std::sqrt(std::max(state_.kf.p(kAtt, kAtt), state_.kf.p(kAtt + 1, kAtt + 1)));
    const MagHeading h = mag_heading(mag_b, {rpy.x(), rpy.y()}, tilt_sd_rad, 0.0);
    state_.mag_disturbed = !h.usable;
    state_.mag_rejected = !h.usable;
    if (h.usable) set_heading(h.yaw_rad, h.sigma_rad);
    return true;
  }
  // Disturbance gate: norm and dip against the site's reference field, where known.
  state_.mag_disturbed = false;
  if (finite3(site_.field_ned_uT)) {
    const FieldShape ref = field_shape(site_.field_ned_uT);
    const FieldShape now = field_shape(state_.kf.x.nav.q_nb * mag_b);
    state_.mag_disturbed =
        std::abs(now.norm - ref.norm) > params_.mag_norm_tolerance * ref.norm ||
        std::abs(now.dip_rad - ref.dip_rad) > navmath::deg_to_rad(params_.mag_dip_tolerance_deg);
  }
  if (state_.mag_disturbed) {
    state_.mag_rejected = true;
    return true;
  }
  const Vector3d rpy = navmath::euler_from_quat(state_.kf.x.nav.q_nb);
  const double yaw_meas =
      tilt_compensated_heading(mag_b, rpy.x(), rpy.y()) + declination_rad_;  // eq. (9)
  if (!state_.heading_known) {
    set_heading(navmath::wrap_pi(yaw_meas));
    return true;
  }
  if (params_.motor_field && motor_field_unknowable()) return true;
  const double sd_rad = navmath::deg_to_rad(params_.mag_heading_noise_deg);
  UpdateResult res;
  if (params_.motor_field && motor_field_.reference_known()) {
    // The three axes with the motor-field states (motor_field_compensation.hpp). Each axis carries
    // the noise that, across the horizontal field, is the heading's configured noise.
    const Vector3d ref_ned = motor_field_.reference_ned_uT();
    const Observation<3> o = observe_mag_field_with_motors(state_.kf.x, ref_ned, motor_field_.thrust_ratio());
    const double sd_uT = ref_ned.head<2>().norm() * sd_rad;
    const Eigen::Vector3d innov = raw_mag_b - o.predicted;
    // The thrust proxy's own error reads as a field error along the motors' vector: c dr.
    const Eigen::Vector3d& c = state_.kf.x.motor_field_uT;
    const double sd_r = motor_field_.thrust_ratio_sd();
    const Eigen::Matrix3d r = Eigen::Matrix3d::Identity() * (sd_uT * sd_uT) + (sd_r * sd_r) * c * c.transpose();
    res = state_.kf.update<3>(innov, o.h, r, 1.0);
  } else {
    const Observation<1> o = observe_yaw_minus_mag_heading(state_.kf.x, mag_b, declination_rad_);
    Eigen::Matrix<double, 1, 1> innov;
    innov(0) = -o.predicted(0);  // measured: zero
    Eigen::Matrix<double, 1, 1> r;
    r(0) = sd_rad * sd_rad;
    res = state_.kf.update<1>(innov, o.h, r, 1.0);
  }
  state_.mag_ratio = static_cast<float>(res.test_ratio);
  state_.mag_rejected = !res.accepted;
  return true;
}

// ------------------------------------------------------------------------------------------------
// GNSS

InsFilter::FixSigmas InsFilter::fix_sigmas(const GnssInput& fix) const {
  const double hdop = std::isfinite(fix.hdop) ? fix.hdop : 2.0;
  const double vdop = std::isfinite(fix.vdop) ? fix.vdop : hdop * params_.gnss_vdop_per_hdop;
  const double uere_m = gnss_fix_uere_m(params_);
  return {hdop * uere_m, vdop * uere_m};
}

InsFilter::FixAltitude InsFilter::fix_altitude(const GnssInput& fix) {
  // Up to ~100 m of geoid separation when only the height above mean sea level is known.
  constexpr double kUnknownGeoid_m = 30.0;
  FixAltitude a;
  if (!fix.is_3d) return a;
  if (std::isfinite(fix.alt_hae_m)) {
    a = {true, fix.alt_hae_m, 0.0};
  } else if (std::isfinite(fix.alt_msl_m)) {
    a = {true, fix.alt_msl_m, kUnknownGeoid_m * kUnknownGeoid_m};
  }
  return a;
}

wgs84::Geodetic InsFilter::antenna_of(const GnssInput& fix, const FixAltitude& alt) const {
  return {navmath::deg_to_rad(fix.lat_deg), navmath::deg_to_rad(fix.lon_deg),
          alt.known ? alt.alt_m : state_.kf.x.nav.alt_m};
}

void InsFilter::initialise_position(const GnssInput& fix) {
  const FixSigmas s = fix_sigmas(fix);
  const FixAltitude alt = fix_altitude(fix);
  set_position(antenna_of(fix, alt), s.h_m * s.h_m, s.v_m * s.v_m + alt.geoid_var_m2);
}

void InsFilter::set_position(const wgs84::Geodetic& ant, double var_h_m2, double var_v_m2) {
  // The barometric height does not move with the position: only its offset from it does.
  const double baro_h_m = baro_height_m(state_.kf.x);
  const double baro_var_m2 = baro_height_var_m2(state_.kf.p);
  state_.kf.x.nav.lat_rad = ant.lat_rad;
  state_.kf.x.nav.lon_rad = ant.lon_rad;
  state_.kf.x.nav.alt_m = ant.alt_m;
  // The IMU sits at -lever from the antenna.
  displace(state_.kf.x.nav, -(state_.kf.x.nav.q_nb * params_.lever_arm_m));
  state_.kf.p.block<3, kStates>(kPos, 0).setZero();
  state_.kf.p.block<kStates, 3>(0, kPos).setZero();
  state_.kf.p(kPos, kPos) = state_.kf.p(kPos + 1, kPos + 1) = var_h_m2;
  state_.kf.p(kPos + 2, kPos + 2) = var_v_m2;
  initialise_gnss_error(state_.kf, params_, true);  // the fix's wander is now the position's error
  if (state_.baro_offset_known) initialise_baro_offset(state_.kf, baro_h_m, baro_var_m2);
  state_.position_known = true;
  if (!state_.origin_set) {
    state_.origin = {ant.lat_rad, ant.lon_rad, ant.alt_m};
    state_.origin_set = true;
  }
}

// From the fix's epoch to now: its age on arrival (the source's latency when it knows it, the
// configured gnss_latency_s otherwise) plus the IMU time since it arrived.
double InsFilter::fix_lag_s(const GnssInput& fix) const {
  const double latency_s =
      fix.latency_ns >= 0 ? static_cast<double>(fix.latency_ns) * kNsToS : params_.gnss_latency_s;
  return std::clamp(static_cast<double>(state_.t_imu_ns - fix.t_ns) * kNsToS + latency_s, 0.0, 1.0);
}

bool InsFilter::try_in_motion_alignment(const GnssInput& fix, const Vector2d& v_ne) {
  // The in-motion alignment takes its heading from the course: only where course is heading.
  if (!params_.course_heading) return false;
  InMotionAlignment::Solution sol;
  if (!state_.in_motion.solve(fix.t_ns, v_ne, params_.align_speed_m_s,
                              state_.kf.x.accel_bias_m_s2, sol)) {
    return false;
  }
  // Velocity now: the fix's velocity moved on by the acceleration over the reception delay.
  const double lag = fix_lag_s(fix);
  const double v_down = has_vertical_velocity(fix) ? fix.vel_down_m_s : 0.0;
  state_.kf.x.nav.v_ned_m_s = Vector3d(v_ne.x(), v_ne.y(), v_down) + sol.accel_ned_m_s2 * lag;
  align(navmath::quat_from_euler(sol.level.roll_rad, sol.level.pitch_rad, sol.yaw_rad), true,
        AlignedBy::kGnssVelocity);
  return true;
}

void InsFilter::try_course_heading(const Vector2d& v_ne) {
  const double speed = v_ne.norm();
  if (speed >= params_.align_speed_m_s) {
    set_heading(std::atan2(v_ne.y(), v_ne.x()), kUnknownSigma, AlignedBy::kGnssCourse);
  } else if (speed >= course_min_speed_m_s() && !state_.at_rest) {
    // Slower: the course is as good as the velocity's noise across it allows.
    const double sigma = std::max(navmath::deg_to_rad(params_.align_heading_sigma_deg),
                                  std::atan2(params_.gnss_vel_noise_m_s, speed));
    set_heading(std::atan2(v_ne.y(), v_ne.x()), sigma, AlignedBy::kGnssCourse);
  } else {
    return;
  }
  state_.kf.x.nav.v_ned_m_s.head<2>() = v_ne;
}

bool InsFilter::on_gnss(const GnssInput& fix) {
  if (!fix.has_position || !std::isfinite(fix.lat_deg) || !std::isfinite(fix.lon_deg) ||
      std::abs(fix.lat_deg) > 90.0 || std::abs(fix.lon_deg) > 180.0) {
    return false;  // no position in it
  }
  const bool has_vel =
      fix.has_velocity && std::isfinite(fix.speed_m_s) && std::isfinite(fix.course_deg);
  Vector2d v_ne = Vector2d::Zero();
  if (has_vel) {
    const double c = navmath::deg_to_rad(fix.course_deg);
    v_ne = {fix.speed_m_s * std::cos(c), fix.speed_m_s * std::sin(c)};
    // The horizontal acceleration GNSS sees, low-passed (its velocity noise differentiated is
    // large): whether a GNSS update can say anything of the heading.
    if (state_.t_gnss_speed_ns != 0 && fix.t_ns > state_.t_gnss_speed_ns) {
      const double dt_s = static_cast<double>(fix.t_ns - state_.t_gnss_speed_ns) * kNsToS;
      const double a = std::min(1.0, dt_s / kGnssAccelTau_s);
      state_.gnss_accel_lp_ne_m_s2 += a * ((v_ne - state_.last_gnss_v_ne_m_s) / dt_s - state_.gnss_accel_lp_ne_m_s2);
    }
    state_.last_gnss_v_ne_m_s = v_ne;
    state_.last_gnss_speed_m_s = fix.speed_m_s;
    state_.t_gnss_speed_ns = fix.t_ns;
  }
  const FixAltitude alt = fix_altitude(fix);
  const bool has_alt = alt.known;
  const wgs84::Geodetic ant = antenna_of(fix, alt);
  const FixSigmas s = fix_sigmas(fix);
  if (state_.t_first_fix_ns == 0) state_.t_first_fix_ns = fix.t_ns;

  if (!state_.aligned) {
    state_.fix_before_alignment = fix;
    state_.have_fix_before_alignment = true;
    if (has_vel && try_in_motion_alignment(fix, v_ne)) {
      const InMotionAlignment::AveragedFix avg = state_.in_motion.average_recent(
          {fix.t_ns, ant, has_alt, s.h_m * s.h_m, s.v_m * s.v_m, alt.geoid_var_m2}, v_ne,
          params_.gnss_vel_noise_m_s);
      set_position(avg.antenna, avg.var_h_m2, avg.var_v_m2);
      state_.t_gnss_accept_ns = fix.t_ns;
    }
    if (has_vel) {
      state_.in_motion.mark(fix.t_ns, v_ne, ant, has_alt, s.h_m * s.h_m, s.v_m * s.v_m);
    }
    return true;
  }

  if (!state_.heading_known && params_.course_heading && has_vel) try_course_heading(v_ne);
  if (!state_.position_known) {
    initialise_position(fix);
    state_.t_gnss_accept_ns = fix.t_ns;
    return true;
  }

  // The fix describes the antenna at its epoch, `lag` before the newest IMU sample.
  const double lag = fix_lag_s(fix);
  // A heading known to no better than kMaxHeadingSigma_rad is held out of the update in a hover
  // (GNSS sees neither speed nor acceleration): there the velocity's innovations say nothing of
  // it, and what the covariance correlates them with (the rotors' vibration in the specific force,
  // the tilt's error) turned a take-off's heading by tens of degrees. Moving, it is not held: held
  // through a steady leg, the first acceleration released a 39 deg sigma into one update, which
  // overshot (a start in flight 12 deg RMS, against 1.0 unheld). A vehicle held to its nose (nhc)
  // shows its heading in its velocity's direction at any speed, so it is never held.
  const bool heading_unobservable =
      !params_.nhc && state_.kf.p(kAtt + 2, kAtt + 2) > kMaxHeadingSigma_rad * kMaxHeadingSigma_rad &&
      state_.gnss_accel_lp_ne_m_s2.norm() < kHeadingObservableAccel_m_s2 &&
      state_.last_gnss_speed_m_s < kHoverSpeed_m_s;
  const int held = heading_unobservable ? kAtt + 2 : -1;
  const UpdateResult rp = update_gnss_position(
      state_.kf, params_, {ant, has_alt, s.h_m * s.h_m, s.v_m * s.v_m + alt.geoid_var_m2}, lag, held);
  state_.pos_ratio = static_cast<float>(rp.test_ratio);
  bool vel_ok = true;
  if (has_vel) {
    const UpdateResult rv = update_gnss_velocity(
        state_.kf, params_, {v_ne, has_vertical_velocity(fix), fix.vel_down_m_s}, state_.gyro,
        lag_bridging_accel_n(), lag, held);
    state_.vel_ratio = static_cast<float>(rv.test_ratio);
    vel_ok = rv.accepted;
  }
  apply_gnss_verdicts(fix, has_vel, v_ne, rp.accepted, vel_ok);
  check_numerics();
  return true;
}

void InsFilter::apply_gnss_verdicts(const GnssInput& fix, bool has_vel, const Vector2d& v_ne,
                                       bool position_accepted, bool velocity_accepted) {
  state_.gnss_rejected = !position_accepted || !velocity_accepted;
  if (position_accepted) {
    state_.gnss_rejections.position_accepted();
    state_.t_gnss_accept_ns = fix.t_ns;
  } else if (state_.gnss_rejections.position_rejected_calls_for_reset(
                 params_.gnss_reset_after_rejections)) {
    // The inertial solution has left the GNSS for good: believe the receiver again.
    initialise_position(fix);
    if (has_vel) state_.kf.x.nav.v_ned_m_s.head<2>() = v_ne;
    for (int i = 0; i < 3; ++i) state_.kf.p(kVel + i, kVel + i) += 1.0;
    state_.t_gnss_accept_ns = fix.t_ns;
  }
}

// ------------------------------------------------------------------------------------------------
// Barometer

bool InsFilter::on_baro(std::int64_t t_ns, double pressure_pa, double temperature_c) {
  if (!std::isfinite(pressure_pa) || pressure_pa <= 0.0) return false;
  if (!params_.baro) return true;
  if (!takeoff_.temperature_set) {
    // The day's temperature sets the height scale for the whole run (a change would stretch the
    // heights already flown).
    takeoff_.temperature_offset_k = temperature_offset_k(pressure_pa, temperature_c);
    takeoff_.temperature_set = true;
  }
  state_.baro_block.add(t_ns, pressure_altitude_m(pressure_pa, takeoff_.temperature_offset_k));
  if (t_ns - state_.t_baro_update_ns < period_ns(params_.baro_rate_hz)) return true;
  state_.t_baro_update_ns = t_ns;
  const BaroBlock block = state_.baro_block;
  state_.baro_block.clear();
  if (!state_.aligned || !state_.position_known) return true;

  FullState& x = state_.kf.x;
  const double lag_s =
      std::clamp(static_cast<double>(state_.t_imu_ns - block.mean_t_ns()) * kNsToS, 0.0, 1.0);
  const double sigma_m = baro_sigma_m(params_.baro_noise_m, params_.baro_wash_coef,
                                      x.nav.v_ned_m_s.head<2>().norm());
  const double var_fused_m2 = sigma_m * sigma_m;
  if (!state_.baro_offset_known) {
    start_baro_offset(block.mean_h_m() - x.nav.v_ned_m_s.z() * lag_s, var_fused_m2);
    return true;
  }
  // At rest the zero-velocity updates hold the height. Low enough for the ground effect (the
  // rotor wash trapped under the vehicle raises the static pressure), the barometer reads low by
  // up to baro_ground_effect_m: a reading that much below the prediction says nothing, one above
  // it still bounds the height from below (PX4 EKF2's ground-effect dead zone).
  if (state_.at_rest && !takeoff_.flown) {
    // On the ground before the first take-off: the take-off point is the mean of the readings.
    takeoff_.zero_sum_m += block.mean_h_m();
    ++takeoff_.zero_blocks;
    takeoff_.zero_m = takeoff_.zero_sum_m / takeoff_.zero_blocks;
    takeoff_.zero_var_m2 = var_fused_m2 / takeoff_.zero_blocks;
    initialise_baro_offset(state_.kf, takeoff_.zero_m, takeoff_.zero_var_m2);
    return true;
  }
  if (!state_.at_rest) takeoff_.flown = true;
  const double hat_m = baro_height_m(x) - takeoff_.zero_m;
  const bool ground_effect = hat_m < params_.baro_ground_effect_height_m;
  state_.baro_on_ground = state_.at_rest || ground_effect;
  if (!state_.at_rest) {
    double h_m = block.mean_h_m();
    if (ground_effect) {
      const double low_m = baro_height_m(x) + x.nav.v_ned_m_s.z() * lag_s - h_m;
      if (low_m > 0.0) h_m += std::min(low_m, params_.baro_ground_effect_m);
    }
    const UpdateResult res = update_baro_height(state_.kf, h_m, var_fused_m2, lag_s);
    state_.baro_ratio = static_cast<float>(res.test_ratio);
    state_.baro_rejected = !res.accepted;
    if (res.accepted) {
      state_.baro_rejections = 0;
    } else if (++state_.baro_rejections >= params_.baro_reset_after_rejections) {
      // The barometer has left the INS for good (a pressure step, a vent): start it again.
      start_baro_offset(block.mean_h_m() - x.nav.v_ned_m_s.z() * lag_s, var_fused_m2);
    }
  }
  check_numerics();
  return true;
}

void InsFilter::start_baro_offset(double h_now_m, double var_m2) {
  // The take-off point's barometric height is taken once: a restart (after a reset, or after
  // the barometer left the INS) keeps it, so the height above take-off goes on in the same frame.
  if (!takeoff_.zero_set) {
    takeoff_.zero_set = true;
    takeoff_.zero_m = h_now_m;
    takeoff_.zero_var_m2 = var_m2;
    takeoff_.zero_sum_m = h_now_m;
    takeoff_.zero_blocks = 1;
    takeoff_.t_zero_ns = state_.t_imu_ns;
  }
  initialise_baro_offset(state_.kf, h_now_m, var_m2);
  initialise_baro_wash(state_.kf, params_.baro_wash_sigma);
  state_.baro_offset_known = true;
  state_.baro_rejections = 0;
}

bool InsFilter::height_above_takeoff(double& h_m, double& var_m2) const {
  if (!takeoff_.zero_set || !state_.baro_offset_known) return false;
  h_m = baro_height_m(state_.kf.x) - takeoff_.zero_m;
  // The barometric height's own variance, the zero's, and the weather's walk since the zero was
  // taken (which GNSS can tell from a climb only over minutes).
  const double since_s = static_cast<double>(state_.t_imu_ns - takeoff_.t_zero_ns) * kNsToS;
  const double q = params_.baro_offset_walk_m_sqrt_s;
  var_m2 = baro_height_var_m2(state_.kf.p) + takeoff_.zero_var_m2 + q * q * std::max(0.0, since_s);
  return true;
}

// ------------------------------------------------------------------------------------------------
// Output and failover

Eigen::Quaterniond InsFilter::attitude() const {
  if (state_.aligned) return state_.kf.x.nav.q_nb;
  // Attitude only, from the accelerometer's current leveling.
  const RollPitch rp = level_from_specific_force(state_.rest.accel_mean_m_s2());
  return navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, 0.0);
}

bool InsFilter::dead_reckoning() const {
  return static_cast<double>(state_.t_imu_ns - state_.t_gnss_accept_ns) * kNsToS >
         params_.gnss_timeout_s;
}

void InsFilter::reinitialise(const InsHandover& from) {
  const std::int64_t t = state_.t_imu_ns;
  const bool had_imu = state_.have_imu;
  const Vector3d gyro = state_.gyro, accel = state_.accel;
  reset_state();
  state_.have_imu = had_imu;
  state_.t_imu_ns = t;
  state_.gyro = gyro;
  state_.accel = accel;
  if (!from.attitude_valid) return;
  const Eigen::Quaterniond& q = from.q_nb;
  if (!std::isfinite(q.norm()) || q.norm() < 0.5) return;
  const Vector3d& v = from.v_ned_m_s;
  state_.kf.x.nav.v_ned_m_s = from.velocity_valid && finite3(v) ? v : Vector3d::Zero();
  if (finite3(from.gyro_bias_rad_s)) state_.kf.x.gyro_bias_rad_s = from.gyro_bias_rad_s;
  if (finite3(from.accel_bias_m_s2)) state_.kf.x.accel_bias_m_s2 = from.accel_bias_m_s2;
  if (std::isfinite(from.origin_lat_deg) && std::isfinite(from.origin_lon_deg) &&
      !state_.origin_set) {
    state_.origin = {navmath::deg_to_rad(from.origin_lat_deg),
                     navmath::deg_to_rad(from.origin_lon_deg),
                     std::isfinite(from.origin_alt_m) ? from.origin_alt_m : 0.0};
    state_.origin_set = true;
  }
  align(q, from.heading_valid, AlignedBy::kHandover);
  if (from.position_valid && std::isfinite(from.lat_deg) && std::isfinite(from.lon_deg) &&
      std::isfinite(from.alt_m)) {
    state_.kf.x.nav.lat_rad = navmath::deg_to_rad(from.lat_deg);
    state_.kf.x.nav.lon_rad = navmath::deg_to_rad(from.lon_deg);
    state_.kf.x.nav.alt_m = from.alt_m;
    state_.position_known = true;
    for (int i = 0; i < 3; ++i) {
      const double var = std::isfinite(from.pos_var_m2(i)) ? from.pos_var_m2(i) : 25.0;
      state_.kf.p(kPos + i, kPos + i) = std::max(var, 1.0);
    }
    state_.t_gnss_accept_ns = t;
  }
}

}  // namespace insd::ins
