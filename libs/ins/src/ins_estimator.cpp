#include "insd/ins/ins_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "insd/ins/alignment.hpp"
#include "insd/ins/gnss_updates.hpp"
#include "insd/ins/in_motion_alignment.hpp"
#include "insd/ins/observations.hpp"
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

bool finite3(const Vector3d& v) { return v.allFinite(); }

bool has_vertical_velocity(const insd::GnssFix& f) {
  return (f.flags & kGnssHasVerticalVelocity) != 0 && std::isfinite(f.vel_down_m_s);
}

std::int64_t period_ns(double rate_hz) { return static_cast<std::int64_t>(1e9 / rate_hz); }

}  // namespace

insd::Status InsEstimator::configure(const insd::PluginConfig& config) {
  InsParams p{};
  insd::Status st = load_ins_params(config.options, p);
  if (!st) return st;
  configure(p, config.site);
  return insd::Status::ok();
}

void InsEstimator::configure(const InsParams& params, const insd::SiteInfo& site) {
  params_ = params;
  site_ = site;
  q_.gyro_rad_s_sqrt_hz = params_.gyro_noise_rad_s_sqrt_hz;
  q_.accel_m_s2_sqrt_hz = params_.accel_noise_m_s2_sqrt_hz;
  q_.gyro_bias_rad_s2_sqrt_hz = params_.gyro_bias_walk_rad_s2_sqrt_hz;
  q_.accel_bias_m_s3_sqrt_hz = params_.accel_bias_walk_m_s3_sqrt_hz;
  field_ref_n_uT_ = navmath::to_eigen(site.field_ned_uT);
  // Declination: the option, else the site's, else the reference field's own, else none.
  if (std::isfinite(params_.declination_deg)) {
    declination_rad_ = navmath::deg_to_rad(params_.declination_deg);
  } else if (std::isfinite(site.declination_rad)) {
    declination_rad_ = site.declination_rad;
  } else if (finite3(field_ref_n_uT_)) {
    declination_rad_ = std::atan2(field_ref_n_uT_.y(), field_ref_n_uT_.x());
  } else {
    declination_rad_ = 0.0;
  }
  rest_thresholds_.window_s = params_.rest_window_s;
  rest_thresholds_.gyro_std_rad_s = params_.rest_gyro_std_rad_s;
  rest_thresholds_.accel_std_m_s2 = params_.rest_accel_std_m_s2;
  rest_thresholds_.accel_shift_m_s2 = params_.rest_accel_shift_m_s2;
  reset_state();
}

void InsEstimator::reset_state() {
  state_ = InsState{};
  state_.rest.configure(rest_thresholds_);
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
}

void InsEstimator::initialise_covariance() {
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
  const double ba0 = state_.biases_seeded ? params_.accel_bias_seeded_m_s2 : params_.accel_bias_init_m_s2;
  const double bg0 = state_.biases_seeded ? params_.gyro_bias_seeded_rad_s : params_.gyro_bias_init_rad_s;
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
}

void InsEstimator::align(const Eigen::Quaterniond& q_nb, bool heading_known) {
  state_.kf.x.nav.q_nb = q_nb.normalized();
  state_.aligned = true;
  state_.heading_known = heading_known;
  initialise_covariance();
}

void InsEstimator::set_heading(double yaw_rad) {
  const Vector3d rpy = navmath::euler_from_quat(state_.kf.x.nav.q_nb);
  state_.kf.x.nav.q_nb = navmath::quat_from_euler(rpy.x(), rpy.y(), yaw_rad);
  // The heading is new: forget its correlations with everything else.
  const double head = navmath::deg_to_rad(params_.align_heading_sigma_deg);
  state_.kf.p.row(kAtt + 2).setZero();
  state_.kf.p.col(kAtt + 2).setZero();
  state_.kf.p(kAtt + 2, kAtt + 2) = head * head;
  state_.heading_known = true;
}

// ------------------------------------------------------------------------------------------------
// IMU

void InsEstimator::on_imu(const insd::ImuSample& s) {
  const Vector3d gyro = navmath::to_eigen(s.gyro_rad_s);
  const Vector3d accel = navmath::to_eigen(s.accel_m_s2);
  if ((s.flags & (kImuGyroValid | kImuAccelValid)) != (kImuGyroValid | kImuAccelValid) ||
      !finite3(gyro) || !finite3(accel)) {
    ++dropped_;
    return;
  }
  if (!state_.have_imu) {
    state_.have_imu = true;
    state_.t_imu_ns = s.t_ns;
    state_.gyro = gyro;
    state_.accel = accel;
    return;
  }
  const double dt = static_cast<double>(s.t_ns - state_.t_imu_ns) * kNsToS;
  if (dt <= 0.0) {  // out of order or repeated: the step cannot be integrated
    ++dropped_;
    return;
  }
  state_.t_imu_ns = s.t_ns;
  state_.gyro = gyro;
  state_.accel = accel;
  if (dt > kMaxImuGap_s) return;  // resume from here: the gap cannot be integrated

  state_.rest.update(gyro, accel, dt);
  if (!state_.aligned) {
    state_.in_motion.integrate(accel, dt);
  }

  // Rest needs a quiet IMU and, where known, small estimated and GNSS speeds.
  bool rest = state_.rest.at_rest();
  // The estimated speed must allow rest too, within its own uncertainty (after a long outage the
  // velocity may be off, and the IMU's quiet is then the better witness).
  const double speed_sd = std::sqrt(std::max(0.0, state_.kf.p(kVel, kVel) + state_.kf.p(kVel + 1, kVel + 1)));
  if (state_.aligned && state_.kf.x.nav.v_ned_m_s.head<2>().norm() > params_.rest_max_speed_m_s + 3.0 * speed_sd) {
    rest = false;
  }
  if (std::isfinite(state_.last_gnss_speed_m_s) &&
      static_cast<double>(s.t_ns - state_.t_gnss_speed_ns) * kNsToS < kKnownRecentGnss_s &&
      state_.last_gnss_speed_m_s > params_.rest_max_speed_m_s) {
    rest = false;
  }
  state_.at_rest = rest;

  if (!state_.aligned) {
    if (state_.at_rest && state_.rest.rest_duration_s() >= params_.align_static_s) {
      // Level with the bias removed where one is already known (seeded from an earlier run).
      const RollPitch rp =
          level_from_specific_force(state_.rest.accel_mean_m_s2() - state_.kf.x.accel_bias_m_s2);
      bool heading = false;
      double yaw = 0.0;
      if (state_.mag_seen && params_.mag_heading) {
        yaw = navmath::wrap_pi(tilt_compensated_heading(state_.mag_mean_b, rp.roll_rad, rp.pitch_rad) +
                               declination_rad_);
        heading = true;
      }
      state_.kf.x.nav.v_ned_m_s.setZero();
      align(navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, yaw), heading);
      // A fix taken during this rest still says where the vehicle is.
      const double rested_since_fix_s =
          static_cast<double>(s.t_ns - state_.fix_before_alignment.t_ns) * kNsToS;
      if (state_.have_fix_before_alignment && rested_since_fix_s <= state_.rest.rest_duration_s()) {
        initialise_position(state_.fix_before_alignment);
        state_.t_gnss_accept_ns = s.t_ns;
      }
    }
    return;
  }

  const Vector3d v_before = state_.kf.x.nav.v_ned_m_s;
  state_.kf.predict(gyro, accel, dt, q_);
  state_.accel_n = (state_.kf.x.nav.v_ned_m_s - v_before) / dt;

  if (state_.at_rest && params_.zupt &&
      s.t_ns - state_.t_rest_update_ns >= period_ns(10.0)) {
    apply_rest_updates();
    state_.t_rest_update_ns = s.t_ns;
  }
  if (params_.nhc && s.t_ns - state_.t_nhc_ns >= period_ns(params_.nhc_rate_hz)) {
    apply_nhc();
    state_.t_nhc_ns = s.t_ns;
  }
  check_numerics();
}

void InsEstimator::apply_rest_updates() {
  const Observation<3> zv = observe_velocity_ned(state_.kf.x);
  const Matrix3d rv = Matrix3d::Identity() * (params_.zupt_noise_m_s * params_.zupt_noise_m_s);
  state_.kf.update<3>(-zv.predicted, zv.h, rv, 1e6);
  // Zero angular rate: the rest window's mean gyro is the bias plus the Earth's rate.
  const Observation<3> zr = observe_gyro_at_rest(state_.kf.x);
  const Matrix3d rr = Matrix3d::Identity() * (params_.zaru_noise_rad_s * params_.zaru_noise_rad_s);
  state_.kf.update<3>(state_.rest.gyro_mean_rad_s() - zr.predicted, zr.h, rr, 1e6);
}

void InsEstimator::apply_nhc() {
  const Observation<2> o = observe_body_lateral_vertical_velocity(state_.kf.x);
  const Vector2d var(params_.nhc_noise_m_s * params_.nhc_noise_m_s,
                     params_.nhc_vertical_noise_m_s * params_.nhc_vertical_noise_m_s);
  const Matrix2d r = var.asDiagonal();
  state_.kf.update<2>(-o.predicted, o.h, r, 1e6);
}

void InsEstimator::check_numerics() {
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

void InsEstimator::on_mag(const insd::MagSample& m) {
  const Vector3d mag_b = navmath::to_eigen(m.mag_uT);
  if ((m.flags & kMagValid) == 0 || !finite3(mag_b) || mag_b.norm() < 1e-3) {
    ++dropped_;
    return;
  }
  // A short running mean for the static alignment's heading.
  state_.mag_mean_b = state_.mag_seen ? (0.9 * state_.mag_mean_b + 0.1 * mag_b).eval() : mag_b;
  state_.mag_seen = true;
  if (!state_.aligned || !params_.mag_heading) return;
  if (m.t_ns - state_.t_mag_update_ns < period_ns(params_.mag_rate_hz)) return;
  state_.t_mag_update_ns = m.t_ns;

  // Disturbance gate: norm and dip against the site's reference field, where known.
  state_.mag_disturbed = false;
  if (finite3(field_ref_n_uT_)) {
    const FieldShape ref = field_shape(field_ref_n_uT_);
    const FieldShape now = field_shape(state_.kf.x.nav.q_nb * mag_b);
    state_.mag_disturbed =
        std::abs(now.norm - ref.norm) > params_.mag_norm_tolerance * ref.norm ||
        std::abs(now.dip_rad - ref.dip_rad) > navmath::deg_to_rad(params_.mag_dip_tolerance_deg);
  }
  if (state_.mag_disturbed) {
    state_.mag_rejected = true;
    return;
  }
  const Vector3d rpy = navmath::euler_from_quat(state_.kf.x.nav.q_nb);
  const double yaw_meas =
      tilt_compensated_heading(mag_b, rpy.x(), rpy.y()) + declination_rad_;  // eq. (9)
  if (!state_.heading_known) {
    set_heading(navmath::wrap_pi(yaw_meas));
    return;
  }
  const Observation<1> o = observe_yaw_minus_mag_heading(state_.kf.x, mag_b, declination_rad_);
  Eigen::Matrix<double, 1, 1> innov;
  innov(0) = -o.predicted(0);  // measured: zero
  Eigen::Matrix<double, 1, 1> r;
  const double sd = navmath::deg_to_rad(params_.mag_heading_noise_deg);
  r(0) = sd * sd;
  const UpdateResult res = state_.kf.update<1>(innov, o.h, r, 1.0);
  state_.mag_ratio = static_cast<float>(res.test_ratio);
  state_.mag_rejected = !res.accepted;
}

// ------------------------------------------------------------------------------------------------
// GNSS

InsEstimator::FixSigmas InsEstimator::fix_sigmas(const insd::GnssFix& fix) const {
  const double hdop = std::isfinite(fix.hdop) ? static_cast<double>(fix.hdop) : 2.0;
  const double vdop = std::isfinite(fix.vdop) ? static_cast<double>(fix.vdop)
                                              : hdop * params_.gnss_vdop_per_hdop;
  return {hdop * params_.gnss_uere_m, vdop * params_.gnss_uere_m};
}

InsEstimator::FixAltitude InsEstimator::fix_altitude(const insd::GnssFix& fix) {
  // Up to ~100 m of geoid separation when only the height above mean sea level is known.
  constexpr double kUnknownGeoid_m = 30.0;
  FixAltitude a;
  if (fix.fix_type != FixType::k3D) return a;
  if (std::isfinite(fix.alt_hae_m)) {
    a = {true, fix.alt_hae_m, 0.0};
  } else if (std::isfinite(fix.alt_msl_m)) {
    a = {true, fix.alt_msl_m, kUnknownGeoid_m * kUnknownGeoid_m};
  }
  return a;
}

wgs84::Geodetic InsEstimator::antenna_of(const insd::GnssFix& fix, const FixAltitude& alt) const {
  return {navmath::deg_to_rad(fix.lat_deg), navmath::deg_to_rad(fix.lon_deg),
          alt.known ? alt.alt_m : state_.kf.x.nav.alt_m};
}

void InsEstimator::initialise_position(const insd::GnssFix& fix) {
  const FixSigmas s = fix_sigmas(fix);
  const FixAltitude alt = fix_altitude(fix);
  set_position(antenna_of(fix, alt), s.h_m * s.h_m, s.v_m * s.v_m + alt.geoid_var_m2);
}

void InsEstimator::set_position(const wgs84::Geodetic& ant, double var_h_m2, double var_v_m2) {
  state_.kf.x.nav.lat_rad = ant.lat_rad;
  state_.kf.x.nav.lon_rad = ant.lon_rad;
  state_.kf.x.nav.alt_m = ant.alt_m;
  // The IMU sits at -lever from the antenna.
  displace(state_.kf.x.nav, -(state_.kf.x.nav.q_nb * params_.lever_arm_m));
  state_.kf.p.block<3, kStates>(kPos, 0).setZero();
  state_.kf.p.block<kStates, 3>(0, kPos).setZero();
  state_.kf.p(kPos, kPos) = state_.kf.p(kPos + 1, kPos + 1) = var_h_m2;
  state_.kf.p(kPos + 2, kPos + 2) = var_v_m2;
  state_.position_known = true;
  if (!state_.origin_set) {
    state_.origin = {ant.lat_rad, ant.lon_rad, ant.alt_m};
    state_.origin_set = true;
  }
}

bool InsEstimator::try_in_motion_alignment(const insd::GnssFix& fix, const Vector2d& v_ne) {
  InMotionAlignment::Solution sol;
  if (!state_.in_motion.solve(fix.t_ns, v_ne, params_.align_speed_m_s,
                              state_.kf.x.accel_bias_m_s2, sol)) {
    return false;
  }
  // Velocity now: the fix's velocity moved on by the acceleration over the reception delay.
  const double lag = std::clamp(
      static_cast<double>(state_.t_imu_ns - fix.t_ns) * kNsToS + params_.gnss_latency_s, 0.0, 1.0);
  const double v_down = has_vertical_velocity(fix) ? fix.vel_down_m_s : 0.0;
  state_.kf.x.nav.v_ned_m_s = Vector3d(v_ne.x(), v_ne.y(), v_down) + sol.accel_ned_m_s2 * lag;
  align(navmath::quat_from_euler(sol.level.roll_rad, sol.level.pitch_rad, sol.yaw_rad), true);
  return true;
}

void InsEstimator::on_gnss(const insd::GnssFix& fix) {
  // The fix type is the authority on whether there is a position: an RMC/GNS-only receiver, or a
  // source that fills GnssFix directly (the simulator), leaves the GGA quality at 0.
  if (fix.fix_type == FixType::kNone || !std::isfinite(fix.lat_deg) ||
      !std::isfinite(fix.lon_deg) || std::abs(fix.lat_deg) > 90.0 ||
      std::abs(fix.lon_deg) > 180.0) {
    return;  // no position in it (the assembler already counted malformed sentences)
  }
  if (fix.utc_ns != 0 && (fix.flags & kGnssHasUtcDate) != 0) {
    utc_minus_mono_ns_ =
        fix.utc_ns - (fix.t_ns - static_cast<std::int64_t>(params_.gnss_latency_s * 1e9));
    have_utc_ = true;
  }
  const bool has_vel = (fix.flags & kGnssHasVelocity) != 0 && std::isfinite(fix.speed_m_s) &&
                       std::isfinite(fix.course_deg);
  Vector2d v_ne = Vector2d::Zero();
  if (has_vel) {
    const double c = navmath::deg_to_rad(fix.course_deg);
    v_ne = {fix.speed_m_s * std::cos(c), fix.speed_m_s * std::sin(c)};
    state_.last_gnss_speed_m_s = fix.speed_m_s;
    state_.t_gnss_speed_ns = fix.t_ns;
  }
  const FixAltitude alt = fix_altitude(fix);
  const bool has_alt = alt.known;
  const wgs84::Geodetic ant = antenna_of(fix, alt);
  const FixSigmas s = fix_sigmas(fix);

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
    return;
  }

  if (!state_.heading_known) {
    if (has_vel && v_ne.norm() >= params_.align_speed_m_s) {
      set_heading(std::atan2(v_ne.y(), v_ne.x()));
      state_.kf.x.nav.v_ned_m_s.head<2>() = v_ne;
    }
  }
  if (!state_.position_known) {
    initialise_position(fix);
    state_.t_gnss_accept_ns = fix.t_ns;
    return;
  }

  // The fix describes the antenna at its epoch, `lag` before the newest IMU sample.
  const double lag = std::clamp(
      static_cast<double>(state_.t_imu_ns - fix.t_ns) * kNsToS + params_.gnss_latency_s, 0.0, 1.0);
  const UpdateResult rp = update_gnss_position(
      state_.kf, params_, {ant, has_alt, s.h_m * s.h_m, s.v_m * s.v_m + alt.geoid_var_m2}, lag);
  state_.pos_ratio = static_cast<float>(rp.test_ratio);
  bool vel_ok = true;
  if (has_vel) {
    const UpdateResult rv = update_gnss_velocity(
        state_.kf, params_, {v_ne, has_vertical_velocity(fix), fix.vel_down_m_s}, state_.gyro,
        state_.accel_n, lag);
    state_.vel_ratio = static_cast<float>(rv.test_ratio);
    vel_ok = rv.accepted;
  }
  apply_gnss_verdicts(fix, has_vel, v_ne, rp.accepted, vel_ok);
  check_numerics();
}

void InsEstimator::apply_gnss_verdicts(const insd::GnssFix& fix, bool has_vel, const Vector2d& v_ne,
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
// Output and failover

void InsEstimator::output(insd::NavState& out) const {
  out.t_ns = state_.t_imu_ns;
  out.utc_ns = have_utc_ ? state_.t_imu_ns + utc_minus_mono_ns_ : 0;
  const FullState& x = state_.kf.x;
  Eigen::Quaterniond q = x.nav.q_nb;
  if (!state_.aligned) {
    // Attitude only, from the accelerometer's current leveling.
    const RollPitch rp = level_from_specific_force(state_.rest.accel_mean_m_s2());
    q = navmath::quat_from_euler(rp.roll_rad, rp.pitch_rad, 0.0);
  }
  out.q_nb = navmath::to_array(q);
  out.euler_rad = navmath::to_array(navmath::euler_from_quat(q));
  out.rate_rad_s = navmath::to_array(state_.gyro - x.gyro_bias_rad_s);
  out.gyro_bias_rad_s = navmath::to_array(x.gyro_bias_rad_s);
  out.accel_bias_m_s2 = navmath::to_array(x.accel_bias_m_s2);
  const StateVec d = state_.kf.p.diagonal();
  out.att_var_rad2 = {d(kAtt), d(kAtt + 1), d(kAtt + 2)};
  out.gyro_bias_var = {d(kGyroBias), d(kGyroBias + 1), d(kGyroBias + 2)};
  out.accel_bias_var = {d(kAccelBias), d(kAccelBias + 1), d(kAccelBias + 2)};
  out.validity = 0;
  out.health = 0;
  if (state_.aligned) {
    out.validity |= kNavAttitudeValid;
    if (state_.heading_known) out.validity |= kNavHeadingValid;
  }
  const bool vel_valid = state_.aligned && state_.heading_known && (state_.position_known || state_.at_rest);
  if (vel_valid) {
    out.validity |= kNavVelocityValid;
    out.v_ned_m_s = navmath::to_array(x.nav.v_ned_m_s);
    out.vel_var_m2_s2 = {d(kVel), d(kVel + 1), d(kVel + 2)};
  } else {
    out.v_ned_m_s = kNaN3;
    out.vel_var_m2_s2 = kNaN3;
  }
  if (state_.aligned && state_.position_known) {
    out.validity |= kNavPositionValid;
    out.lat_deg = navmath::rad_to_deg(x.nav.lat_rad);
    out.lon_deg = navmath::rad_to_deg(x.nav.lon_rad);
    out.alt_m = x.nav.alt_m;
    out.p_ned_m = navmath::to_array(
        wgs84::ned_from_geodetic(state_.origin, {x.nav.lat_rad, x.nav.lon_rad, x.nav.alt_m}));
    out.pos_var_m2 = {d(kPos), d(kPos + 1), d(kPos + 2)};
    if (static_cast<double>(state_.t_imu_ns - state_.t_gnss_accept_ns) * kNsToS > params_.gnss_timeout_s) {
      out.health |= kHealthDeadReckoning;
    }
  } else {
    out.lat_deg = out.lon_deg = out.alt_m = kNaN;
    out.p_ned_m = kNaN3;
    out.pos_var_m2 = kNaN3;
  }
  if (state_.origin_set) {
    out.origin_lat_deg = navmath::rad_to_deg(state_.origin.lat_rad);
    out.origin_lon_deg = navmath::rad_to_deg(state_.origin.lon_rad);
    out.origin_alt_m = state_.origin.alt_m;
  } else {
    out.origin_lat_deg = out.origin_lon_deg = out.origin_alt_m = kNaN;
  }
  if (have_utc_) out.validity |= kNavUtcFromGnss;
  if (!state_.aligned || !state_.heading_known) out.health |= kHealthInitialising;
  if (state_.at_rest) out.health |= kHealthAtRest;
  if (state_.gnss_rejected) out.health |= kHealthGnssRejected;
  if (state_.mag_rejected) out.health |= kHealthMagRejected;
  if (state_.mag_disturbed) out.health |= kHealthMagDisturbed;
  if (!state_.mag_seen) out.health |= kHealthNoMag;
  if (state_.numerical_fault) out.health |= kHealthNumericalFault;
  out.mag_test_ratio = state_.mag_ratio;
  out.gnss_pos_test_ratio = state_.pos_ratio;
  out.gnss_vel_test_ratio = state_.vel_ratio;
  out.accel_test_ratio = std::numeric_limits<float>::quiet_NaN();
  std::memset(out.estimator, 0, sizeof(out.estimator));
  std::memcpy(out.estimator, "ekf/ins", 7);
}

void InsEstimator::reinitialise(const insd::NavState& from) {
  const std::int64_t t = state_.t_imu_ns;
  const bool had_imu = state_.have_imu;
  const Vector3d gyro = state_.gyro, accel = state_.accel;
  reset_state();
  state_.have_imu = had_imu;
  state_.t_imu_ns = t;
  state_.gyro = gyro;
  state_.accel = accel;
  if ((from.validity & kNavAttitudeValid) == 0) return;
  Eigen::Quaterniond q = navmath::to_eigen(from.q_nb);
  if (!std::isfinite(q.norm()) || q.norm() < 0.5) return;
  const Vector3d v = navmath::to_eigen(from.v_ned_m_s);
  state_.kf.x.nav.v_ned_m_s = (from.validity & kNavVelocityValid) && finite3(v) ? v : Vector3d::Zero();
  const Vector3d bg = navmath::to_eigen(from.gyro_bias_rad_s);
  const Vector3d ba = navmath::to_eigen(from.accel_bias_m_s2);
  if (finite3(bg)) state_.kf.x.gyro_bias_rad_s = bg;
  if (finite3(ba)) state_.kf.x.accel_bias_m_s2 = ba;
  if (std::isfinite(from.origin_lat_deg) && std::isfinite(from.origin_lon_deg) && !state_.origin_set) {
    state_.origin = {navmath::deg_to_rad(from.origin_lat_deg), navmath::deg_to_rad(from.origin_lon_deg),
               std::isfinite(from.origin_alt_m) ? from.origin_alt_m : 0.0};
    state_.origin_set = true;
  }
  align(q, (from.validity & kNavHeadingValid) != 0);
  if ((from.validity & kNavPositionValid) && std::isfinite(from.lat_deg) &&
      std::isfinite(from.lon_deg) && std::isfinite(from.alt_m)) {
    state_.kf.x.nav.lat_rad = navmath::deg_to_rad(from.lat_deg);
    state_.kf.x.nav.lon_rad = navmath::deg_to_rad(from.lon_deg);
    state_.kf.x.nav.alt_m = from.alt_m;
    state_.position_known = true;
    for (int i = 0; i < 3; ++i) {
      const double var = std::isfinite(from.pos_var_m2[i]) ? from.pos_var_m2[i] : 25.0;
      state_.kf.p(kPos + i, kPos + i) = std::max(var, 1.0);
    }
    state_.t_gnss_accept_ns = t;
  }
}

}  // namespace insd::ins
